// Deliberate faults, for the verification's own tests only. Two ways in:
// - a mutants build (-DMULTIGRAIN_MUTANTS=ON, the `mutants` preset): every factor below is read
//   at start-up from MULTIGRAIN_MUTANT (common/mutants.hpp), so one binary runs every mutant
//   (verification/mutation_test.sh);
// - a build configured with -DMULTIGRAIN_FAULT=<name> (verification/fault_injection.sh) gets
//   one wrong factor at compile time.
// Every other build has factors of exactly 1 (folded away by the compiler).
#pragma once

#include <cstddef>

#include "multigrain/common/mutants.hpp"

namespace multigrain::solver::fault {

#if defined(MULTIGRAIN_MUTANTS)
inline const double kKernelNorm = mutants::factor("kernel-norm", 1.02);
inline const double kKernelGradient = mutants::factor("kernel-gradient", 0.9);
inline const double kDragRate = mutants::factor("drag-k", 0.5);
inline const double kDragTs = mutants::factor("drag-ts", 0.5);
inline const double kDragTau = mutants::factor("drag-tau", 0.5);
inline const double kDragEpstein = mutants::factor("drag-epstein", 0.5);
inline const double kDragKwok = mutants::factor("drag-kwok", 4.0);
inline const double kReconstructSlope = mutants::factor("reconstruct-slope", 0.5);
inline const bool kLimiterOff = mutants::active("limiter-off");
inline const double kDustRate = mutants::factor("dust-rate", 0.5);
inline const bool kBackreactionFirstOnly = mutants::active("backreaction-sum");
inline const double kDustTransform = mutants::factor("dust-transform", 1.01);
inline const double kPressure = mutants::factor("eos", 1.1);
inline const double kViscosity = mutants::factor("viscosity", 0.25);
inline const double kSecondStage = mutants::factor("second-stage", 0.0);
#else
#if defined(MULTIGRAIN_FAULT_KERNEL_NORM)
inline constexpr double kKernelNorm = 1.02;  // the kernel's normalisation 2 % high
#else
inline constexpr double kKernelNorm = 1.0;
#endif
#if defined(MULTIGRAIN_FAULT_DUST_RATE)
inline constexpr double kDustRate = 0.5;  // the one-fluid dust-diffusion rate halved
#else
inline constexpr double kDustRate = 1.0;
#endif
#if defined(MULTIGRAIN_FAULT_DRAG_RATE)
inline constexpr double kDragRate = 0.5;  // the two-fluid drag coefficient K halved
#else
inline constexpr double kDragRate = 1.0;
#endif
inline constexpr double kKernelGradient = 1.0, kDragTs = 1.0, kDragTau = 1.0,
                        kDragEpstein = 1.0, kDragKwok = 1.0, kReconstructSlope = 1.0,
                        kDustTransform = 1.0, kPressure = 1.0, kViscosity = 1.0,
                        kSecondStage = 1.0;
inline constexpr bool kLimiterOff = false, kBackreactionFirstOnly = false;
#endif

#if defined(MULTIGRAIN_FAULT_DENSITY_SLOW)
// The density pass repeats its sum for every 5th particle: ~20 % more work, no other change
// (benchmarks/compare.py must flag it, in instructions and in time).
inline constexpr std::size_t kDensityRepeatEvery = 5;
#else
inline constexpr std::size_t kDensityRepeatEvery = 0;
#endif

}  // namespace multigrain::solver::fault
