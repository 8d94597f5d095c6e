// Neighbour search with a uniform cell grid (linear-time build), periodic or open per axis.
// The list of particle a holds every b != a with |r_ab| < R (1 + skin) max(h_a, h_b), so that
// one build serves the density iteration (while h_a grows by less than the skin) and the
// symmetric force pass. The build also sorts particles by cell for memory locality.
#pragma once

#include <cstdint>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/particles.hpp"

namespace multigrain::solver {

struct NeighbourList {
  std::vector<std::uint64_t> offsets;  // neighbours of a: indices[offsets[a] .. offsets[a+1])
  std::vector<std::uint32_t> indices;
  double skin = 0.0;
  std::vector<double> h_built;  // h of each particle when the list was built
  [[nodiscard]] std::size_t pairs() const { return indices.size(); }
  /// True when particle a's smoothing length has outgrown the list.
  [[nodiscard]] bool covers(std::size_t a, double h) const {
    return h <= h_built[a] * (1.0 + skin);
  }
};

/// Reorders particles along a Morton-free cell order (cells in lexicographic order) so that
/// neighbours are close in memory. Returns the permutation applied (new index -> old index).
template <int Dim>
std::vector<std::uint32_t> sort_by_cell(Particles<Dim>& p, const Box<Dim>& box, double cell_size);

/// Builds the list with cells of size >= radius (1 + skin) max h.
template <int Dim>
void build_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                      double skin, NeighbourList& list);

/// Slow O(N^2) oracle with the same criterion (for tests).
template <int Dim>
void brute_force_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                            double skin, NeighbourList& list);

/// Applies `perm` (new -> old) to every per-particle array.
template <int Dim>
void permute(Particles<Dim>& p, const std::vector<std::uint32_t>& perm);

}  // namespace multigrain::solver
