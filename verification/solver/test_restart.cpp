// Restart: a run continued from a checkpoint (through its HDF5 file) reproduces the
// uninterrupted run bit for bit, for each integrator and physics a checkpoint must carry:
// two-fluid implicit drag with MC reconstruction (the deferred relaxation, cross lists),
// explicit drag, an adiabatic shock tube (u and its rate, viscosity), one-fluid dust on moving
// particles (theta_j, the dust-mass reference) and on fixed ones (Heun).
#include "restart_check.hpp"

namespace {

using restart_test::expect_restart_reproduces;

TEST(Restart, TwoFluidImplicitDragWithReconstructionContinuesBitForBit) {
  expect_restart_reproduces("dustywave", {{"dim", "1"}, {"n", "100"}, {"tmax", "1"}}, 200);
}

TEST(Restart, TwoFluidExplicitDragContinuesBitForBit) {
  expect_restart_reproduces(
      "dustybox", {{"dim", "1"}, {"n", "32"}, {"drag", "explicit"}, {"K", "100"}, {"tmax", "1"}},
      100);
}

TEST(Restart, AdiabaticShockTubeContinuesBitForBit) {
  expect_restart_reproduces("sod", {{"n", "400"}, {"tmax", "0.2"}}, 100);
}

TEST(Restart, OneFluidDustOnMovingParticlesContinuesBitForBit) {
  expect_restart_reproduces(
      "dustywave",
      {{"dim", "1"}, {"n", "100"}, {"method", "onefluid"}, {"K", "100"}, {"tmax", "1"}}, 100);
}

TEST(Restart, OneFluidDustOnFixedParticlesContinuesBitForBit) {
  expect_restart_reproduces("diffusion", {{"dim", "1"}, {"n", "100"}, {"tmax", "1"}}, 100);
}

TEST(Restart, TheOtherDustVariablesContinueBitForBit) {
  // The checkpoint holds the evolved variable itself (S_j, s_j or eps_j, under its own field name),
  // so S, which moves with the density, resumes exactly too.
  for (const char* variable : {"sqrt-eps-rho", "sqrt-dtg", "eps"})
    expect_restart_reproduces("dustywave",
                              {{"dim", "1"},
                               {"n", "100"},
                               {"method", "onefluid"},
                               {"K", "100"},
                               {"tmax", "1"},
                               {"variable", variable}},
                              100);
}

}  // namespace
