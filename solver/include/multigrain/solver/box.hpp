// The simulation domain: per-axis periodic or open boundaries, and minimum-image separations.
#pragma once

#include <array>
#include <cmath>

namespace multigrain::solver {

template <int Dim>
struct Box {
  std::array<double, Dim> lo{};
  std::array<double, Dim> hi{};
  std::array<bool, Dim> periodic{};

  [[nodiscard]] double length(int axis) const { return hi[axis] - lo[axis]; }
  /// Separation component along `axis` (minimum image on periodic axes). Positions are kept
  /// wrapped into [lo, hi), so |a - b| < L and one conditional shift suffices (no division in
  /// the pair loops). Exactly antisymmetric: separation(a, b) == -separation(b, a).
  [[nodiscard]] double separation(int axis, double a, double b) const {
    const double d = a - b;
    if (!periodic[axis]) return d;
    const double L = hi[axis] - lo[axis], half = 0.5 * L;
    return d > half ? d - L : (d < -half ? d + L : d);
  }
  /// Wraps a coordinate back into [lo, hi) on periodic axes.
  [[nodiscard]] double wrap(int axis, double x) const {
    if (!periodic[axis]) return x;
    const double L = hi[axis] - lo[axis];
    x -= L * std::floor((x - lo[axis]) / L);
    return x >= hi[axis] ? x - L : x;
  }
};

}  // namespace multigrain::solver
