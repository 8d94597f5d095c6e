// Two-fluid runs (gas and dust particle sets coupled by drag, the paper's §2) against exact
// solutions: DUSTYBOX (Laibe & Price 2011; Phantom's case) with explicit and stiff-safe drag,
// several phases against the N-species exp(Mt), stiff drag at the gas time step, momentum
// conservation, and a clear refusal of an explicit run the drag would make endless.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "multigrain/analytic/problem.hpp"

#include "solver/scene_support.hpp"
#include "test_support.hpp"

using namespace multigrain;
using test_support::run_scene;

namespace {

double momentum_drift(const test_support::Outcome& o) {
  const auto &a = o.run.totals_initial, &b = o.run.totals_final;
  double worst = 0.0;
  for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(b.momentum[d] - a.momentum[d]));
  return worst / a.momentum_scale;
}

}  // namespace

class DustyBoxDrag : public ::testing::TestWithParam<const char*> {};

TEST_P(DustyBoxDrag, PhantomsCaseRelaxesAsExpMinus2Kt) {
  // rho_g = rho_d = 1, K = 0.35, v_d = 1, v_g = 0: dv = e^(-2Kt), every particle to 1e-4. 1D (64
  // per unit length) and 3D (12 per side), with Phantom's kernel (quintic, hfact 1.0). With the
  // cubic kernel at hfact 1.2 the lattice sum of the double-hump kernel is 1 only to 0.4 %
  // (test_drag), and the relaxation carries that error (6.1e-4 in 1D, 4.0e-4 in 3D).
  for (const char* dim : {"1", "3"}) {
    const auto o = run_scene("dustybox", {{"dim", dim},
                                          {"n", dim[0] == '1' ? "64" : "12"},
                                          {"kernel", "quintic"},
                                          {"drag", GetParam()},
                                          {"tmax", "1"}});
    const double err = std::max(o.errors.at("v_g").Linf, o.errors.at("v_d").Linf);
    std::printf("%sD %s: %ld steps, max |v - exact| = %.2e, momentum drift %.1e\n", dim, GetParam(),
                o.run.steps, err, momentum_drift(o));
    EXPECT_LT(err, 1e-4);
    EXPECT_LT(momentum_drift(o), 1e-12);
  }
}

TEST_P(DustyBoxDrag, ThreePhasesFollowTheNSpeciesRelaxation) {
  // K = 0.1, 1, 10 with different dust velocities, against exp(Mt) of the analytic library;
  // Phantom's kernel (quintic, hfact 1.0).
  const auto o = run_scene("dustybox", {{"dim", "1"},
                                        {"n", "64"},
                                        {"kernel", "quintic"},
                                        {"K", "0.1,1,10"},
                                        {"rhod", "1,1,1"},
                                        {"vd", "1,0.5,-1"},
                                        {"drag", GetParam()}});
  double err = 0.0;
  for (const char* c : {"v_g", "v_d1", "v_d2", "v_d3"}) err = std::max(err, o.errors.at(c).Linf);
  std::printf("three phases, %s: %ld steps, max |v - exact| = %.2e, momentum drift %.1e\n",
              GetParam(), o.run.steps, err, momentum_drift(o));
  // Measured 4.8e-6 explicit, 1.1e-5 implicit (the phases relaxed in turn, mirrored between the
  // half-steps: second order; all at once from the same velocities it was first order, 2.6e-3).
  EXPECT_LT(err, 1e-4);
  EXPECT_LT(momentum_drift(o), 1e-12);
}

TEST_P(DustyBoxDrag, CrossListsSurviveAnInPlaceRebuildThatWrapsPositions) {
  // Phases drifting through the periodic box at different speeds, at a small Courant factor:
  // the density pass rebuilds a set's list in place (h outgrew it), wrapping positions into the
  // box. The cross lists' periodic images must then be rebuilt too; they were not, and one
  // gas-dust pair across the boundary was lost for a step (one phase-1 particle 4.8e-4 off
  // after step 72, against 2.3e-7 for the rest).
  const auto o = run_scene("dustybox", {{"dim", "1"},
                                        {"n", "64"},
                                        {"kernel", "quintic"},
                                        {"K", "0.1,1,10"},
                                        {"rhod", "1,1,1"},
                                        {"vd", "1,0.5,-1"},
                                        {"ccour", "0.1"},
                                        {"drag", GetParam()}});
  double err = 0.0;
  for (const char* c : {"v_g", "v_d1", "v_d2", "v_d3"}) err = std::max(err, o.errors.at(c).Linf);
  std::printf("three phases at Courant 0.1, %s: max |v - exact| = %.2e\n", GetParam(), err);
  EXPECT_LT(err, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(ExplicitAndImplicit, DustyBoxDrag,
                         ::testing::Values("explicit", "implicit"));

TEST_P(DustyBoxDrag, EpsteinGrainsRelaxAsTheirStoppingTimeAndKwoksSupersonicLaw) {
  // Epstein drag (eq. 35) on grains of radius s and density 3 (tau = rho_grain s/(rho_g v_th)):
  // subsonic, the exact exp(M t) of the equivalent K; from a supersonic start (v_d = 5 c_s,
  // 1D, where each pair's projected difference is |v_d - v_g|) Kwok's correction against the
  // closed form of the relative velocity, which relaxes faster than the subsonic law would.
  const auto sub = run_scene("dustybox", {{"dim", "1"},
                                          {"n", "64"},
                                          {"kernel", "quintic"},
                                          {"sizes", "0.7,2.0"},
                                          {"rhod", "0.5,1"},
                                          {"vd", "1,-0.5"},
                                          {"supersonic", "0"},
                                          {"drag", GetParam()}});
  const double err = test_support::worst(sub.errors, &scenes::Norms::Linf);
  const auto super = run_scene("dustybox", {{"dim", "1"},
                                            {"n", "64"},
                                            {"kernel", "quintic"},
                                            {"sizes", "1.0"},
                                            {"vd", "5"},
                                            {"drag", GetParam()}});
  const double err_super = std::max(super.errors.at("v_g").Linf, super.errors.at("v_d").Linf);
  std::printf("Epstein, %s: subsonic two phases %.2e; Kwok from 5 c_s %.2e (v_d %.4f at t = 1)\n",
              GetParam(), err, err_super, super.run.final.dust_phases[0].v[0][0]);
  // Measured: explicit 2.4e-6 and 3.3e-5; implicit 5.3e-8 and 1.2e-3 (the correction is frozen
  // over a relaxation, which spans a step: 5.9e-4 when each half-step was relaxed alone).
  const bool expl = std::string(GetParam()) == "explicit";
  EXPECT_LT(err, 1e-4);
  EXPECT_LT(err_super, expl ? 1e-4 : 1.5e-3);
  EXPECT_LT(momentum_drift(super), 1e-12);
}

TEST(StiffDrag, ImplicitDragAtTheGasTimeStepReachesTheTerminalState) {
  // K = 1e6: t_s = 5e-7, the gas step ~ 5e-3 (dt/t_s ~ 1e4); the phases lock at once.
  const auto o = run_scene("dustybox", {{"dim", "3"}, {"n", "8"}, {"K", "1e6"}});
  const double dt_over_ts = o.run.dt_max / (1.0 / 2e6);
  std::printf("K = 1e6: %ld steps, dt/t_s up to %.2g, max |v - exact| = %.2e\n", o.run.steps,
              dt_over_ts, std::max(o.errors.at("v_g").Linf, o.errors.at("v_d").Linf));
  EXPECT_GT(dt_over_ts, 1e4);
  EXPECT_LT(o.run.steps, 1000);
  EXPECT_LT(std::max(o.errors.at("v_g").Linf, o.errors.at("v_d").Linf), 1e-9);
  EXPECT_LT(momentum_drift(o), 1e-12);
  // Three stiff phases, relaxed in turn: each sweep locks the gas to one phase only, and the
  // others follow over the next sweeps. With the dust lattices offset from the gas, the phases
  // slide past each other in the first step, before they are locked, and leave a velocity
  // pattern the pairwise radial drag does not act on: it stays constant after t = 0.5, and its
  // size depends on the build's rounding (Linf 8e-6 in release, 1.2e-4 in the debug build; 5e-5
  // at --ccour 0.1). Dust on the gas particles (Phantom's choice) leaves none of it.
  const auto three = run_scene("dustybox", {{"dim", "3"},
                                            {"n", "8"},
                                            {"K", "1e6,1e6,1e6"},
                                            {"rhod", "1,1,1"},
                                            {"vd", "1,0,-1"},
                                            {"offset", "0"}});
  const double err = test_support::worst(three.errors, &scenes::Norms::Linf);
  std::printf("three phases at K = 1e6: %ld steps, max |v - exact| = %.2e\n", three.run.steps, err);
  EXPECT_LT(three.run.steps, 1000);
  EXPECT_LT(err, 1e-8);  // measured 7e-10
  EXPECT_LT(momentum_drift(three), 1e-12);
}

TEST(StiffDrag, EveryStateReadIsComplete) {
  // Implicit drag does a step's last relaxation with the next step's first, unless the state
  // is read (Solver::step's `complete`). Every snapshot (outputs, a --max-steps stop, the
  // end) must be complete: one phase in a uniform box relaxes exactly, so each snapshot
  // matches e^(-2Kt) to round-off at its own time; one lacking the last half-step's drag is off
  // by O(K dt) (measured 3e-4 and 8e-4 with the completion removed).
  const scenes::SceneSetup setup =
      scenes::build_scene("dustybox", {{"dim", "1"}, {"n", "64"}, {"kernel", "quintic"}});
  for (const long max_steps : {1000000L, 7L}) {
    solver::RunOptions opt;
    opt.tmax = setup.tmax;
    opt.output_every = 0.3;  // not a multiple of the step: some steps do not land on it
    opt.max_steps = max_steps;
    double worst = 0.0;
    int snapshots = 0;
    opt.on_snapshot = [&](const solver::Snapshot& snap) {
      worst = std::max(worst, test_support::worst(setup.errors(snap), &scenes::Norms::Linf));
      ++snapshots;
    };
    const auto r = solver::run(setup.physics, setup.state, opt);
    worst = std::max(worst, test_support::worst(setup.errors(r.final), &scenes::Norms::Linf));
    std::printf("max steps %ld: %d snapshots to t = %.3g, worst |v - exact| %.2e\n", max_steps,
                snapshots, r.final.t, worst);
    EXPECT_GE(snapshots, max_steps == 7 ? 1 : 4);
    EXPECT_LT(worst, 1e-10);
  }
}

TEST(StiffDrag, ExplicitDragThatWouldTakeMillionsOfStepsIsRefused) {
  const auto message = test_support::parameter_error_message([] {
    scenes::build_scene("dustybox", {{"K", "1e6"}, {"drag", "explicit"}});
  });
  EXPECT_NE(message.find("--drag"), std::string::npos) << message;
  EXPECT_NE(message.find("implicit"), std::string::npos) << message;
}

TEST(DustyWave, OverDampingOfTheRawDragIsCuredByReconstructionAtSecondOrder) {
  // DUSTYWAVE, K = 1000, rho_d = rho_g, 1D, to one mixture period (t = sqrt 2 L/c_s), with
  // 25-400 particles per wavelength (the paper's Fig. 4; Price & Laibe 2020). Raw drag (off)
  // damps the wave unless h < c_s t_s; reconstructed to the pair midpoint (linear, MC) it
  // matches the exact solution, converging at second order. Errors relative to A.
  const std::vector<double> ns{25, 50, 100, 200, 400};
  std::map<std::string, std::vector<double>> err;
  for (const char* rec : {"off", "linear", "mc"})
    for (double n : ns) {
      const auto o = run_scene("dustywave", {{"n", std::to_string(int(n))}, {"reconstruct", rec}});
      err[std::string(rec) + "_v"].push_back(o.errors.at("v_g").L1 / 1e-4);
      err[std::string(rec) + "_vinf"].push_back(o.errors.at("v_g").Linf / 1e-4);
      err[std::string(rec) + "_rho"].push_back(o.errors.at("rho_d").L1 / 1e-4);
      std::printf("%-6s n = %3d: v_g L1 %.4f Linf %.4f, rho_d L1 %.4f (of A)\n", rec, int(n),
                  err[std::string(rec) + "_v"].back(), err[std::string(rec) + "_vinf"].back(),
                  err[std::string(rec) + "_rho"].back());
    }
  const std::size_t at100 = 2;
  // Over-damping is a property of the semi-discrete system, which explicit drag follows (the
  // paper's and Phantom's set-up): at 100 per wavelength it loses most of the amplitude
  // (measured 0.53). The implicit update at the gas step hides part of it (measured 0.14: a
  // relaxation over dt damps the mode less than the drag equations do); still over-damped.
  const auto explicit_off = run_scene("dustywave", {{"reconstruct", "off"}, {"drag", "explicit"}});
  const double off_explicit = explicit_off.errors.at("v_g").L1 / 1e-4;
  std::printf("off, explicit drag, n = 100: v_g L1 %.4f, rho_d L1 %.4f (of A)\n", off_explicit,
              explicit_off.errors.at("rho_d").L1 / 1e-4);
  EXPECT_GT(off_explicit, 0.5);
  EXPECT_GT(err["off_v"][at100], 0.1);
  // The issue asks for 2 %; measured 0.0060 with the accelerations in the relaxation (0.012
  // without them), so 1 % also guards that.
  EXPECT_LT(err["mc_v"][at100], 0.01);
  EXPECT_LT(err["mc_vinf"][at100], 0.02);  // measured 0.011
  EXPECT_LT(err["mc_rho"][at100], 0.025);  // measured 0.012
  EXPECT_LT(err["linear_v"][at100], 0.02);
  const double order = test_support::fitted_order(ns, err["mc_v"]);
  std::printf("mc fitted order %.2f, off %.2f\n", order,
              test_support::fitted_order(ns, err["off_v"]));
  EXPECT_GT(order, 1.5);  // measured 1.8
  for (std::size_t i = 0; i < ns.size(); ++i) EXPECT_LT(err["mc_v"][i], err["off_v"][i]);
}

TEST(DustyWave, DustOnTheGasParticlesOrOffsetByHalfASpacingBothWork) {
  // The default puts each dust lattice half a spacing from the gas along x; --offset 0 puts it
  // on the gas particles (Phantom's choice; D vanishes at r = 0, so a co-located pair exerts no
  // drag and the neighbours carry it). K = 1000, 100 per wavelength, one mixture period: both
  // within 1 % of A (measured 0.59 % and 0.60 % in v_g, 1.20 % and 1.22 % in rho_d).
  for (const char* offset : {"0", "1"}) {
    const auto o = run_scene("dustywave", {{"offset", offset}});
    std::printf("offset %s: v_g L1 %.4f A, rho_d L1 %.4f A\n", offset,
                o.errors.at("v_g").L1 / 1e-4, o.errors.at("rho_d").L1 / 1e-4);
    EXPECT_LT(o.errors.at("v_g").L1, 0.01e-4) << "offset " << offset;
    EXPECT_LT(o.errors.at("rho_d").L1, 0.02e-4) << "offset " << offset;
  }
}

TEST(DustyWave, StiffDragAtTheGasTimeStepGivesTheMixtureWave) {
  // K = 1e6 (t_s = 5e-7) with the stiff-safe update at the gas step: the wave at c~_s of the
  // exact solution, momentum kept; an explicit run is refused (3e6 steps).
  const auto o = run_scene("dustywave", {{"K", "1e6"}});
  std::printf("K = 1e6: %ld steps, dt/t_s up to %.2g, v_g L1 %.4f A\n", o.run.steps,
              o.run.dt_max / 5e-7, o.errors.at("v_g").L1 / 1e-4);
  EXPECT_GT(o.run.dt_max / 5e-7, 1e3);
  // Measured 0.0056 A with the accelerations in the relaxation (the terminal drift); 0.016 A
  // with drag split from the kicks.
  EXPECT_LT(o.errors.at("v_g").L1, 0.01e-4);
  EXPECT_LT(momentum_drift(o), 1e-9);
  const auto message = test_support::parameter_error_message([] {
    scenes::build_scene("dustywave", {{"K", "1e6"}, {"drag", "explicit"}});
  });
  EXPECT_NE(message.find("--drag"), std::string::npos) << message;
}

TEST(DustyWave, FourPhasesAgainstTheNSpeciesSolution) {
  // Four phases of different drag (K = 1, 3, 10, 30, rho_d,j = 1/4): every field within 1 % of A.
  const auto o = run_scene("dustywave",
                           {{"K", "1,3,10,30"}, {"rhod", "0.25,0.25,0.25,0.25"}, {"tmax", "0.5"}});
  const double worst = test_support::worst(o.errors, &scenes::Norms::L1) / 1e-4;
  std::printf("four phases: worst L1 %.4f A over %zu fields\n", worst, o.errors.size());
  EXPECT_EQ(o.errors.size(), 10u);
  EXPECT_LT(worst, 0.01);  // measured 0.0076
}

TEST(DustyWave, FourPhasesOfBenitezLlambay2019Table2) {
  // The held-back multi-species case: Benitez-Llambay et al. 2019 (ApJS 241, 25), Table 2 (gas and
  // four dust species; the analytic library reproduces their eigenmode, analytic_test_dustywave),
  // set up as --tau and --rhod with --species, started from our standing wave. 200 particles per
  // wavelength, to t = 0.5 (half a damping time of their slowest mode).
  const auto o = run_scene("dustywave", {{"species", "4"},
                                         {"rhod", "0.1,0.233333,0.366667,0.5"},
                                         {"tau", "0.1,0.215443,0.464159,1.0"},
                                         {"n", "200"},
                                         {"tmax", "0.5"}});
  const double worst = test_support::worst(o.errors, &scenes::Norms::L1) / 1e-4;
  std::printf("Benitez-Llambay four phases: worst L1 %.4f A over %zu fields\n", worst,
              o.errors.size());
  EXPECT_EQ(o.errors.size(), 10u);
  EXPECT_LT(worst, 0.005);  // measured 0.0024 with the constant-tau law as given (0.0019 as K)
}

TEST(DustyWave, AdiabaticGasIsHeatedByDragAndKeepsTheTotalEnergy) {
  // eq. 11: the kinetic energy the drag removes heats the gas. Against the adiabatic exact
  // solution, K = 1 and 100, both drag updates: the wave within 2 % of A, momentum to
  // round-off, and the total energy (kinetic of both phases + thermal) kept: to round-off in
  // the explicit runs; the stiff-safe update measured 2e-13 (K = 100) and 9e-13 (K = 1) with
  // the drag-aware predictor, 4e-10 without it.
  for (const char* drag : {"explicit", "implicit"})
    for (const char* K : {"1", "100"}) {
      const auto o = run_scene("dustywave", {{"eos", "adiabatic"}, {"K", K}, {"drag", drag}});
      const auto &a = o.run.totals_initial, &b = o.run.totals_final;
      const double energy = std::abs(b.energy - a.energy) / std::abs(a.energy);
      std::printf("adiabatic, %s, K = %s: v_g L1 %.4f A, rho_d L1 %.4f A, energy drift %.1e\n",
                  drag, K, o.errors.at("v_g").L1 / 1e-4, o.errors.at("rho_d").L1 / 1e-4, energy);
      EXPECT_LT(o.errors.at("v_g").L1, 0.02e-4);
      EXPECT_LT(o.errors.at("rho_d").L1, 0.02e-4);
      EXPECT_LT(momentum_drift(o), 1e-10);
      EXPECT_LT(energy, std::string(drag) == "explicit" ? 1e-12 : 5e-12);
    }
}

namespace {

/// Total variation of v along x over |x| < 0.5, minus that of the exact solution at the same
/// points: the variation the scheme adds (oscillations), relative to the exact one.
double excess_variation(const solver::Snapshot& s, bool dust) {
  const auto& x = dust ? s.dust_phases[0].x[0] : s.x[0];
  const auto& v = dust ? s.dust_phases[0].v[0] : s.v[0];
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i]) < 0.5) pts.emplace_back(x[i], v[i]);
  std::sort(pts.begin(), pts.end());
  std::vector<double> xs;
  for (const auto& p : pts) xs.push_back(p.first);
  const auto& problem = analytic::find_problem("dustyshock");
  const auto exact = problem.evaluate(ParamValues::parse(problem.params, {}), s.t, xs);
  const auto& ve = exact.column(dust ? "v_d" : "v_g");
  double tv = 0.0, tv_exact = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    tv += std::abs(pts[i].second - pts[i - 1].second);
    tv_exact += std::abs(ve[i] - ve[i - 1]);
  }
  return (tv - tv_exact) / tv_exact;
}

}  // namespace

TEST(DustyShock, LimitedReconstructionAddsNoOscillationsAndMatchesTheCoupledShock) {
  // Dust-to-gas ratio 1, K = 1000 (t_s = 2.5e-4 at the right state): the unlimited slope
  // (linear) lets the reconstruction overshoot at the shock and contact, the MC limit does not
  // (physics.md §2); both within a few per cent of the perfect-coupling solution in L1.
  std::map<std::string, double> tv;
  for (const char* rec : {"linear", "mc"}) {
    const auto o = run_scene("dustyshock", {{"reconstruct", rec}});
    tv[rec] = excess_variation(o.run.final, false);
    const double tv_dust = excess_variation(o.run.final, true);
    std::printf(
        "%-6s: v_g L1 %.4f, v_d L1 %.4f, rho_g L1 %.4f; excess variation gas %.3f dust "
        "%.3f\n",
        rec, o.errors.at("v_g").L1, o.errors.at("v_d").L1, o.errors.at("rho_g").L1, tv[rec],
        tv_dust);
    EXPECT_LT(o.errors.at("v_g").L1, 0.03);
    EXPECT_LT(o.errors.at("v_d").L1, 0.03);
    EXPECT_LT(o.errors.at("rho_g").L1, 0.02);
    // Total energy (kinetic of both phases + thermal) of the adiabatic tube at the gas step
    // (dt/t_s ~ 10): measured 7.4e-5 with the drag-aware predictor, 1.5e-3 without it (the
    // evaluation then saw the gas at v^n + dt a^n, off by the momentum the dust takes).
    const auto &a = o.run.totals_initial, &b = o.run.totals_final;
    EXPECT_LT(std::abs(b.energy - a.energy) / std::abs(a.energy), 3e-4) << rec;
  }
  EXPECT_LT(tv["mc"], 0.5 * tv["linear"]);  // measured 0.086 against 0.26
}
