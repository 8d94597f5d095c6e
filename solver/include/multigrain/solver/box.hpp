// The simulation domain: per-axis periodic or open boundaries. Separations across periodic
// boundaries come with each neighbour-list entry (see neighbours.hpp).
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
  /// Wraps a coordinate back into [lo, hi) on periodic axes.
  [[nodiscard]] double wrap(int axis, double x) const {
    if (!periodic[axis]) return x;
    const double L = hi[axis] - lo[axis];
    x -= L * std::floor((x - lo[axis]) / L);
    return x >= hi[axis] ? x - L : x;
  }
};

}  // namespace multigrain::solver
