// The one-fluid dust variables (theta, sqrt(eps rho), sqrt(dust-to-gas), eps) against
// independent truths: each gives the exact Barenblatt profile, the eps variable conserves each
// species and its bound keeps every fraction non-negative, the donor cell keeps one height's dust
// even, ten equal sub-species evolve as one with the eps variable and the limited donor cell,
// sqrt(eps rho) through a shock, and a total fraction at or above one is reported.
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
