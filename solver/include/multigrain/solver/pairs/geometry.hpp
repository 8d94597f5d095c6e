// Pair geometry shared by the pair loops: the separation of a list entry, the support test and
// the kernel-gradient normalisation. Small and branch-free, so the vectorised stages inline them.
#pragma once

#include <array>
#include <cstdint>

#include "multigrain/solver/lists/neighbour_list.hpp"

namespace multigrain::solver::pairs {

/// r_a - r_b of the list entry (b, image) for a particle at xa, per axis into dx; returns
/// |r_ab|^2. kImages false: the particle has no image entries (the list's `imaged` flag is 0),
/// so the image arithmetic is skipped.
template <int Dim, bool kImages = true>
inline double separation(const std::array<double, Dim>& xa,
                         const std::array<const double*, Dim>& pos, std::uint32_t b,
                         std::uint32_t image, const std::array<double, Dim>& period,
                         double (&dx)[Dim]) {
  double r2 = 0.0;
  for (int d = 0; d < Dim; ++d) {
    if constexpr (kImages)
      dx[d] = xa[d] - pos[d][b] - NeighbourList::image(image, d) * period[d];
    else
      dx[d] = xa[d] - pos[d][b];
    r2 += dx[d] * dx[d];
  }
  return r2;
}

/// Within the support (radius R) of h_a or of h_b, and not a particle's own entry. Bitwise, not
/// short-circuit, logic: branch-free, so the loops using it vectorise.
inline bool in_either_support(double r2, double inv_ha, double inv_hb, double radius) {
  const double R2 = radius * radius;
  return ((r2 * inv_ha * inv_ha < R2) | (r2 * inv_hb * inv_hb < R2)) & (r2 > 0.0);
}

/// C/h^(nu+1), the factor of F_ab(h) = C/h^(nu+1) f'(r/h), from 1/h (one gather fewer than a
/// stored per-particle factor); knorm = Kernel::norm(), hoisted by the caller.
template <int Dim>
inline double gradient_norm(double knorm, double inv_h) {
  double g = knorm * inv_h;
  for (int d = 0; d < Dim; ++d) g *= inv_h;
  return g;
}

}  // namespace multigrain::solver::pairs
