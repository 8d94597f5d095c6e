// Deliberate faults, for the verification studies' own test only (verification/
// fault_injection.sh): a build configured with -DMULTIGRAIN_FAULT=<name> gets one wrong factor,
// to show that the studies which should catch it fail and the others pass. Every other build
// has factors of exactly 1 (folded away by the compiler).
#pragma once

#include <cstddef>

namespace multigrain::solver::fault {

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

#if defined(MULTIGRAIN_FAULT_DENSITY_SLOW)
// The density pass repeats its sum for every 5th particle: ~20 % more work, no other change
// (benchmarks/compare.py must flag it, in instructions and in time).
inline constexpr std::size_t kDensityRepeatEvery = 5;
#else
inline constexpr std::size_t kDensityRepeatEvery = 0;
#endif

}  // namespace multigrain::solver::fault
