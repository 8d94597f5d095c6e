// The SPH gas solver against independent truths: exact sound wave (second-order convergence in
// 1D; 3D equals 1D), exact Sod solution (bound and first-order convergence), conservation of
// momentum (round-off) and energy (integrator order), hydrostatic equilibrium, determinism
// across thread counts, and clear errors for bad scene parameters.
// Over 400 lines: seventeen tests of one solver path (the gas), sharing the scene runner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <tuple>

#include "multigrain/analytic/settling.hpp"
#include "multigrain/common/params.hpp"
#include "multigrain/scenes/scenes.hpp"

#include "solver/scene_support.hpp"
#include "test_support.hpp"

using namespace multigrain;
using namespace multigrain::solver;
using namespace multigrain::scenes;

namespace {

using test_support::Outcome;
using test_support::run_scene;

using multigrain::test_support::fitted_order;

}  // namespace

TEST(SoundWave1D, VelocityConvergesAtSecondOrder) {
  std::vector<double> ns{32, 64, 128, 256}, errs;
  for (double n : ns) {
    // h tolerance well below the wave amplitude 1e-4, so it does not limit the error.
    const auto o = run_scene("soundwave", {{"n", std::to_string(int(n))}, {"htol", "1e-10"}});
    errs.push_back(o.errors.at("v_g").L1);
    std::printf("soundwave 1D n=%4d: L1(v) = %.4e (amplitude 1e-4), steps %ld\n", int(n),
                errs.back(), o.run.steps);
  }
  const double order = fitted_order(ns, errs);
  std::printf("fitted order %.3f\n", order);
  EXPECT_GE(order, 1.8);
  EXPECT_LT(errs.back(), 2e-3 * 1e-4);  // 0.2% of the amplitude at 256 particles
}

TEST(SoundWave3D, MatchesOneDimensionalWave) {
  const auto one = run_scene("soundwave", {{"n", "32"}, {"htol", "1e-10"}});
  const auto three = run_scene("soundwave", {{"n", "32"}, {"dim", "3"}, {"htol", "1e-10"}});
  const double e1 = one.errors.at("v_g").L1, e3 = three.errors.at("v_g").L1;
  std::printf("L1(v) against exact: 1D %.4e, 3D %.4e\n", e1, e3);
  // Same x lattice: particle i of every 3D row sits at the x of 1D particle i (mod n).
  const auto& s1 = one.run.final;
  const auto& s3 = three.run.final;
  double diff = 0.0;
  for (std::size_t a = 0; a < s3.size(); ++a) diff += std::abs(s3.v[0][a] - s1.v[0][a % 32]);
  diff /= double(s3.size());
  std::printf("L1(v_3D - v_1D) = %.4e\n", diff);
  EXPECT_LT(e3, 1.5 * e1 + 1e-3 * 1e-4);
  EXPECT_LT(diff, 0.5 * e1 + 1e-3 * 1e-4);
}

TEST(SoundWave3D, ClosePackedLatticeMatchesOneDimensionalWave) {
  const auto one = run_scene("soundwave", {{"n", "32"}, {"htol", "1e-10"}});
  const auto close =
      run_scene("soundwave", {{"n", "32"}, {"dim", "3"}, {"lattice", "close"}, {"htol", "1e-10"}});
  const double e1 = one.errors.at("v_g").L1, e3 = close.errors.at("v_g").L1;
  std::printf("L1(v) against exact: 1D %.4e, 3D close-packed %.4e\n", e1, e3);
  EXPECT_LT(e3, 1.5 * e1 + 1e-3 * 1e-4);
}

TEST(Sod, DensityErrorBoundAt400AndFirstOrderConvergence) {
  std::vector<double> ns{200, 400, 800}, errs;
  for (double n : ns) {
    const auto o = run_scene("sod", {{"n", std::to_string(int(n))}});
    errs.push_back(o.errors.at("rho_g").L1);
    std::printf("sod n=%4d: L1(rho) = %.4e, momentum drift %.2e, energy drift %.2e\n", int(n),
                errs.back(), std::abs(o.run.totals_final.momentum[0]),
                std::abs(o.run.totals_final.energy / o.run.totals_initial.energy - 1));
    // Momentum: exactly zero initially; the antisymmetric pair force keeps it at round-off.
    EXPECT_LT(std::abs(o.run.totals_final.momentum[0]), 1e-14);
  }
  const double order = fitted_order(ns, errs);
  std::printf("fitted order %.3f\n", order);
  EXPECT_LT(errs[1], 7.5e-3);  // n = 400 (left state): bound on L1(rho) over |x| < 0.5
  EXPECT_GE(order, 0.75);  // measured 0.80: the contact discontinuity converges below first order
}

TEST(Conservation, EnergyConservedToSecondOrderInTimeStep) {
  // Adiabatic, no viscosity or conductivity: energy error of KDK leapfrog scales as dt^2.
  std::vector<double> drift;
  for (const char* c : {"0.2", "0.1"}) {
    const auto o = run_scene("soundwave", {{"n", "64"},
                                           {"eos", "adiabatic"},
                                           {"amp", "0.05"},
                                           {"ccour", c},
                                           {"cforce", c},
                                           {"htol", "1e-12"}});
    drift.push_back(std::abs(o.run.totals_final.energy - o.run.totals_initial.energy) /
                    o.run.totals_initial.energy);
    std::printf("ccour %s: relative energy error %.3e\n", c, drift.back());
  }
  EXPECT_LT(drift[0], 1e-6);
  EXPECT_GT(drift[0] / drift[1], 3.0);  // ~4 for second order
}

TEST(Conservation, MomentumConservedToRoundOffIn3D) {
  const auto o = run_scene(
      "soundwave",
      {{"n", "16"}, {"dim", "3"}, {"amp", "0.1"}, {"alpha", "1"}, {"beta", "2"}, {"tmax", "0.3"}});
  const auto& a = o.run.totals_initial;
  const auto& b = o.run.totals_final;
  for (int d = 0; d < 3; ++d)
    EXPECT_LT(std::abs(b.momentum[d] - a.momentum[d]), 1e-13 * a.momentum_scale) << "axis " << d;
  // The bound is relative to sum m |v|: the wave must carry momentum for it to mean anything.
  EXPECT_GT(a.momentum_scale, 1e-3 * a.mass);
}

TEST(HydrostaticColumn, OneDimensionalColumnStaysInEquilibriumFor10Orbits) {
  // A column to 4H: the free surface at the top (missing neighbours) then carries too little
  // mass to disturb |z| < 1.5H. (3D: see the long test.)
  const auto o = run_scene("settling-gas", {{"dim", "1"}, {"n", "300"}, {"zmax", "4"}});
  std::printf("1D column, 10 orbits: L1(rho/rho0) = %.3e, max |v|/cs = %.3e (|z| < 1.5H)\n",
              o.errors.at("rho_g").L1, o.errors.at("v_g").Linf);
  EXPECT_LT(o.errors.at("rho_g").L1, 5e-3);  // measured 2.1e-3
  EXPECT_LT(o.errors.at("v_g").Linf, 1e-2);  // measured 3.9e-3
}

TEST(HydrostaticColumn, ThreeDimensionalColumnStaysInEquilibriumFor10Orbits) {
  // Defaults: 8 x 8 particles across a 0.5H periodic box at the midplane, layered lattice to
  // 4H (open z), kernels at the top spanning several periodic images.
  const auto o = run_scene("settling-gas", {{"threads", "2"}});
  const auto& v = o.errors.at("v_g");
  std::printf(
      "3D column (%zu particles), 10 orbits in %.1f s: L1(rho/rho0) = %.3e, "
      "|v_z|/cs: L1 %.3e, L2 %.3e, max %.3e (|z| < 1.5H)\n",
      o.run.final.size(), o.run.wall_seconds, o.errors.at("rho_g").L1, v.L1, v.L2, v.Linf);
  EXPECT_LT(o.errors.at("rho_g").L1, 8e-3);  // measured 4.1e-3 (release), 4.3e-3 (debug)
  // The column relaxes from the lattice through a decaying transient (max |v_z| 2.8e-2 cs at 2
  // orbits, 2.4e-3 at 20). At 10 orbits the maximum over particles depends on the phase of that
  // transient and so on round-off: 2.3e-3 to 7.1e-3 with different summation orders, 1.01e-2 in
  // the debug build (no FMA contraction, other SIMD width). The bounds are therefore on the
  // particle averages, which are robust, with a looser one on the maximum.
  EXPECT_LT(v.L1, 1e-3);    // measured 2.4e-4 (release), 3.6e-4 (debug)
  EXPECT_LT(v.L2, 2e-3);    // measured 3.9e-4 (release), 6.2e-4 (debug)
  EXPECT_LT(v.Linf, 3e-2);  // below the 2-orbit transient
}

TEST(HydrostaticColumn, RelaxedSettlingColumnMovesLessThanTheLatticeItWasPlacedOn) {
  // The settling scene's 3D column cut at the dust top (--zgas 3) and relaxed (quenched, the dust
  // frozen in place) for an orbit (--relax) against the same column unrelaxed: after one orbit
  // of settling, the speeds below 2.5 H, which are zero in hydrostatic equilibrium, are far
  // smaller (measured rms 2.5e-3 against 1.8e-2, max 2.3e-2 against 7.8e-2, in units of c_s).
  std::map<std::string, std::pair<double, double>> speed;  // rms, max
  for (const char* relax : {"0", "-1"}) {
    const auto o = run_scene("settling", {{"dim", "3"},
                                          {"n", "8"},
                                          {"species", "2"},
                                          {"orbits", "1"},
                                          {"outputs", "0"},
                                          {"relax", relax},
                                          {"zgas", "3"},
                                          {"threads", "2"}});
    const auto& f = o.run.final;
    double sum = 0.0, top = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::abs(f.x[2][i]) > 2.5) continue;
      const double v2 = f.v[0][i] * f.v[0][i] + f.v[1][i] * f.v[1][i] + f.v[2][i] * f.v[2][i];
      sum += v2;
      top = std::max(top, std::sqrt(v2));
      ++count;
    }
    speed[relax] = {std::sqrt(sum / double(count)), top};
    std::printf("--relax %s: rms |v| %.3e, max %.3e (|z| < 2.5 H)\n", relax, speed[relax].first,
                speed[relax].second);
  }
  EXPECT_LT(speed["-1"].first, 0.5 * speed["0"].first);
  EXPECT_LT(speed["-1"].second, 0.75 * speed["0"].second);
}

TEST(HydrostaticColumn, GasAboveTheDustKeepsTheSettlingColumnFromRising) {
  // A column cut at the dust top (--zgas 3) lacks the 0.27 % of the Gaussian's mass above 3 H
  // and expands towards the lighter Gaussian that holds the rest: by mass conservation every
  // layer rises, +0.015 H at 1.7 H and +0.027 H at 2 H, so the gas at 1.5-2.5 H moves up. With
  // a scale height of gas above the dust (the default) 6e-5 of the mass is missing and the
  // rise is 400x smaller. Measured: the mean outward velocity at 1.5-2.5 H after an orbit,
  // unrelaxed, 3D, 8 across: +4.0e-2 cut, +9.2e-4 not.
  std::map<std::string, double> rise;
  for (const char* zgas : {"3", "-1"}) {
    const auto o = run_scene("settling", {{"dim", "3"},
                                          {"n", "8"},
                                          {"species", "2"},
                                          {"orbits", "1"},
                                          {"outputs", "0"},
                                          {"relax", "0"},
                                          {"zgas", zgas},
                                          {"threads", "2"}});
    const auto& f = o.run.final;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double z = f.x[2][i];
      if (std::abs(z) < 1.5 || std::abs(z) > 2.5) continue;
      sum += z > 0 ? f.v[2][i] : -f.v[2][i];
      ++count;
    }
    rise[zgas] = sum / double(count);
    std::printf("--zgas %s: mean outward v_z at 1.5-2.5 H %.3e (%zu particles)\n", zgas, rise[zgas],
                count);
  }
  EXPECT_GT(rise["3"], 1e-2);
  EXPECT_LT(rise["-1"], 0.2 * rise["3"]);
}

TEST(HydrostaticColumn, TheSettlingMixtureStartsInItsOwnBalance) {
  // The settling scene places the mixture in its hydrostatic balance with the dust's weight
  // borne by the gas (analytic::SettlingMixtureColumn's initial state: below the dust top a
  // Gaussian of scale height H/sqrt(1 + dtg)). With dtg = 0.1 and grains too small to drift
  // (0.1 nm: tau Omega ~ 4e-7), a column placed as the gas Gaussian times (1 + dtg) would
  // contract by 5 % in height (0.05 H at 1 H); in balance it moves no more than a column of gas
  // alone (dtg 1e-6), whose open top and SPH discretisation set the floor. 1D, 400 particles,
  // one orbit, unrelaxed, below 1.5 H.
  std::map<std::string, std::pair<double, double>> drift;  // dtg -> rms v, largest displacement
  for (const char* dtg : {"1e-6", "0.1"}) {
    const auto setup = multigrain::scenes::build_scene(
        "settling", {{"n", "400"}, {"sizes", "1e-4"}, {"dtg", dtg}, {"orbits", "1"}});
    multigrain::solver::RunOptions opt;
    opt.tmax = setup.tmax;
    const auto f = multigrain::solver::run(setup.physics, setup.state, opt).final;
    const auto& s = setup.state;
    double v2 = 0.0, moved = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::abs(s.x[0][i]) > 1.5) continue;
      v2 += f.v[0][i] * f.v[0][i];
      moved = std::max(moved, std::abs(f.x[0][i] - s.x[0][i]));
      ++count;
    }
    drift[dtg] = {std::sqrt(v2 / double(count)), moved};
    std::printf("dtg %s: below 1.5 H rms v_z %.2e cs, largest displacement %.2e H\n", dtg,
                drift[dtg].first, moved);
  }
  EXPECT_LT(drift["0.1"].second, 1e-2);
  EXPECT_LT(drift["0.1"].second, 2 * drift["1e-6"].second + 1e-3);
  EXPECT_LT(drift["0.1"].first, 2 * drift["1e-6"].first + 1e-3);
}

TEST(HydrostaticColumn, SettlingColumnHoldsTheReferencesDustToRoundOff) {
  // The dust top is placed to the mass: each species' dust is the reference column's (its
  // eps_j times the mixture mass below the dust top), whatever the particles' heights, in 1D
  // and in a relaxed 3D column. Placed on whole particles it was off by up to half a
  // particle's dust (1D, 400 particles: ~1e-3 of it).
  const analytic::SettlingMixtureColumn reference{analytic::SettlingColumnSetup{}};
  const analytic::SettlingDisc& disc = reference.setup().disc;
  const double mass_unit = disc.rho_g0 * disc.scale_height();
  for (const auto& [dim, n, relax] : {std::tuple{"1", "400", "0"}, std::tuple{"1", "333", "0"},
                                      std::tuple{"3", "8", "0"}, std::tuple{"3", "8", "0.05"}}) {
    const auto o = run_scene("settling", {{"dim", dim},
                                          {"n", n},
                                          {"Lxy", "0.5"},
                                          {"relax", relax},
                                          {"orbits", "1e-6"},
                                          {"outputs", "0"}});
    const auto& f = o.run.final;
    const double area = std::string(dim) == "3" ? 0.5 * 0.5 : 1.0;  // the 3D column's --Lxy^2
    for (std::size_t j = 0; j < f.eps.size(); ++j) {
      double dust = 0.0;
      for (std::size_t i = 0; i < f.size(); ++i) dust += f.m[i] * f.eps[j][i];
      const double expected = 2.0 * area * reference.dust_mass(j) / mass_unit;
      EXPECT_NEAR(dust / expected, 1.0, 1e-10)
          << "dim " << dim << ", n " << n << ", relax " << relax << ", species " << j + 1;
    }
  }
}

TEST(HydrostaticColumn, SettlingFrontErrorsOfADustLadenColumnAreFinite) {
  // At dtg 100 the mixture is 99 % dust, t~_s = tau_j - sum_k eps_k tau_k is nearly zero and
  // the reference's fronts barely leave the dust top: a front that has fallen less than 1e-6 H
  // reports 0 and unresolved, never the 1e299 of a division by the vanishing fall.
  const auto extra =
      run_scene("settling", {{"n", "100"}, {"dtg", "100"}, {"orbits", "0.5"}}, true).extra;
  // (The single-grain ODE starts at zmax = 3 H, far above this column's dust top at ~0.3 H:
  // its errors are large, and must still be finite.)
  for (const char* key : {"front_rel_error", "front_rel_error_ode", "front_height", "front_spacing",
                          "front_error_spacings", "front_fallen_spacings"})
    for (const double v : extra.at(key)) EXPECT_TRUE(std::isfinite(v)) << key;
  for (const double v : extra.at("front_rel_error")) EXPECT_LT(std::abs(v), 1e3);
  const auto& rel = extra.at("front_rel_error");
  const auto& resolved = extra.at("front_resolved");
  for (std::size_t j = 0; j < rel.size(); ++j)
    if (rel[j] == 0.0) {
      EXPECT_EQ(resolved[j], 0.0) << "species " << j;
    }
}

TEST(HydrostaticColumn, SettlingFrontSpacingsAreTheColumnsOwnResolutionAtTheFront) {
  // The front error in particle spacings is the front error over the spacing at the reference
  // front, and that spacing is the column's m/rho there: in 1D the particles hold equal mass,
  // so after 2 orbits (the gas column in balance hardly moves) it is m over the Gaussian
  // column's density at that height (independent of the particles), to within the column's
  // variation across a spacing; it grows with height, as the density falls.
  for (const int dim : {1, 3}) {
    std::map<std::string, std::string> params{{"orbits", "2"}, {"dim", std::to_string(dim)}};
    params["n"] = dim == 1 ? "800" : "8";
    const auto extra = run_scene("settling", params, true).extra;
    const auto& spacing = extra.at("front_spacing");
    const auto& exact = extra.at("front_height_exact");
    const auto& height = extra.at("front_height");
    const auto& err = extra.at("front_error_spacings");
    const auto& fallen = extra.at("front_fallen_spacings");
    int compared = 0;
    for (std::size_t j = 0; j < spacing.size(); ++j) {
      EXPECT_GT(spacing[j], 0.0) << "dim " << dim << ", species " << j + 1;
      // 1D: equal masses m = M/n of the column M ~ sqrt(2 pi) rho_g0 H (gas to 4 H, 1 % dust
      // below 3 H), so m/rho ~ sqrt(2 pi)/n exp(z^2/2) in H, where rho varies little across a
      // spacing.
      if (dim == 1 && exact[j] * spacing[j] < 0.25) {
        ++compared;
        EXPECT_NEAR(spacing[j] / (std::sqrt(2.0 * std::numbers::pi) / 800.0 *
                                  std::exp(0.5 * exact[j] * exact[j])),
                    1.0, 0.1)
            << "species " << j + 1 << " at " << exact[j] << " H";
      }
      EXPECT_NEAR(err[j] * spacing[j], height[j] - exact[j], 1e-12) << "dim " << dim;
      EXPECT_GE(fallen[j], 0.0) << "dim " << dim;
      for (std::size_t k = 0; k < spacing.size(); ++k)
        if (exact[k] < exact[j] - 0.3) {
          EXPECT_LT(spacing[k], spacing[j])
              << "dim " << dim << ", species " << k + 1 << " below " << j + 1;
          // 1D: m/rho with rho ~ exp(-z^2/2) (the dust-laden column's scale height is within
          // a few per cent of H at dtg 0.01, the default), where the density varies little
          // across a spacing (z times the spacing small: not at the coarse top).
          if (dim == 1 && exact[j] * spacing[j] < 0.25 && exact[k] * spacing[k] < 0.25) {
            const double expected = std::exp(0.5 * (exact[j] * exact[j] - exact[k] * exact[k]));
            EXPECT_NEAR(spacing[j] / spacing[k] / expected, 1.0, 0.15)
                << "species " << j + 1 << " at " << exact[j] << " H over " << k + 1 << " at "
                << exact[k] << " H";
          }
        }
    }
    if (dim == 1) {
      EXPECT_GE(compared, 3) << "fronts where the spacing could be checked";
    }
  }
}

TEST(HydrostaticColumn, TheTvaCapLeavesAResolvedLargeGrainFrontWhereTheFluxLimiterHoldsItBack) {
  // The dust-flux limiter caps tau at h/c_s, which tightens as h shrinks: in 1D at 800
  // particles it holds the 1 mm grains (St 0.06 at 2 H, above h/H there) back, where the TVA
  // cap (--dust-flux-limit tva: tau capped at 1/Omega, St = 1) leaves them to the reference.
  // Measured at 3 orbits: on +18.7 %, tva +0.08 % of the distance fallen (off: the same bits
  // as tva, St < 1 in the whole column).
  std::map<std::string, double> front;
  for (const char* limit : {"on", "tva"}) {
    const auto o = run_scene("settling",
                             {{"n", "800"},
                              {"sizes", "1000"},
                              {"orbits", "3"},
                              {"outputs", "0"},
                              {"threads", "1"},
                              {"dust-flux-limit", limit}},
                             true);
    front[limit] = o.extra.at("front_rel_error").at(0);
  }
  EXPECT_LT(std::abs(front["tva"]), 0.01);
  EXPECT_GT(front["on"], 0.05);
  // Where St > 1 the cap acts: 1 cm grains (St = 1 at 2.2 H, ~3 at 2.6 H) leave the top more
  // slowly under it. Measured after 0.02 orbits, the dust above 2.5 H: 1.10e-4 with the cap,
  // 2.43e-5 without.
  std::map<std::string, double> above;
  for (const char* limit : {"off", "tva"}) {
    const auto o = run_scene("settling", {{"n", "200"},
                                          {"sizes", "10000"},
                                          {"orbits", "0.02"},
                                          {"outputs", "0"},
                                          {"dust-flux-limit", limit}});
    double high = 0.0;
    for (std::size_t i = 0; i < o.run.final.size(); ++i) {
      ASSERT_TRUE(std::isfinite(o.run.final.eps[0][i]));
      if (std::abs(o.run.final.x[0][i]) > 2.5) high += o.run.final.m[i] * o.run.final.eps[0][i];
    }
    above[limit] = high;
  }
  EXPECT_GT(above["tva"], 2.0 * above["off"]) << "the cap did not act where St > 1";
}

TEST(Determinism, SameBitsWithOneAndTwoThreads) {
  // 3D wave with 32 x 12 x 12 > 4096 particles, so the threaded code paths are used.
  std::map<std::string, std::string> p = {{"n", "32"},     {"dim", "3"},   {"ny", "12"},
                                          {"amp", "0.01"}, {"alpha", "1"}, {"tmax", "0.1"}};
  p["threads"] = "1";
  const auto one = run_scene("soundwave", p);
  p["threads"] = "2";
  const auto two = run_scene("soundwave", p);
  ASSERT_EQ(one.run.steps, two.run.steps);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(one.run.final.x[d], two.run.final.x[d]);
  EXPECT_EQ(one.run.final.v[0], two.run.final.v[0]);
  EXPECT_EQ(one.run.final.rho, two.run.final.rho);
}

TEST(SceneParameters, BadValuesAreClearErrors) {
  auto message = [](const std::string& scene, const std::map<std::string, std::string>& p) {
    return multigrain::test_support::parameter_error_message([&] { build_scene(scene, p); });
  };
  EXPECT_NE(message("soundwave", {{"n", "-4"}}).find("--n"), std::string::npos);
  EXPECT_NE(message("soundwave", {{"kernel", "gaussian"}}).find("--kernel"), std::string::npos);
  EXPECT_NE(message("sod", {{"n", "401"}}).find("--n"), std::string::npos);
  EXPECT_NE(message("sod", {{"tmax", "0.5"}}).find("--tmax"), std::string::npos);
  EXPECT_NE(message("settling-gas", {{"zmax", "0"}}).find("--zmax"), std::string::npos);
  EXPECT_THROW(find_scene("nosuchscene"), ParameterError);
}
