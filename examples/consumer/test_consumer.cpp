// A user's own test against the installed multigrain: Phantom's two-fluid DUSTYWAVE dump
// (installed with the package) checked against the exact solution, the exact solution itself
// evaluated on arrays, and a convergence check, each with the case that must fail.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "multigrain/analytic/problem.hpp"
#include "multigrain/testing/gtest.hpp"

namespace {

using multigrain::testing::ConvergesAtOrder;
using multigrain::testing::SnapshotMatches;

// Phantom's dump: 24 particles per wavelength, K = 1000, t = 0.1, amplitude A = 1e-4 of c_s = 1.
// A linear wave this resolved is expected within 10 % of its amplitude (Phantom's L1 of v_g is
// 6.7e-6); read as if the drag were K = 1, the same particles are 1.8e-5 off: the check fails.
TEST(PhantomDump, MatchesTheExactDustyWaveWithinATenthOfItsAmplitude) {
  EXPECT_TRUE(SnapshotMatches("dustywave", {{"K", "1000"}}, PHANTOM_DUSTYWAVE, "v_g", "L1", 1e-5));
  EXPECT_TRUE(SnapshotMatches("dustywave", {{"K", "1000"}}, PHANTOM_DUSTYWAVE, "v_d", "L1", 1e-5));
  EXPECT_FALSE(SnapshotMatches("dustywave", {{"K", "1"}}, PHANTOM_DUSTYWAVE, "v_g", "L1", 1e-5));
  EXPECT_FALSE(SnapshotMatches("dustywave", {{"K", "1000"}}, PHANTOM_DUSTYWAVE, "nosuch", "L1", 1));
}

// At t = 0 the exact wave is its initial condition, v = A c_s sin(2 pi x / L) (defaults A =
// 1e-4, c_s = 1, L = 1), in gas and dust alike.
TEST(ExactSolution, IsItsInitialConditionAtTimeZero) {
  const std::vector<double> x = {0.0, 0.1, 0.25, 0.6};
  const multigrain::Table t0 = multigrain::analytic::evaluate("dustywave", {{"K", "1000"}}, 0.0, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = 1e-4 * std::sin(2 * std::numbers::pi * x[i]);
    EXPECT_NEAR(t0.column("v_g")[i], v, 1e-18) << x[i];
    EXPECT_NEAR(t0.column("v_d")[i], v, 1e-18) << x[i];
  }
  EXPECT_THROW(multigrain::analytic::evaluate("dustywave", {{"K", "-1"}}, 0.0, x),
               multigrain::ParameterError);
}

// The central difference of the exact gas velocity converges to its derivative at second
// order in the spacing, and a one-sided difference only at first: the helper tells them apart.
TEST(Convergence, CentralDifferencesAreSecondOrderAndOneSidedAreNot) {
  const double x0 = 0.1, t = 0.3;
  const auto v = [&](double x) {
    return multigrain::analytic::evaluate("dustywave", {{"K", "1000"}}, t, {x}).column("v_g")[0];
  };
  const double dv = (v(x0 + 1e-4) - v(x0 - 1e-4)) / 2e-4;  // the reference slope, error ~1e-8
  std::vector<double> resolution, central, one_sided;
  for (double h : {0.04, 0.02, 0.01}) {
    resolution.push_back(1 / h);
    central.push_back(std::abs((v(x0 + h) - v(x0 - h)) / (2 * h) - dv));
    one_sided.push_back(std::abs((v(x0 + h) - v(x0)) / h - dv));
  }
  EXPECT_TRUE(ConvergesAtOrder(resolution, central, 2.0, 0.1));
  EXPECT_FALSE(ConvergesAtOrder(resolution, one_sided, 2.0, 0.1));
  EXPECT_TRUE(ConvergesAtOrder(resolution, one_sided, 1.0, 0.1));
}

}  // namespace
