// The debug test builds really trap floating-point exceptions (fp_traps.cpp): a division by
// zero, an invalid operation and an overflow each stop the program with SIGFPE, and the
// suspension used by tests that make a NaN on purpose lets them through.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <limits>

#include "fp_traps.hpp"

namespace {

volatile double zero = 0.0, big = std::numeric_limits<double>::max(), minus_one = -1.0;

/// Killed by SIGFPE, or (under AddressSanitizer, which catches the signal and reports "FPE")
/// exited non-zero; the message is checked where there is one.
bool stopped_by_fpe(int status) {
  return (WIFSIGNALED(status) && WTERMSIG(status) == SIGFPE) ||
         (WIFEXITED(status) && WEXITSTATUS(status) != 0);
}

TEST(FpTrapsDeathTest, DivisionByZeroInvalidAndOverflowRaiseSigfpe) {
  ASSERT_TRUE(multigrain::test_support::fp_traps_on());
#if defined(__SANITIZE_ADDRESS__)
  const char* message = "FPE";
#else
  const char* message = "";
#endif
  EXPECT_EXIT(
      {
        volatile double r = 1.0 / zero;
        (void)r;
      },
      stopped_by_fpe, message);
  EXPECT_EXIT(
      {
        volatile double r = std::sqrt(minus_one);
        (void)r;
      },
      stopped_by_fpe, message);
  EXPECT_EXIT(
      {
        volatile double r = big * 2.0;
        (void)r;
      },
      stopped_by_fpe, message);
  // Without the traps the same operations finish (a control for the three above).
  EXPECT_EXIT(
      {
        multigrain::test_support::FpTrapsSuspended quiet;
        volatile double r = 1.0 / zero + std::sqrt(minus_one) + big * 2.0;
        (void)r;
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(FpTraps, SuspendedAroundADeliberateNan) {
  multigrain::test_support::FpTrapsSuspended quiet;
  volatile double r = std::sqrt(minus_one);
  EXPECT_TRUE(std::isnan(r));
}

}  // namespace
