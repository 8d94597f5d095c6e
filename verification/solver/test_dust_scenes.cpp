// One-fluid dust scenes against their exact solutions: dust diffusion against Barenblatt (Price &
// Laibe 2015's test, 1D and 3D) with its convergence and its stability up to the stated C_dust,
// the dust-mass drift of the integrator at second order in dt, the one-fluid DUSTYWAVE (the TVA
// error shrinking with the stopping time, ten equal sub-species, the adiabatic wave), the
// thermal energy of the mixture, and the one-fluid dusty shock against the perfect-coupling shock.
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
