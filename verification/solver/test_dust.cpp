// One-fluid (MULTIGRAIN, terminal-velocity) dust rates against independent truths: the rate
// against the exact divergence on a lattice, each species' dust mass conserved by the rates to
// round-off (antisymmetric pair terms), the stopping-time laws against their closed forms, N
// equal sub-species equal to one species (docs/physics.md §4), stress runs that never give a
// NaN or a fraction outside [0, 1), a gas-only scene never entering the dust pass, clear errors
// for bad dust parameters, and the same bits on one and two threads. The dust variables:
// test_dust_variables.cpp; the dust scenes against their exact solutions: test_dust_scenes.cpp.
// Over 400 lines: the equal-split tests share their cases (kSplitCases) with the rate tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>

#include "multigrain/analytic/diffusion.hpp"
#include "multigrain/analytic/soundwave.hpp"
#include "multigrain/common/params.hpp"
#include "multigrain/scenes/scenes.hpp"
#include "multigrain/solver/solver.hpp"

#include "dust_test_support.hpp"
#include "solver/scene_support.hpp"
#include "test_support.hpp"

using namespace multigrain;
using namespace multigrain::solver;
using namespace multigrain::scenes;
using namespace multigrain::dust_test;
using test_support::Outcome;
using test_support::run_scene;

TEST(OneFluidDust, RateEqualsExactDivergenceAtSecondOrderOnALattice) {
  // deps/dt = -(1/rho) div(eps t_s grad P) = t_s c_s^2 (eps eps'' + eps'^2) for uniform rho
  // (the paper's eq. 23), against the SPH rate (41) divided by the lattice moment M.
  const double ts = 0.1, eps0 = 0.1, A = 0.5, k = 2 * std::numbers::pi;
  std::vector<double> ns{32, 64, 128, 256}, errs;
  for (double n : ns) {
    auto sph = lattice_with_dust(
        int(n), [&](double x) { return eps0 * (1 + A * std::cos(k * x)); },
        OneFluid{ConstTs{{ts}}});
    sph.initialise();
    const auto& q = sph.particles();
    const double M = lattice_moment_1d(1.0 / n, q.m[0], q.h[0], q.rho[0]);
    double err = 0, scale = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double x = q.x[0][i], e = eps0 * (1 + A * std::cos(k * x));
      const double de = -eps0 * A * k * std::sin(k * x), d2e = -eps0 * A * k * k * std::cos(k * x);
      const double exact = ts * (e * d2e + de * de);
      const Field& theta = q.field(kDustTheta);
      const double rate =
          std::sin(2 * theta.value[i]) * theta.rate[i];  // deps/dt = sin(2 theta) dtheta/dt
      err = std::max(err, std::abs(rate / M - exact));
      scale = std::max(scale, std::abs(exact));
    }
    errs.push_back(err / scale);
    std::printf("n = %3d: lattice moment M = %.6f, max |rate/M - exact| / max |exact| = %.3e\n",
                int(n), M, errs.back());
  }
  const double order = test_support::fitted_order(ns, errs);
  std::printf("fitted order %.3f\n", order);
  EXPECT_GT(order, 1.8);
  EXPECT_LT(errs.back(), 1e-3);
}

TEST(OneFluidDust, RatesConserveEachSpeciesDustMassToRoundOff) {
  // Random particles with varied h, three species with different tau_j (eq. 33 couples them)
  // and random fractions: sum_a m_a deps_j,a/dt = 0 per species, to round-off of the sum of
  // |m_a deps_j,a/dt| (the pair terms are antisymmetric).
  const std::size_t n = 2000, ns = 3;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const StoppingLaw& law :
       {StoppingLaw{ConstTau{{0.01, 0.1, 1.0}}}, StoppingLaw{ConstK{{0.01, 0.1, 1.0}}}}) {
    Physics phys;
    phys.dim = 3;
    phys.fixed_particles = true;
    phys.dust = OneFluid{law};
    auto sph = random_cube(phys, n, kDustTheta, rng,
                           [&](std::mt19937_64& g) { return std::asin(std::sqrt(0.1 * u(g))); });
    sph.initialise();
    const auto& q = sph.particles();
    const Field& theta = q.field(kDustTheta);
    for (std::size_t j = 0; j < ns; ++j) {
      double total = 0.0, scale = 0.0;
      for (std::size_t a = 0; a < n; ++a) {
        const double rate = q.m[a] * std::sin(2 * theta.of(a)[j]) * theta.rate[a * ns + j];
        total += rate;
        scale += std::abs(rate);
      }
      std::printf("law %s species %zu: |sum m deps/dt| / sum |m deps/dt| = %.2e\n",
                  law_parameter(law), j, std::abs(total) / scale);
      EXPECT_GT(scale, 0.0);
      EXPECT_LT(std::abs(total), 1e-13 * scale);
    }
  }
}

namespace {

/// The stopping-time coefficients t~_s,j of the state pass for one particle of density rho with
/// dust fractions eps_j.
/// With limit_flux, the particle's smoothing length h and sound speed cs set the cap h/cs.
std::vector<double> coefficients(const StoppingLaw& law, double rho, const std::vector<double>& eps,
                                 bool limit_flux = false, double h = 1.0, double cs = 1.0) {
  ParticleSet<1> p;
  p.add_field(kDustTheta, eps.size());
  p.resize(1);
  p.m[0] = 1.0;
  p.rho[0] = rho;
  p.h[0] = h;
  for (std::size_t j = 0; j < eps.size(); ++j)
    p.field(kDustTheta).value[j] = std::asin(std::sqrt(eps[j]));
  OneFluidStatePass<1> state(OneFluid{law, limit_flux}, 1e-3, 0.5, Isothermal{cs});
  PassTimer timer;
  state.run(p, true, timer);
  return state.tts;
}

}  // namespace

TEST(StoppingTimeLaws, EqualSubSpeciesOfOneGrainHaveTheMixtureStoppingTime) {
  // physics.md §4: one species of dust (rho_d, drag K) split into N equal sub-species of the
  // same grains, rho_d,j = rho_d/N and K_j = K/N, must give t~_s,j = t_s = rho_d rho_g/(K rho)
  // (eq. 7) for every j; so must tau_j = rho_d/K (a grain property, the same for every j).
  const double rho_g = 1.3, rho_d = 0.7, rho = rho_g + rho_d, K = 2.5;
  const double ts = rho_d * rho_g / (K * rho);  // eq. 7
  for (std::size_t N : {1, 3, 10}) {
    const std::vector<double> eps(N, rho_d / rho / double(N));
    const auto by_K = coefficients(ConstK{std::vector<double>(N, K / double(N))}, rho, eps);
    const auto by_tau = coefficients(ConstTau{std::vector<double>(N, rho_d / K)}, rho, eps);
    for (std::size_t j = 0; j < N; ++j) {
      EXPECT_NEAR(by_K[j], ts, 1e-14 * ts) << "K law, N = " << N << ", species " << j;
      EXPECT_NEAR(by_tau[j], ts, 1e-14 * ts) << "tau law, N = " << N << ", species " << j;
    }
  }
}

TEST(StoppingTimeLaws, EpsteinGrainsHaveTheirStoppingTimeFromSizeAndDensity) {
  // Epstein (eq. 35): tau_j = rho_grain s_j/(rho v_th), v_th = sqrt(8/pi) c_s (isothermal, cs =
  // 1 here), with the total density; equal to the tau law of the same tau_j.
  const double rho = 1.7, grain = 3.0;
  const std::vector<double> eps{0.01, 0.2}, sizes{1e-3, 0.05};
  std::vector<double> tau;
  for (double s : sizes) tau.push_back(grain * s / (rho * std::sqrt(8.0 / std::numbers::pi)));
  const auto by_size = coefficients(Epstein{sizes, grain, true}, rho, eps);
  const auto by_tau = coefficients(ConstTau{tau}, rho, eps);
  for (std::size_t j = 0; j < 2; ++j)
    EXPECT_NEAR(by_size[j], by_tau[j], 1e-14 * std::abs(by_tau[j])) << "species " << j;
}

TEST(StoppingTimeLaws, TheFluxLimiterCapsEachStoppingTimeAtTheSoundCrossingTimeOfTheKernel) {
  // Ballabio et al. 2018, §2.3: tau_j -> min(tau_j, h/c_s) before t~_s,j = tau_j - sum_k eps_k
  // tau_k is formed (eq. 33); the --ts law caps t~_s itself. h = 0.6, c_s = 2: cap 0.3. Epstein
  // tau_j = rho_grain s_j/(rho sqrt(8/pi) c_s): one grain below the cap, one far above it.
  const double rho = 0.02, grain = 3.0, h = 0.6, cs = 2.0, cap = h / cs;
  const std::vector<double> eps{0.01, 0.004}, sizes{1e-4, 0.5};
  std::vector<double> tau, capped;
  for (double s : sizes) {
    tau.push_back(grain * s / (rho * std::sqrt(8.0 / std::numbers::pi) * cs));
    capped.push_back(std::min(tau.back(), cap));
  }
  ASSERT_LT(tau[0], cap);
  ASSERT_GT(tau[1], 10 * cap);
  const auto expected = [&](const std::vector<double>& t) {
    std::vector<double> out;
    const double mean = eps[0] * t[0] + eps[1] * t[1];
    for (double tj : t) out.push_back(tj - mean);
    return out;
  };
  const auto off = coefficients(Epstein{sizes, grain, false}, rho, eps, false, h, cs);
  const auto on = coefficients(Epstein{sizes, grain, false}, rho, eps, true, h, cs);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_NEAR(off[j], expected(tau)[j], 1e-13 * tau[1]) << "species " << j;
    EXPECT_NEAR(on[j], expected(capped)[j], 1e-14) << "species " << j;
  }
  const auto ts = coefficients(ConstTs{{0.1, 7.0}}, rho, eps, true, h, cs);
  EXPECT_EQ(ts[0], 0.1);
  EXPECT_EQ(ts[1], cap);
}

TEST(StoppingTimeLaws, DifferentGrainsFollowEquation33) {
  // Two species with different K_j: t~_s,j = eps_j t_j - sum_k eps_k^2 t_k with t_j = rho/K_j
  // (eq. 32-33, the form written with t_j; the pass uses the tau form).
  const double rho = 2.0;
  const std::vector<double> eps{0.4, 0.05}, Kj{0.5, 20.0};
  const auto got = coefficients(ConstK{Kj}, rho, eps);
  double sum = 0.0;
  for (std::size_t k = 0; k < 2; ++k) sum += eps[k] * eps[k] * rho / Kj[k];
  for (std::size_t j = 0; j < 2; ++j) {
    const double expected = eps[j] * rho / Kj[j] - sum;
    EXPECT_NEAR(got[j], expected, 1e-14 * std::abs(expected)) << "species " << j;
  }
  // tau_1 = 0.005 is below the mean sum_k eps_k tau_k = 0.64: the well-coupled species drifts
  // against the pressure gradient with the gas, t~_s,1 < 0.
  EXPECT_LT(got[1], 0.0);
}

namespace {

/// One dust species on a 1D lattice, and the same dust split into ten sub-species of the same
/// grains, under each stopping-time law: ten sub-species with t~_s, with tau (a grain property),
/// or with K_j = K/10.
struct SplitCase {
  const char* name;
  StoppingLaw one, ten;
};
const SplitCase kSplitCases[] = {
    {"ts", ConstTs{{0.1}}, ConstTs{std::vector<double>(10, 0.1)}},
    {"tau", ConstTau{{0.1}}, ConstTau{std::vector<double>(10, 0.1)}},
    {"K", ConstK{{2.0}}, ConstK{std::vector<double>(10, 0.2)}},
};

}  // namespace

TEST(OneFluidDust, TenEqualSubSpeciesHaveTheOneSpeciesRateToRoundOff) {
  // physics.md §4: eps_j = eps/N of the same grains gives t~_s,j = t~_s (eq. 33), and in (41)
  // sum_j sin(theta_j,a) sin(theta_j,b) = sqrt(eps_a eps_b): the summed rate equals the
  // one-species rate, under every stopping-time law.
  const auto eps = [](double x) { return 0.05 * (1 + 0.8 * std::sin(2 * std::numbers::pi * x)); };
  for (const auto& c : kSplitCases) {
    auto one = lattice_with_dust(64, eps, OneFluid{c.one});
    auto ten = lattice_with_dust(64, eps, OneFluid{c.ten});
    one.initialise();
    ten.initialise();
    const Field &t1 = one.particles().field(kDustTheta), &t10 = ten.particles().field(kDustTheta);
    double worst = 0.0, scale = 0.0;
    for (std::size_t a = 0; a < one.particles().size(); ++a) {
      const double r1 = std::sin(2 * t1.value[a]) * t1.rate[a];
      double r10 = 0.0;
      for (std::size_t j = 0; j < 10; ++j) r10 += std::sin(2 * t10.of(a)[j]) * t10.rate[a * 10 + j];
      worst = std::max(worst, std::abs(r10 - r1));
      scale = std::max(scale, std::abs(r1));
    }
    std::printf("law %s: max |sum of 10 sub-species rates - one-species rate| = %.2e of %.2e\n",
                c.name, worst, scale);
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(worst, 1e-12 * scale) << c.name;  // measured 6e-15: sums in another order
  }
}

TEST(OneFluidDust, ParticlesTheDustLeavesStayEmptyAndThetaNeverNegative) {
  // Dust drifts up the pressure gradient (eq. 36). On a fixed 1D lattice whose density varies
  // by a factor 3, the dust leaves the low-density particles; the pair fluxes of eq. 41 go as
  // sqrt(eps_a), so these particles empty in finite time and theta reaches zero with a
  // non-zero rate. Held at zero (Field::lower_bound), an emptied particle stays empty and the
  // dust gathers at the density maximum. Without the bound theta goes negative and the
  // particle, its pair fluxes reversed, gathers dust against the pressure gradient.
  const int n = 64;
  const Physics phys = fixed_line(OneFluid{ConstTs{{2.0}}});
  ParticleSet<1> p;
  register_fields(phys, p);
  p.resize(std::size_t(n));
  const double a = 0.5, pi2 = 2 * std::numbers::pi;
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) / n;
    p.x[0][i] = u + a * std::sin(pi2 * u) / pi2;  // rho ~ 1/(1 + a cos 2 pi u): 2/3 to 2
    p.m[i] = 1.0 / n;
    p.h[i] = 1.2 / n;
    p.field(kDustTheta).value[std::size_t(i)] = std::asin(std::sqrt(0.01));
  }
  Solver<1, CubicSpline> sph(phys, unit_ring(), std::move(p));
  sph.initialise();
  const auto dust_mass = [&] {
    double sum = 0.0;
    for (std::size_t b = 0; b < std::size_t(n); ++b)
      sum +=
          sph.particles().m[b] * std::pow(std::sin(sph.particles().field(kDustTheta).value[b]), 2);
    return sum;
  };
  const double mass0 = dust_mass();
  double theta_min = 1.0;
  std::size_t emptied = 0;
  for (int step = 0; step < 20000; ++step) {
    sph.step(sph.timestep());
    for (double th : sph.particles().field(kDustTheta).value) theta_min = std::min(theta_min, th);
  }
  // The particle at the density minimum (u = 1/2) and the one at the maximum (u = 0).
  const auto& sp = sph.particles();
  double eps_min_rho = 0.0, eps_max_rho = 0.0, rho_lo = 1e300, rho_hi = 0.0;
  for (std::size_t b = 0; b < std::size_t(n); ++b) {
    const double e = std::pow(std::sin(sp.field(kDustTheta).value[b]), 2);
    if (e == 0.0) ++emptied;
    if (sp.rho[b] < rho_lo) rho_lo = sp.rho[b], eps_min_rho = e;
    if (sp.rho[b] > rho_hi) rho_hi = sp.rho[b], eps_max_rho = e;
  }
  const double drift = std::abs(dust_mass() - mass0) / mass0;
  std::printf(
      "t = %.3g: %zu of %d particles emptied; eps %.3g at rho = %.3g, %.3g at rho = %.3g; "
      "min theta %.3g; dust mass drift %.2e\n",
      sph.time(), emptied, n, eps_min_rho, rho_lo, eps_max_rho, rho_hi, theta_min, drift);
  EXPECT_GE(theta_min, 0.0);
  EXPECT_GT(emptied, 4u);
  EXPECT_EQ(eps_min_rho, 0.0);
  EXPECT_GT(eps_max_rho, 0.02);  // gathered at the pressure maximum
  EXPECT_LT(drift, 1e-3);
}

TEST(OneFluidDust, StressRunsNeverGiveANaNANegativeFractionOrATotalAboveOne) {
  // The stress range: eps_j down to 1e-12, the total up to 0.99, stopping times from
  // 1e-8 up to where the terminal-velocity approximation fails (the code warns there), 1 to 20
  // species, isothermal and adiabatic; each with the three dust variables. Every run ends with
  // finite errors, every eps_j in [0, 1), their sum below 1, and each species' dust mass kept,
  // to the time integration's error of each variable (the largest measured): theta 3.5e-7 and
  // s 7.6e-6 (both at eps = 0.99 in diffusion, where s = sqrt(eps/(1 - eps)) is steep), S 4.7e-5
  // (S = sqrt(eps rho) follows the density through its compression term, whose integration
  // error is largest across the shock).
  const std::vector<std::pair<std::string, std::map<std::string, std::string>>> cases{
      {"diffusion", {{"dim", "1"}, {"n", "100"}, {"eps", "1e-12"}, {"tmax", "1"}}},
      {"diffusion", {{"dim", "1"}, {"n", "100"}, {"eps", "0.99"}, {"tmax", "0.1"}}},
      {"dustywave", {{"method", "onefluid"}, {"rhod", "99"}, {"tau", "0.001"}}},
      {"dustywave", {{"method", "onefluid"}, {"tau", "1e-8"}}},
      {"dustywave", {{"method", "onefluid"}, {"tau", "0.3"}}},
      {"dustywave",
       {{"method", "onefluid"}, {"species", "20"}, {"rhod", "0.05"}, {"tau", "1e-3:1e-1:20"}}},
      {"dustywave", {{"method", "onefluid"}, {"rhod", "1e-12,1"}, {"tau", "0.001"}}},
      {"dustywave", {{"method", "onefluid"}, {"eos", "adiabatic"}, {"rhod", "99"}, {"K", "1e4"}}},
      {"dustyshock", {{"method", "onefluid"}, {"dtg", "99"}, {"tmax", "0.1"}}},
      {"dustyshock", {{"method", "onefluid"}, {"dtg", "1e-10"}, {"tmax", "0.1"}}},
  };
  for (const auto& [scene, given] : cases)
    for (const char* variable : {"theta", "sqrt-eps-rho", "sqrt-dtg", "eps"}) {
      auto params = given;
      params["variable"] = variable;
      std::string label = scene;
      for (const auto& [k, v] : params) label += " --" + k + " " + v;
      const auto setup = build_scene(scene, params);
      const auto o = run_scene(scene, params);
      double lowest = 1.0, highest_total = 0.0, worst_drift = 0.0;
      for (std::size_t i = 0; i < o.run.final.size(); ++i) {
        double total = 0.0;
        for (const auto& e : o.run.final.eps) {
          ASSERT_TRUE(std::isfinite(e[i])) << label;
          lowest = std::min(lowest, e[i]);
          total += e[i];
        }
        highest_total = std::max(highest_total, total);
      }
      const auto& m0 = o.run.totals_initial.dust_mass;
      const auto& m1 = o.run.totals_final.dust_mass;
      for (std::size_t j = 0; j < m0.size(); ++j)
        worst_drift = std::max(worst_drift, std::abs(m1[j] - m0[j]) / m0[j]);
      std::printf(
          "%s: %ld steps; eps_j >= %.3g, total <= %.6f, dust mass drift %.1e; %zu "
          "warnings\n",
          label.c_str(), o.run.steps, lowest, highest_total, worst_drift, setup.warnings.size());
      for (const auto& [field, norms] : o.errors) EXPECT_TRUE(std::isfinite(norms.L1)) << label;
      EXPECT_GE(lowest, 0.0) << label;
      EXPECT_LT(highest_total, 1.0) << label;
      const std::map<std::string, double> drift_bound{
          {"theta", 1e-6}, {"sqrt-eps-rho", 1e-4}, {"sqrt-dtg", 2e-5}, {"eps", 1e-12}};
      EXPECT_LT(worst_drift, drift_bound.at(variable)) << label;
      // The approximation's limit (k c_s tau > 0.2, tau > 0.032 here) is announced where it is
      // passed, and only there: tau = 0.3, and the 20 species up to tau = 0.1.
      const bool beyond =
          params.count("tau") && (params.at("tau") == "0.3" || params.at("tau") == "1e-3:1e-1:20");
      EXPECT_EQ(!setup.warnings.empty(), beyond) << label;
    }
}

TEST(OneFluidDust, TenEqualSubSpeciesEvolveAsOneUpToTheTimeIntegrationError) {
  // Integrated in theta_j (not eps_j), the sub-species and the single species carry different
  // O(dt^2) truncation errors; their difference must shrink at that order, under every law.
  const auto eps = [](double x) { return 0.1 * (1 + 0.8 * std::sin(2 * std::numbers::pi * x)); };
  for (const auto& c : kSplitCases) {
    std::vector<double> diff;
    for (double dt : {1e-3, 5e-4}) {
      auto one = lattice_with_dust(100, eps, OneFluid{c.one});
      auto ten = lattice_with_dust(100, eps, OneFluid{c.ten});
      one.initialise();
      ten.initialise();
      ASSERT_LT(dt, one.timestep());
      for (int s = 0; s < int(std::lround(0.5 / dt)); ++s) {
        one.step(dt);
        ten.step(dt);
      }
      const Field &t1 = one.particles().field(kDustTheta), &t10 = ten.particles().field(kDustTheta);
      double worst = 0.0;
      for (std::size_t a = 0; a < one.particles().size(); ++a) {
        double total = 0.0;
        for (std::size_t j = 0; j < 10; ++j) total += std::pow(std::sin(t10.of(a)[j]), 2);
        worst = std::max(worst, std::abs(total - std::pow(std::sin(t1.value[a]), 2)));
      }
      diff.push_back(worst);
      std::printf("law %s, dt %.0e: max |sum of 10 sub-species - one species| = %.3e\n", c.name, dt,
                  worst);
    }
    EXPECT_LT(diff[0], 1e-6) << c.name;
    EXPECT_GT(diff[0] / diff[1], 3.0) << c.name;  // 4 for second order
  }
}

TEST(OneFluidDust, GasSceneNeverEntersTheDustPass) {
  const auto o = run_scene("soundwave", {});
  EXPECT_EQ(o.run.pass_seconds.count("dust"), 0u);
  EXPECT_TRUE(o.run.final.eps.empty());
  const auto d = run_scene("diffusion", {{"dim", "1"}, {"n", "50"}, {"tmax", "0.1"}});
  EXPECT_EQ(d.run.pass_seconds.count("dust"), 1u);
  EXPECT_EQ(d.run.pass_seconds.count("force"), 0u);  // fixed particles: no force pass either
}

TEST(OneFluidDust, BadParametersAreClearErrors) {
  using test_support::parameter_error_message;
  auto message = [](std::map<std::string, std::string> p) {
    return parameter_error_message([&] { build_scene("diffusion", p); });
  };
  EXPECT_NE(message({{"species", "0"}}).find("--species"), std::string::npos);
  EXPECT_NE(message({{"eps", "1.5"}}).find("--eps"), std::string::npos);
  EXPECT_NE(message({{"cdust", "2"}}).find("--cdust"), std::string::npos);
  EXPECT_NE(message({{"tmax", "100"}}).find("--tmax"), std::string::npos);
  EXPECT_NE(message({{"dust-flux-limit", "maybe"}}).find("--dust-flux-limit"), std::string::npos);
  // One-fluid parameters given to a two-fluid run are refused, not ignored.
  for (const auto& [scene, param] :
       std::vector<std::pair<std::string, std::string>>{{"dustywave", "dust-flux-limit"},
                                                        {"dustywave", "visc-eps-factor"},
                                                        {"dustyshock", "visc-eps-factor"},
                                                        {"dustyshock", "species"}}) {
    const auto m = parameter_error_message([&] {
      build_scene(scene, {{"method", "twofluid"}, {param, param == "species" ? "2" : "on"}});
    });
    EXPECT_NE(m.find("--" + param), std::string::npos) << scene << " " << m;
  }
}

TEST(OneFluidDust, SameBitsWithOneAndTwoThreads) {
  // 3D, 24^3 > 4096 particles so the threaded paths run; three sub-species.
  const std::map<std::string, std::string> p = {{"n", "24"}, {"tmax", "1"}, {"species", "3"}};
  auto one = p, two = p;
  one["threads"] = "1";
  two["threads"] = "2";
  const auto a = run_scene("diffusion", one), b = run_scene("diffusion", two);
  ASSERT_EQ(a.run.steps, b.run.steps);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(a.run.final.eps[j], b.run.final.eps[j]);
}
