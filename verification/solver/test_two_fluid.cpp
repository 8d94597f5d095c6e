// Two-fluid runs (gas and dust particle sets coupled by drag, the paper's §2) against exact
// solutions: DUSTYBOX (Laibe & Price 2011; Phantom's case) with explicit and stiff-safe drag,
// several phases against the N-species exp(Mt), stiff drag at the gas time step, momentum
// conservation, and a clear refusal of an explicit run the drag would make endless.
#include <gtest/gtest.h>

#include <cmath>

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
  // rho_g = rho_d = 1, K = 0.35, v_d = 1, v_g = 0: dv = e^(-2Kt). 1D (64 per unit length) and
  // 3D (12 per side). The bound is the SPH interpolation of the drag: the lattice sum of the
  // double-hump kernel is 1 to 0.4 % at hfact 1.2 (test_drag), so the rate carries that error;
  // Phantom quotes 1e-4 for its 24^3 test.
  for (const char* dim : {"1", "3"}) {
    const auto o = run_scene(
        "dustybox",
        {{"dim", dim}, {"n", dim[0] == '1' ? "64" : "12"}, {"drag", GetParam()}, {"tmax", "1"}});
    const double err = std::max(o.errors.at("v_g").Linf, o.errors.at("v_d").Linf);
    std::printf("%sD %s: %ld steps, max |v - exact| = %.2e, momentum drift %.1e\n", dim, GetParam(),
                o.run.steps, err, momentum_drift(o));
    EXPECT_LT(err, 1e-3);  // measured 6.1e-4 (1D), 3.5e-4 (3D)
    EXPECT_LT(momentum_drift(o), 1e-12);
  }
}

TEST_P(DustyBoxDrag, ThreePhasesFollowTheNSpeciesRelaxation) {
  // K = 0.1, 1, 10 with different dust velocities, against exp(Mt) of the analytic library.
  const auto o = run_scene("dustybox", {{"dim", "1"},
                                        {"n", "64"},
                                        {"K", "0.1,1,10"},
                                        {"rhod", "1,1,1"},
                                        {"vd", "1,0.5,-1"},
                                        {"drag", GetParam()}});
  double err = 0.0;
  for (const char* c : {"v_g", "v_d1", "v_d2", "v_d3"}) err = std::max(err, o.errors.at(c).Linf);
  std::printf("three phases, %s: %ld steps, max |v - exact| = %.2e, momentum drift %.1e\n",
              GetParam(), o.run.steps, err, momentum_drift(o));
  // Measured 7.1e-4 explicit (the lattice sum of D), 3.9e-3 implicit: the pairwise relaxation
  // is exact for one phase in a uniform box but first order in dt for several (each pair relaxes
  // at the gas total rate plus its own phase rate, not at the eigenrates of M).
  EXPECT_LT(err, 6e-3);
  EXPECT_LT(momentum_drift(o), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(ExplicitAndImplicit, DustyBoxDrag,
                         ::testing::Values("explicit", "implicit"));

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
}

TEST(StiffDrag, ExplicitDragThatWouldTakeMillionsOfStepsIsRefused) {
  const auto message = test_support::parameter_error_message([] {
    scenes::build_scene("dustybox", {{"K", "1e6"}, {"drag", "explicit"}});
  });
  EXPECT_NE(message.find("--drag"), std::string::npos) << message;
  EXPECT_NE(message.find("implicit"), std::string::npos) << message;
}
