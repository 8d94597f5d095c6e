// What the two reference columns share (SettlingColumn, on a fixed gas, in settling.cpp;
// SettlingMixtureColumn, in gas-mass coordinates, in settling_mixture.cpp): reading a species'
// front off its cell profile, and the eps_j table of evaluate().
#pragma once

#include <cstddef>
#include <vector>

#include "multigrain/analytic/problem.hpp"
#include "multigrain/analytic/settling.hpp"

namespace multigrain::analytic::detail {

/// Going down from the top cell, the height at which a cell profile first reaches `level`:
/// linear between the centre of the first cell at or above it and the centre of the cell above
/// (centre(i), gap(i) = centre(i + 1) - centre(i), times `scale`); `top` if the top cell is
/// already at the level, 0 if no cell is.
template <class EpsCell, class Centre, class Gap>
double downward_crossing(std::size_t cells, double level, double top, const EpsCell& eps_cell,
                         const Centre& centre, const Gap& gap, double scale) {
  if (eps_cell(cells - 1) >= level) return top;
  for (std::size_t i = cells - 1; i-- > 0;) {
    const double e = eps_cell(i);
    if (e >= level) {
      const double e_up = eps_cell(i + 1);
      return (centre(i) + (e - level) / (e - e_up) * gap(i)) * scale;
    }
  }
  return 0.0;
}

/// The table of evaluate(): the heights x (au) and eps_j of every species there.
template <class Column>
Table eps_table(const Column& column, const std::vector<double>& x_au) {
  const std::size_t m = x_au.size(), n = column.species();
  Table table;
  table.add("x", m) = x_au;
  for (std::size_t j = 0; j < n; ++j) {
    auto& e = table.add(species_column("eps", j, n), m);
    for (std::size_t i = 0; i < m; ++i) e[i] = column.eps(j, x_au[i] * settling_units::kAu);
  }
  return table;
}

}  // namespace multigrain::analytic::detail
