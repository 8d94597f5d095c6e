// The C interface against the C++ library it wraps and against hand-made truths: a column of
// an exact solution equals analytic::evaluate's to the bit, the norms of a known difference are
// its mean, rms and maximum, and every bad argument is a non-zero return with a message naming
// it, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "multigrain/analytic/problem.hpp"
#include "multigrain/multigrain.h"

namespace {

TEST(CInterface, AnExactColumnIsTheLibrarysToTheBit) {
  const std::vector<double> x = {0.0, 0.1, 0.25, 0.7};
  std::vector<double> out(x.size());
  ASSERT_EQ(mg_analytic_evaluate("dustywave", "K=1000", 1.0, x.data(), x.size(), "v_g", out.data()),
            0)
      << mg_last_error();
  const multigrain::Table table =
      multigrain::analytic::evaluate("dustywave", {{"K", "1000"}}, 1.0, x);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(out[i], table.column("v_g")[i]) << i;
  EXPECT_STREQ(mg_last_error(), "");
}

TEST(CInterface, NormsOfAKnownDifferenceAreItsMeanRmsAndMaximum) {
  const std::vector<double> exact = {1, 2, 3, 4}, simulated = {1.1, 1.9, 3.3, 4.0};
  double l1 = 0, l2 = 0, linf = 0;
  ASSERT_EQ(mg_error_norms(simulated.data(), exact.data(), 4, &l1, &l2, &linf), 0);
  EXPECT_NEAR(l1, (0.1 + 0.1 + 0.3) / 4, 1e-15);
  EXPECT_NEAR(l2, std::sqrt((0.01 + 0.01 + 0.09) / 4), 1e-15);
  EXPECT_NEAR(linf, 0.3, 1e-15);
}

TEST(CInterface, BadArgumentsAreNonZeroReturnsThatNameThem) {
  const double x[2] = {0, 0.5};
  double out[2];
  const auto fails_naming = [](int rc, const std::string& name) {
    EXPECT_NE(rc, 0);
    EXPECT_NE(std::string(mg_last_error()).find(name), std::string::npos) << mg_last_error();
  };
  fails_naming(mg_analytic_evaluate("nosuch", "", 0, x, 2, "v_g", out), "nosuch");
  fails_naming(mg_analytic_evaluate("dustywave", "K=-1", 0, x, 2, "v_g", out), "K");
  fails_naming(mg_analytic_evaluate("dustywave", "K", 0, x, 2, "v_g", out), "name=value");
  fails_naming(mg_analytic_evaluate("dustywave", "", 0, x, 2, "nosuch", out), "nosuch");
  fails_naming(mg_analytic_evaluate("dustywave", "", -1, x, 2, "v_g", out), "--t");
  fails_naming(mg_analytic_evaluate("dustywave", "", 0, nullptr, 2, "v_g", out), "NULL");
  fails_naming(mg_analytic_evaluate(nullptr, "", 0, x, 2, "v_g", out), "NULL");
  double a = 0, b = 0, c = 0;
  const double nan[1] = {NAN}, one[1] = {1};
  fails_naming(mg_error_norms(nan, one, 1, &a, &b, &c), "not finite");
  fails_naming(mg_error_norms(one, one, 0, &a, &b, &c), "n:");
}

}  // namespace
