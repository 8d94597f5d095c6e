// Restart in 3D with the two-fluid slab (periodic images, cross lists, OpenMP): bit for bit as
// in 1D (test_restart.cpp). Label verification: too slow for the sanitizer build's unit set.
#include "restart_check.hpp"

namespace {

using restart_test::expect_restart_reproduces;

TEST(Restart, ThreeDimensionalTwoFluidSlabContinuesBitForBit) {
  expect_restart_reproduces("dustywave", {{"dim", "3"}, {"n", "12"}, {"tmax", "6"}}, 100);
}
}  // namespace
