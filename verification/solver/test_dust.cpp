// One-fluid (MULTIGRAIN, terminal-velocity) dust against independent truths: each species' dust
// mass conserved by the rates to round-off (antisymmetric pair terms) and by the integrator to
// its order in dt; dust diffusion against the exact Barenblatt solution (Price & Laibe 2015
// test) with its convergence; N equal sub-species equal to one species (physics.md §4); a
// gas-only scene never enters the dust pass; clear errors for bad dust parameters.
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

#include "solver/scene_support.hpp"
#include "test_support.hpp"

using namespace multigrain;
using namespace multigrain::solver;
using namespace multigrain::scenes;

namespace {

using test_support::Outcome;
using test_support::run_scene;

/// Second moment of the SPH Laplacian (Brookshaw 1985) on a 1D lattice of spacing dx, at the
/// h and density the h-rho iteration gave: sum_b (m/rho) |F_ab(h)| |x_ab| (1 in the continuum),
/// by direct kernel sums. At h ~ 1.2 dx it is 1.022, so the 1D lattice scheme diffuses with
/// eta M instead of eta (in 3D the lattice moment is much closer to 1).
double lattice_moment_1d(double dx, double m, double h, double rho) {
  double sum = 0.0;
  for (int b = 1; b * dx < Kernel<CubicSpline, 1>::radius * h; ++b)
    sum += 2.0 * (m / rho) * std::abs(Kernel<CubicSpline, 1>::F(b * dx, h)) * (b * dx);
  return sum;
}

/// The periodic unit interval, and the physics of fixed particles on it carrying `dust`.
Box<1> unit_ring() {
  Box<1> box;
  box.lo = {0};
  box.hi = {1};
  box.periodic = {true};
  return box;
}
Physics fixed_line(OneFluid dust) {
  Physics phys;
  phys.dim = 1;
  phys.fixed_particles = true;
  phys.h_tolerance = 1e-12;
  phys.dust = std::move(dust);
  return phys;
}

/// Particles of a 1D periodic lattice carrying eps(x) in `species` equal parts.
Solver<1, CubicSpline> lattice_with_dust(int n, const std::function<double(double)>& eps,
                                         OneFluid dust) {
  const double dx = 1.0 / n;
  const Box<1> box = unit_ring();
  const std::size_t ns = dust.species();
  const Physics phys = fixed_line(std::move(dust));
  ParticleSet<1> p;
  register_fields(phys, p);
  p.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    p.x[0][i] = (i + 0.5) * dx;
    p.m[i] = dx;
    p.h[i] = 1.2 * dx;
    for (std::size_t j = 0; j < ns; ++j)
      p.field(kDustTheta).of(std::size_t(i))[j] = std::asin(std::sqrt(eps(p.x[0][i]) / double(ns)));
  }
  return Solver<1, CubicSpline>(phys, box, std::move(p));
}

/// Fixed particles at random in the periodic unit cube, masses 0.5-1.5 of the mean, h at 1.2
/// spacings, with the one-fluid dust field `field` of every particle and species from fill(u).
Solver<3, CubicSpline> random_cube(const Physics& phys, std::size_t n, std::string_view field,
                                   std::mt19937_64& rng,
                                   const std::function<double(std::mt19937_64&)>& fill) {
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleSet<3> p;
  register_fields(phys, p);
  p.resize(n);
  const std::size_t ns = phys.one_fluid()->species();
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) p.x[d][i] = u(rng);
    p.m[i] = (0.5 + u(rng)) / double(n);
    p.h[i] = 1.2 * std::cbrt(1.0 / double(n));
    for (std::size_t j = 0; j < ns; ++j) p.field(field).of(i)[j] = fill(rng);
  }
  return Solver<3, CubicSpline>(phys, box, std::move(p));
}

}  // namespace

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

TEST(DustVariables, EveryVariableGivesTheBarenblattProfileOfTheta) {
  // --variable (dust_variables.hpp): one SPH flux, three variables; on fixed particles they
  // differ only by the time integration's error, far below the spatial error against the exact
  // Barenblatt profile (measured at n = 200: L1 1.1352e-4 for all three, differences 2e-10).
  std::map<std::string, double> l1;
  for (const char* variable : {"theta", "sqrt-eps-rho", "sqrt-dtg"}) {
    const auto o =
        run_scene("diffusion", {{"dim", "1"}, {"n", "200"}, {"tmax", "1"}, {"variable", variable}});
    l1[variable] = o.errors.at("eps").L1;
    const auto& m0 = o.run.totals_initial.dust_mass;
    const auto& m1 = o.run.totals_final.dust_mass;
    const double drift = std::abs(m1[0] - m0[0]) / m0[0];
    std::printf("%s: L1 %.6e, dust mass drift %.2e, %ld steps\n", variable, l1[variable], drift,
                o.run.steps);
    EXPECT_LT(l1[variable], 1.5e-4) << variable;
    EXPECT_LT(drift, 1e-7) << variable;
  }
  for (const char* variable : {"sqrt-eps-rho", "sqrt-dtg"})
    EXPECT_NEAR(l1[variable], l1["theta"], 1e-4 * l1["theta"]) << variable;
}

TEST(DustVariables, TheEpsVariableConservesEachSpeciesAndItsBoundKeepsEveryFractionNonNegative) {
  // eps_j itself with the capped arithmetic-mean flux (dust_variables.hpp): on random particles
  // with varied h and a rough field (half the particles nearly empty, the rest random, three
  // species under eq. 33's coupling) each species' dust mass is conserved by the rates to
  // round-off, and a forward-Euler step at the pass's bound with --cdust at its limit of 1 leaves
  // every eps_j >= 0. The bound is not idle: some particle gives more than 3 % of its dust in
  // the step (7 % measured; without the bound the step is 50x longer and eps_j goes negative).
  const std::size_t n = 2000, ns = 3;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // The same for the donor cell and the limited donor cell (OneFluid::dust_flux).
  for (const DustFlux flux : {DustFlux::kMean, DustFlux::kDonor, DustFlux::kLimited})
    for (const StoppingLaw& law :
         {StoppingLaw{ConstTau{{0.01, 0.1, 1.0}}}, StoppingLaw{ConstK{{0.01, 0.1, 1.0}}}}) {
      Physics phys;
      phys.dim = 3;
      phys.fixed_particles = true;
      phys.dust_factor = 1.0;
      OneFluid dust{law};
      dust.variable = DustVariable::kEps;
      dust.dust_flux = flux;
      phys.dust = dust;
      auto sph = random_cube(phys, n, "epsilon", rng, [&](std::mt19937_64& g) {
        return u(g) < 0.5 ? 1e-4 * u(g) : 0.1 * u(g);
      });
      sph.initialise();
      const auto& q = sph.particles();
      const Field& eps = q.field("epsilon");
      const double dt = sph.timestep();
      double worst_share = 0.0;  // the largest fraction of its dust a particle gives in dt
      for (std::size_t j = 0; j < ns; ++j) {
        double total = 0.0, scale = 0.0, lowest = 1.0;
        for (std::size_t a = 0; a < n; ++a) {
          const double e = eps.of(a)[j], rate = eps.rate[a * ns + j];
          total += q.m[a] * rate;
          scale += std::abs(q.m[a] * rate);
          lowest = std::min(lowest, e + dt * rate);
          if (rate < 0) worst_share = std::max(worst_share, -dt * rate / e);
        }
        std::printf(
            "law %s species %zu: |sum m deps/dt| / sum |m deps/dt| = %.2e; min eps after dt "
            "= %.3g: %.3g\n",
            law_parameter(law), j, std::abs(total) / scale, dt, lowest);
        EXPECT_GT(scale, 0.0);
        EXPECT_LT(std::abs(total), 1e-13 * scale);
        EXPECT_GE(lowest, 0.0) << law_parameter(law) << " species " << j;
      }
      std::printf("law %s, flux %d: the largest share of a particle's dust given in dt: %.3f\n",
                  law_parameter(law), int(flux), worst_share);
      EXPECT_LE(worst_share, 1.0);
      EXPECT_GT(worst_share, 0.03) << law_parameter(law);  // the bound is not idle (0.07)
    }
}

TEST(DustVariables, TheDonorCellFluxKeepsTheDustOfOneHeightEven) {
  // The settling column is one-dimensional: the exact eps_j is the same at every particle of one
  // height, so the scatter between them is error. eq. 41's sin theta_a sin theta_b feeds a
  // particle from its upwind neighbours in proportion to its own dust, and nothing evens out
  // what particles of one height hold (their pressures are equal): the scatter grows. The donor
  // cell takes the inflow from the donors alone. 3D, 8 across, 15 orbits: the rms deviation of
  // the 360 um grains' eps from the mean of its 0.05 H slice, relative to that mean, at 0.5-0.9
  // H (below their front at 1 H). Measured: theta 0.34, donor 0.23 (at 0.5-1.2 H, the front
  // included: 0.66 and 0.22; theta at 16 across 0.95, growing with resolution).
  std::map<std::string, double> spread;
  for (const bool donor : {false, true}) {
    std::map<std::string, std::string> p = {
        {"dim", "3"}, {"n", "8"}, {"outputs", "0"}, {"threads", "2"}, {"variable", "theta"}};
    if (donor) {
      p["variable"] = "eps";
      p["dust-flux"] = "donor";
    }
    const auto o = run_scene("settling", p);
    const auto& f = o.run.final;
    std::map<int, std::vector<double>> slices;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double z = std::abs(f.x[2][i]);
      if (z >= 0.5 && z < 0.9) slices[int((z - 0.5) / 0.05)].push_back(f.eps[8][i]);
    }
    double sum2 = 0.0;
    std::size_t count = 0;
    for (const auto& [k, e] : slices) {
      double mean = 0.0;
      for (double x : e) mean += x;
      mean /= double(e.size());
      for (double x : e) sum2 += (x - mean) * (x - mean) / (mean * mean);
      count += e.size();
    }
    const char* name = donor ? "eps, donor cell" : "theta";
    spread[name] = std::sqrt(sum2 / double(count));
    std::printf(
        "%s: 360 um eps at 0.5-0.9 H, rms deviation from its slice's mean %.3f (%zu "
        "particles)\n",
        name, spread[name], count);
  }
  EXPECT_LT(spread["eps, donor cell"], 0.8 * spread["theta"]);
}

TEST(DustVariables, WithTheEpsVariableTenEqualSubSpeciesEvolveAsOneToRoundOff) {
  // The paper's Fig. 1 for eps_j: its flux is linear in eps_j per species (the cap too: equal
  // sub-species scale alike), and eps_j is evolved as it is, so ten equal sub-species and their
  // sum take the same steps and stay equal to round-off, not only to the time integration's
  // error as for theta (TenEqualSubSpeciesEvolveAsOneUpToTheTimeIntegrationError).
  std::vector<std::vector<double>> totals;
  std::vector<long> steps;
  for (const char* species : {"1", "10"}) {
    const auto o = run_scene(
        "diffusion",
        {{"dim", "1"}, {"n", "200"}, {"tmax", "1"}, {"species", species}, {"variable", "eps"}});
    std::vector<double> total(o.run.final.size(), 0.0);
    for (const auto& e : o.run.final.eps)
      for (std::size_t i = 0; i < total.size(); ++i) total[i] += e[i];
    totals.push_back(total);
    steps.push_back(o.run.steps);
  }
  EXPECT_EQ(steps[0], steps[1]);
  double worst = 0.0, top = 0.0;
  for (std::size_t i = 0; i < totals[0].size(); ++i) {
    worst = std::max(worst, std::abs(totals[1][i] - totals[0][i]));
    top = std::max(top, totals[0][i]);
  }
  std::printf("%ld steps; max |sum of 10 sub-species - one species| = %.2e of %.3g\n", steps[0],
              worst, top);
  EXPECT_LT(worst, 1e-12 * top);
}

TEST(DustVariables, WithTheLimitedDonorCellTenEqualSubSpeciesSettleAsOne) {
  // The paper's Fig. 1 for the limited donor cell (pairs::dust_limited_diffusivity): the
  // minmod limiter and the cap scale with kappa, so ten equal sub-species of 360 um grains
  // (a tenth of the dust each) settle as the one species, to round-off. 1D, 200, 3 orbits.
  std::vector<std::vector<double>> totals;
  for (const char* sizes : {"360", "360,360,360,360,360,360,360,360,360,360"}) {
    const auto o = run_scene("settling", {{"n", "200"},
                                          {"sizes", sizes},
                                          {"dtg", "0.01"},
                                          {"orbits", "3"},
                                          {"outputs", "0"},
                                          {"variable", "eps"},
                                          {"dust-flux", "limited"}});
    std::vector<double> total(o.run.final.size(), 0.0);
    for (const auto& e : o.run.final.eps)
      for (std::size_t i = 0; i < total.size(); ++i) total[i] += e[i];
    totals.push_back(total);
  }
  double worst = 0.0, top = 0.0;
  for (std::size_t i = 0; i < totals[0].size(); ++i) {
    worst = std::max(worst, std::abs(totals[1][i] - totals[0][i]));
    top = std::max(top, totals[0][i]);
  }
  std::printf("max |sum of 10 sub-species - one species| = %.2e of %.3g\n", worst, top);
  EXPECT_GT(top, 0.01);  // the dust has gathered (eps0 = 0.0099)
  EXPECT_LT(worst, 1e-10 * top);
}

TEST(DustVariables, SqrtEpsRhoFollowsTheDensityThroughTheShockAtSecondOrder) {
  // S = sqrt(eps rho) changes with the density (its compression term): across the one-fluid
  // dusty shock, where rho jumps, eps stays right (the perfect-coupling shock within 2 %, as
  // theta) and the dust mass drifts only by the term's integration error, second order in dt
  // (measured 5.0e-5 and 1.4e-5). Without the term eps_j would jump with rho.
  std::vector<double> drift;
  for (const auto& [ccour, cforce] : {std::pair{"0.3", "0.25"}, std::pair{"0.15", "0.125"}}) {
    const auto o = run_scene("dustyshock", {{"method", "onefluid"},
                                            {"variable", "sqrt-eps-rho"},
                                            {"ccour", ccour},
                                            {"cforce", cforce}});
    const auto& m0 = o.run.totals_initial.dust_mass;
    const auto& m1 = o.run.totals_final.dust_mass;
    drift.push_back(std::abs(m1[0] - m0[0]) / m0[0]);
    std::printf("ccour %s: L1 rho_g %.4f rho_d %.4f v %.4f, dust mass drift %.2e\n", ccour,
                o.errors.at("rho_g").L1, o.errors.at("rho_d").L1, o.errors.at("v").L1,
                drift.back());
    for (const char* f : {"rho_g", "rho_d", "v"}) EXPECT_LT(o.errors.at(f).L1, 0.02) << f;
  }
  EXPECT_LT(drift[0], 1e-4);
  EXPECT_GT(drift[0] / drift[1], 3.0);  // 4 for second order
}

TEST(DustVariables, ATotalFractionAtOrAboveOneIsReportedWithTheParticleAndTime) {
  // theta and S bound each eps_j, not their sum: the state pass stops the run when the total
  // leaves [0, 1), naming the particle, and a step adds its time span.
  for (DustVariable variable : {DustVariable::kTheta, DustVariable::kSqrtEpsRho}) {
    OneFluid dust{ConstTs{{0.1, 0.1}}};
    dust.variable = variable;
    const Physics phys = fixed_line(dust);
    ParticleSet<1> p;
    register_fields(phys, p);
    p.resize(32);
    for (std::size_t i = 0; i < 32; ++i) {
      p.x[0][i] = (double(i) + 0.5) / 32;
      p.m[i] = 1.0 / 32;
      p.h[i] = 1.2 / 32;
    }
    Solver<1, CubicSpline> sph(phys, unit_ring(), std::move(p));
    std::vector<std::vector<double>> eps(2, std::vector<double>(32, 0.2));
    sph.set_dust_fractions(eps);
    sph.initialise();
    sph.step(1e-4);
    // Particle 7's two species at 0.51 each: a total of 1.02.
    Field& field = sph.particles().field(dust_variable::field_name(variable));
    std::size_t a = 0;
    while (sph.particles().id[a] != 7) ++a;
    const double e[2] = {0.51, 0.51};
    dust_variable::from_fractions(variable, e, 2, sph.particles().rho[a], field.of(a));
    // (from_fractions takes a total below 1 for s only; theta and S are per species.)
    try {
      sph.step(1e-4);
      ADD_FAILURE() << "no error for a total of 1.02";
    } catch (const std::runtime_error& error) {
      const std::string what = error.what();
      std::printf("%s\n", what.c_str());
      EXPECT_NE(what.find("particle 7 left [0, 1)"), std::string::npos) << what;
      EXPECT_NE(what.find("in the step from t = "), std::string::npos) << what;
    }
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

TEST(DustDiffusion, ThreeDimensionalBarenblattToTimeTenWithinPhantomsBound) {
  // Price & Laibe 2015 / Phantom's test at its resolution (spacing 1/32), to t = 10.
  const auto o = run_scene("diffusion", {{"threads", "2"}});
  const auto& e = o.errors.at("eps");
  const double drift =
      std::abs(o.run.totals_final.dust_mass[0] - o.run.totals_initial.dust_mass[0]) /
      o.run.totals_initial.dust_mass[0];
  std::printf(
      "3D diffusion (%zu particles, %ld steps, %.1f s): L1 %.3e, L2 %.3e, Linf %.3e, "
      "dust mass drift %.2e\n",
      o.run.final.size(), o.run.steps, o.run.wall_seconds, e.L1, e.L2, e.Linf, drift);
  EXPECT_LT(e.L2, 2.6e-3);  // Phantom's bound
  EXPECT_LT(e.L2, 6e-4);    // measured 2.9e-4
  EXPECT_LT(drift, 2e-4);   // measured 5.1e-5 (time integration of theta)
}

TEST(DustDiffusion, OneDimensionalBarenblattConvergesWithTheLatticeDiffusivity) {
  // In 1D the lattice scheme diffuses with eta M (see lattice_moment_1d): against the
  // Barenblatt solution with that eta the L1 error converges (the profile has a kink at the
  // front, so at first order or better).
  std::vector<double> ns{50, 100, 200, 400}, errs, plain;
  for (double n : ns) {
    const auto o =
        run_scene("diffusion", {{"dim", "1"}, {"n", std::to_string(int(n))}, {"tmax", "1"}});
    const auto& f = o.run.final;
    const double M = lattice_moment_1d(1.25 / n, f.m[0], f.h[0], f.rho[0]);
    analytic::DiffusionSetup setup;
    setup.dim = 1;
    setup.ts = 0.1 * M;
    const analytic::DustDiffusion exact(setup);
    std::vector<double> sim = o.run.final.eps[0], ref(sim.size());
    for (std::size_t i = 0; i < sim.size(); ++i)
      ref[i] = exact.eps(1.0, std::abs(o.run.final.x[0][i]));
    errs.push_back(error_norms(sim, ref).L1);
    plain.push_back(o.errors.at("eps").L1);
    std::printf("n = %3d: L1 against eta M %.3e, against eta %.3e\n", int(n), errs.back(),
                plain.back());
  }
  const double order = test_support::fitted_order(ns, errs);
  std::printf("fitted order %.3f\n", order);
  EXPECT_GT(order, 1.4);         // measured 1.66
  EXPECT_LT(errs.back(), 2e-5);  // measured 1.2e-5 at n = 400
}

TEST(DustDiffusion, MomentNormalisedOperatorConvergesToTheExactBarenblattIn1D) {
  // --dust-moment normalised (OneFluidDustPass): each pair weight divided by the particles' mean
  // second moment of the kernel gradient removes the 1D lattice bias (eta M above), so the L1
  // error against the Barenblatt solution with the true eta converges (measured 1.35e-4,
  // 4.3e-5, 1.27e-5 at 100, 200, 400) where the plain operator's stalls at the bias (1.61e-4,
  // 1.14e-4, 1.03e-4); each species' dust mass is still conserved.
  std::vector<double> ns{100, 200, 400}, errs;
  double plain_400 = 0.0;
  for (double n : ns) {
    const std::map<std::string, std::string> p{
        {"dim", "1"}, {"n", std::to_string(int(n))}, {"tmax", "1"}, {"dust-moment", "normalised"}};
    const auto o = run_scene("diffusion", p);
    errs.push_back(o.errors.at("eps").L1);
    const auto& m0 = o.run.totals_initial.dust_mass;
    const auto& m1 = o.run.totals_final.dust_mass;
    EXPECT_LT(std::abs(m1[0] - m0[0]) / m0[0], 1e-6);
    if (n == 400) {
      auto q = p;
      q["dust-moment"] = "plain";
      plain_400 = run_scene("diffusion", q).errors.at("eps").L1;
    }
    std::printf("n = %3d: L1 against the exact eta, moment-normalised %.3e\n", int(n), errs.back());
  }
  const double order = test_support::fitted_order(ns, errs);
  std::printf("fitted order %.3f; plain operator at n = 400: %.3e\n", order, plain_400);
  EXPECT_GT(order, 1.4);
  EXPECT_LT(errs.back(), 2e-5);
  EXPECT_GT(plain_400, 4 * errs.back());
}

TEST(DustMass, DriftOfTheThetaIntegrationIsSecondOrderInTheTimeStep) {
  std::vector<double> drift;
  for (const char* c : {"0.4", "0.2"}) {
    const auto o =
        run_scene("diffusion", {{"dim", "1"}, {"n", "100"}, {"tmax", "1"}, {"cdust", c}});
    drift.push_back(std::abs(o.run.totals_final.dust_mass[0] - o.run.totals_initial.dust_mass[0]) /
                    o.run.totals_initial.dust_mass[0]);
    std::printf("cdust %s: relative dust mass drift %.3e over %ld steps\n", c, drift.back(),
                o.run.steps);
  }
  EXPECT_GT(drift[0] / drift[1], 3.0);  // 4 for second order
  EXPECT_LT(drift[1], 1e-6);
}

TEST(DustDiffusion, StableForEveryCdustUpToTheStatedLimitOfOne) {
  // The case that exposed the old update (1D, n = 200, t = 4): its first half-kick reused the
  // previous predicted rate, stable only to --cdust 0.5 although 1 was claimed (0.55 gave a
  // dust-mass drift of 17.8). Heun with the rate at theta^n is stable to 1: the dust mass holds
  // and eps stays within [0, eps0] (a diffusion has no new extrema) across the whole range.
  for (const char* c : {"0.25", "0.5", "0.75", "1"}) {
    const auto o =
        run_scene("diffusion", {{"dim", "1"}, {"n", "200"}, {"tmax", "4"}, {"cdust", c}});
    const auto& eps = o.run.final.eps[0];
    const auto [lo, hi] = std::minmax_element(eps.begin(), eps.end());
    const double drift =
        std::abs(o.run.totals_final.dust_mass[0] - o.run.totals_initial.dust_mass[0]) /
        o.run.totals_initial.dust_mass[0];
    std::printf("cdust %-4s: %5ld steps, dust mass drift %.2e, eps in [%.3g, %.6f], L1 %.3e\n", c,
                o.run.steps, drift, *lo, *hi, o.errors.at("eps").L1);
    EXPECT_LT(drift, 1e-5) << "cdust " << c;
    EXPECT_GE(*lo, 0.0);
    EXPECT_LE(*hi, 0.1 * (1 + 1e-9)) << "cdust " << c;
    EXPECT_LT(o.errors.at("eps").L1, 1e-3) << "cdust " << c;
  }
}

TEST(OneFluidDust, MovingMixtureCarriesSoundAtTheModifiedSpeed) {
  // One-fluid dust with moving particles (the leapfrog path): a linear wave in a uniform mixture
  // with eps = 1/2 and a short stopping time travels at c~_s = c_s (1 - eps)^(1/2) = c_s/sqrt 2
  // (physics.md eq. 8; P = c_s^2 (1 - eps) rho, eq. 24), not at c_s. After one period L/c~_s
  // the velocities match the exact wave at c~_s and miss the one at c_s by far: the gas feels
  // the dust's inertia (backreaction).
  const double eps = 0.5, cs = 1.0, ct = cs * std::sqrt(1.0 - eps), amp = 1e-4, ts = 1e-4;
  for (const StoppingLaw& law :
       {StoppingLaw{ConstTs{{ts}}}, StoppingLaw{ConstK{{eps * (1 - eps) / ts}}}}) {
    scenes::SceneSetup setup = build_scene("soundwave", {{"n", "128"}, {"amp", "1e-4"}});
    setup.physics.dust = OneFluid{law};
    auto& st = setup.state;
    st.eps.assign(1, std::vector<double>(st.size(), eps));
    for (auto& v : st.v[0]) v *= ct / cs;  // the right-going wave at c~_s
    RunOptions opt;
    opt.tmax = 1.0 / ct;
    const RunResult r = run(setup.physics, st, opt);
    auto wave_error = [&](double speed) {
      analytic::SoundWaveSetup w;
      w.cs = speed;
      w.amp = amp;
      const auto exact = analytic::SoundWave(w).evaluate(r.final.t, r.final.x[0]);
      return error_norms(r.final.v[0], exact.column("v_g")).L2;
    };
    const double at_ct = wave_error(ct), at_cs = wave_error(cs);
    double eps_dev = 0.0;
    for (double e : r.final.eps[0]) eps_dev = std::max(eps_dev, std::abs(e - eps));
    std::printf(
        "law %s: %ld steps; L2(v) against the wave at c~_s %.3e, at c_s %.3e "
        "(amplitude %.1e); max |eps - 1/2| = %.2e\n",
        law_parameter(law), r.steps, at_ct, at_cs, amp * ct, eps_dev);
    EXPECT_LT(at_ct, 0.02 * amp * ct);  // second-order SPH error at 128 per wavelength
    EXPECT_GT(at_cs, 20 * at_ct);
    EXPECT_LT(eps_dev, 1e-6);  // dust drifts only at O(amp t_s)
  }
}

TEST(OneFluidDustyWave, TvaErrorShrinksWithTheStoppingTimeAndConvergesWithResolution) {
  // DUSTYWAVE with mixture particles (--method onefluid) against the two-fluid exact solution
  // (rho_g = rho_d = 1, c_s = 1, one mixture period). The TVA drops the dust's inertia relative
  // to the gas, an error that grows with k c_s t_s: at 200 per wavelength it shrinks with t_s
  // (K = 10, 30, 100: t_s = 0.05, 0.017, 0.005; measured 0.069, 0.0105, 0.0020 of A) until the
  // SPH error at that resolution is what is left (K = 1000: 0.0036, as the two-fluid method's
  // 0.0034 there), which converges with resolution at small t_s (K = 1e5, 50-200 per
  // wavelength: measured order 1.9).
  auto error_of = [](const std::string& method, const std::string& K, int n) {
    const auto o = run_scene("dustywave", {{"method", method}, {"K", K}, {"n", std::to_string(n)}});
    const double worst = test_support::worst(o.errors, &scenes::Norms::L1) / 1e-4;
    std::printf("dustywave %s K = %s, n = %d: %ld steps; worst L1 %.4f of A\n", method.c_str(),
                K.c_str(), n, o.run.steps, worst);
    return worst;
  };
  const double e10 = error_of("onefluid", "10", 200), e30 = error_of("onefluid", "30", 200),
               e100 = error_of("onefluid", "100", 200);
  EXPECT_GT(e10, 3.0 * e30);
  EXPECT_GT(e30, 3.0 * e100);
  const double e1000 = error_of("onefluid", "1000", 200), two = error_of("twofluid", "1000", 200);
  EXPECT_LT(e1000, 1.3 * two);  // (measured: 0.0036 and 0.0034)
  const std::vector<double> ns{50, 100, 200};
  std::vector<double> errs;
  for (double n : ns) errs.push_back(error_of("onefluid", "1e5", int(n)));
  const double order = test_support::fitted_order(ns, errs);
  std::printf("one-fluid dustywave at K = 1e5: fitted order %.2f\n", order);
  EXPECT_GT(order, 1.5);
}

TEST(OneFluidDustyWave, TenEqualSubSpeciesGiveTheOneSpeciesWave) {
  // The paper's Fig. 1 on DUSTYWAVE: one species (rho_d = 1, K = 1000) against ten equal
  // sub-species of the same grains (rho_d,j = 0.1, K_j = 100: the same tau_j). The gas and the
  // total dust must agree to 1e-10 relative, and both match the exact solution. Velocities are
  // relative to c_s, the scale of the pressure terms whose sum cancels to O(A): relative to the
  // amplitude A = 1e-4 the round-off is 1e4 times larger (measured 9.7e-10 of A).
  const auto one = run_scene("dustywave", {{"method", "onefluid"}});
  const auto ten = run_scene(
      "dustywave", {{"method", "onefluid"}, {"species", "10"}, {"rhod", "0.1"}, {"K", "100"}});
  const auto& a = one.run.final;
  const auto& b = ten.run.final;
  ASSERT_EQ(a.size(), b.size());
  double dv = 0.0, drho = 0.0, deps = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double total = 0.0;
    for (const auto& e : b.eps) total += e[i];
    dv = std::max(dv, std::abs(a.v[0][i] - b.v[0][i]));  // c_s = 1
    drho = std::max(drho, std::abs(a.rho[i] - b.rho[i]) / a.rho[i]);
    deps = std::max(deps, std::abs(a.eps[0][i] - total) / a.eps[0][i]);
  }
  std::printf(
      "ten sub-species against one: max |dv|/c_s %.2e, |drho|/rho %.2e, |d eps|/eps %.2e; "
      "v L1 %.4f and %.4f of A\n",
      dv, drho, deps, one.errors.at("v").L1 / 1e-4, ten.errors.at("v").L1 / 1e-4);
  EXPECT_LT(dv, 1e-10);
  EXPECT_LT(drho, 1e-10);
  EXPECT_LT(deps, 1e-10);
  EXPECT_LT(ten.errors.at("v").L1 / 1e-4, 0.01);
}

namespace {
/// |E_end - E_0| / |E_0| of a run (kinetic + thermal + potential).
double energy_drift(const RunResult& r) {
  return std::abs(r.totals_final.energy - r.totals_initial.energy) /
         std::abs(r.totals_initial.energy);
}
}  // namespace

TEST(OneFluidDustyWave, AdiabaticMixtureCarriesTheExactAdiabaticWave) {
  // Adiabatic gas (gamma = 5/3) with mixture particles: u~ = (1 - eps) u_g, P = (gamma - 1) rho u~
  // (eq. 24), eq. 39 and the gas's enthalpy flux relative to the barycentre (OneFluidDustPass).
  // Against the exact two-fluid adiabatic wave at 200 per wavelength: the TVA error shrinks with
  // t_s as in the isothermal case (K = 10, 30, 100: measured 0.070, 0.012, 0.0011 of A), and at
  // K = 1000 it is as small as the two-fluid method's; total energy is conserved. With the
  // internal-energy flux of Price & Laibe 2015 (--dust-energy-flux energy) the error is of first
  // order in t_s: at K = 100 measured 0.017, 15 times the enthalpy form's.
  auto run = [](const std::string& method, const std::string& K, const std::string& flux) {
    std::map<std::string, std::string> p{
        {"method", method}, {"K", K}, {"n", "200"}, {"eos", "adiabatic"}};
    if (method == "onefluid") p["dust-energy-flux"] = flux;
    const auto o = run_scene("dustywave", p);
    const double worst = test_support::worst(o.errors, &scenes::Norms::L1) / 1e-4;
    std::printf("adiabatic dustywave %s K = %s (%s): worst L1 %.4f of A; energy drift %.2e\n",
                method.c_str(), K.c_str(), flux.c_str(), worst, energy_drift(o.run));
    return std::pair{worst, energy_drift(o.run)};
  };
  const auto [e10, d10] = run("onefluid", "10", "enthalpy");
  const auto [e30, d30] = run("onefluid", "30", "enthalpy");
  const auto [e100, d100] = run("onefluid", "100", "enthalpy");
  const auto [e1000, d1000] = run("onefluid", "1000", "enthalpy");
  const auto [two, d_two] = run("twofluid", "1000", "");
  const auto [pl15, d_pl15] = run("onefluid", "100", "energy");
  EXPECT_GT(e10, 3.0 * e30);
  EXPECT_GT(e30, 3.0 * e100);
  EXPECT_LT(e1000, 1.3 * two);
  EXPECT_GT(pl15, 5.0 * e100);
  for (double drift : {d10, d30, d100, d1000, d_pl15}) EXPECT_LT(drift, 1e-10);
}

TEST(OneFluidDust, ThermalEnergyFollowsTheGasFractionWhereTheGasEnergyIsUniform) {
  // du~/dt's dust term (OneFluidDustPass) is the divergence of the gas's enthalpy flux, f u_g F
  // with f = gamma (or of its energy flux, f = 1, --dust-energy-flux energy): with a uniform gas
  // energy u_g it is f u_g div F/rho = -f u_g deps/dt exactly; and sum m du~/dt = 0 to round-off
  // for any u (the pair terms are antisymmetric). Fixed particles, so the dust term is all of
  // du~/dt. Two species on a 1D lattice.
  const int n = 64;
  const double u_gas = 1.7, pi2 = 2 * std::numbers::pi, gamma = 5.0 / 3.0;
  for (const auto& [uniform, enthalpy] :
       std::vector<std::pair<bool, bool>>{{true, true}, {true, false}, {false, true}}) {
    const double f = enthalpy ? gamma : 1.0;
    OneFluid dust{ConstTs{{0.1, 0.03}}};
    dust.energy_flux_enthalpy = enthalpy;
    Physics phys = fixed_line(dust);
    phys.gas = Adiabatic{gamma};
    ParticleSet<1> p;
    register_fields(phys, p);
    p.resize(std::size_t(n));
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) / n;
      p.x[0][i] = x;
      p.m[i] = 1.0 / n;
      p.h[i] = 1.2 / n;
      const double e1 = 0.1 * (1 + 0.5 * std::sin(pi2 * x)),
                   e2 = 0.05 * (1 - 0.5 * std::cos(pi2 * x));
      p.field(kDustTheta).of(std::size_t(i))[0] = std::asin(std::sqrt(e1));
      p.field(kDustTheta).of(std::size_t(i))[1] = std::asin(std::sqrt(e2));
      const double ug = uniform ? u_gas : u_gas * (1 + 0.3 * std::sin(2 * pi2 * x));
      p.field(kThermalEnergy).value[std::size_t(i)] = (1 - e1 - e2) * ug;
    }
    Solver<1, CubicSpline> sph(phys, unit_ring(), std::move(p));
    sph.initialise();
    const auto& sp = sph.particles();
    const Field &theta = sp.field(kDustTheta), &u = sp.field(kThermalEnergy);
    double worst = 0.0, scale = 0.0, total = 0.0, total_scale = 0.0;
    for (std::size_t a = 0; a < std::size_t(n); ++a) {
      double deps = 0.0;
      for (std::size_t j = 0; j < 2; ++j)
        deps += std::sin(2 * theta.of(a)[j]) * theta.rate[a * 2 + j];
      worst = std::max(worst, std::abs(u.rate[a] + f * u_gas * deps));
      scale = std::max(scale, std::abs(f * u_gas * deps));
      total += sp.m[a] * u.rate[a];
      total_scale += sp.m[a] * std::abs(u.rate[a]);
    }
    std::printf(
        "%s u_g, f = %.3g: max |du~/dt + f u_g deps/dt| %.2e of %.2e; sum m du~/dt %.2e "
        "of %.2e\n",
        uniform ? "uniform" : "varying", f, worst, scale, total, total_scale);
    ASSERT_GT(scale, 0.0);
    if (uniform) {
      EXPECT_LT(worst, 1e-12 * scale);
    }
    EXPECT_LT(std::abs(total), 1e-13 * total_scale);
  }
}

TEST(OneFluidDustyShock, MatchesThePerfectCouplingShockWithAndWithoutTheGasFractionInViscosity) {
  // Hutchison et al. 2018, §4.1: the dusty shock (dust-to-gas ratio 1, K = 1000, adiabatic) with
  // mixture particles against the perfect-coupling Riemann solution (sound speed c~_s), with
  // the viscosity as Phantom writes it and multiplied by 1 - eps (the paper's eq. 40).
  for (const char* factor : {"off", "on"}) {
    const auto o = run_scene("dustyshock", {{"method", "onefluid"}, {"visc-eps-factor", factor}});
    std::printf(
        "one-fluid dustyshock, visc-eps-factor %s: L1 rho_g %.4f rho_d %.4f v %.4f; "
        "energy drift %.2e\n",
        factor, o.errors.at("rho_g").L1, o.errors.at("rho_d").L1, o.errors.at("v").L1,
        energy_drift(o.run));
    for (const char* f : {"rho_g", "rho_d", "v"}) EXPECT_LT(o.errors.at(f).L1, 0.02) << f;
    EXPECT_LT(energy_drift(o.run), 1e-4);
  }
}

TEST(OneFluidDustyShock, TenEqualSubSpeciesGiveTheOneSpeciesShockToTheTimeIntegrationError) {
  // The paper's Fig. 1 on DUSTYSHOCK: one species against ten equal sub-species of the same
  // grains (eps_j = eps/10, K_j = K/10). Their rates agree to round-off (the rate test above),
  // but theta and theta_j = asin(sqrt(sin^2 theta / 10)) carry different truncation errors of
  // the integrator: in a shock, where theta changes at first order, the fields differ at that
  // order (in the linear wave, by its square: 1e-10). Measured: the difference falls as dt^2
  // (Courant factor 0.3, 0.15), both runs match the exact shock.
  auto difference = [](const std::string& ccour, const std::string& cforce) {
    const std::map<std::string, std::string> p{
        {"method", "onefluid"}, {"ccour", ccour}, {"cforce", cforce}};
    auto p10 = p;
    p10["species"] = "10";
    const auto one = run_scene("dustyshock", p), ten = run_scene("dustyshock", p10);
    const auto& a = one.run.final;
    const auto& b = ten.run.final;
    EXPECT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      double total = 0.0;
      for (const auto& e : b.eps) total += e[i];
      worst = std::max({worst, std::abs(a.v[0][i] - b.v[0][i]),  // velocities of order 1
                        std::abs(a.rho[i] - b.rho[i]) / a.rho[i],
                        std::abs(a.eps[0][i] - total) / a.eps[0][i],
                        std::abs(a.u[i] - b.u[i]) / a.u[i]});
    }
    std::printf(
        "dustyshock at ccour %s: ten sub-species against one, worst relative difference "
        "%.2e; v L1 %.4f and %.4f\n",
        ccour.c_str(), worst, one.errors.at("v").L1, ten.errors.at("v").L1);
    EXPECT_LT(ten.errors.at("v").L1, 0.02);
    return worst;
  };
  const double coarse = difference("0.3", "0.25"), fine = difference("0.15", "0.125");
  EXPECT_LT(coarse, 1e-5);        // measured 4.0e-6
  EXPECT_GT(coarse / fine, 3.0);  // second order: measured 3.5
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
