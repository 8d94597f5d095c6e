// Neighbour list between two particle sets (gas-dust pairs of the two-fluid method): for each
// particle a of set A, every particle b of set B with |r_ab| < R (1 + skin) max(h_a, h_b), with
// its periodic image, as in NeighbourList (r_ab = r_a - r_b - image * L). The same Verlet logic:
// the list stays valid while the drift of both sets since the build and the growth of either
// set's h stay within the skin. The same two levels too: the entries of a start with its core,
// r < R (1 + core_skin) max(h_a, h_b) at the build's h, which the pair loops alone visit while
// every particle of both sets stays within the core margin (decided once for the whole list and
// its transpose, as the drag pass evaluates a pair on one side and reads it on the other).
// Entries of a are in a fixed order (core, then the rest, each by b, then image), so pair sums
// do not depend on the thread count; the B-side list is the transpose, in the same layout.
#pragma once

#include <cstdint>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/lists/neighbour_list.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

struct CrossList {
  std::vector<std::uint64_t> offsets;  // entries of a: [offsets[a], offsets[a+1])
  std::vector<std::uint32_t> indices;  // the particle b of the other set
  std::vector<std::uint32_t> images;   // its periodic image, packed (NeighbourList::pack)
  std::vector<std::uint64_t> core_end;  // core entries of a: [offsets[a], core_end[a])
  /// For a transposed list: each entry's index in the list it was transposed from, so a pass
  /// can evaluate a pair once and read the result from the other side (empty for a built list).
  std::vector<std::uint64_t> source;
  /// For a transposed list: for each entry of the list it was transposed from, its index here
  /// (the inverse of `source`), so a pass evaluating a pair on that side can store its result
  /// where this side reads it in order.
  std::vector<std::uint64_t> target;
  double kernel_radius = 2.0;
  double skin = 0.0;
  double core_skin = 0.0;
  /// The pair loops visit only the core (set with decide_core, for a list and its transpose).
  bool core_only = false;
  std::vector<double> h_built_a, h_built_b;  // h of both sets at the build
  /// Bound on |displacement_a| + |displacement_b| of any cross pair since the build (the
  /// largest displacement in A plus the largest in B); kept up to date by whoever moves them.
  double drift = 0.0;

  [[nodiscard]] std::size_t pairs() const { return indices.size(); }
  /// The list holds every pair within R max(h_a, h_b) while, for every a and every b, these
  /// hold: a missing pair was at least R (1 + skin) max(h_built) apart and has closed by at
  /// most `drift` since.
  [[nodiscard]] bool covers_a(std::size_t a, double h) const {
    return kernel_radius * h + drift <= kernel_radius * (1.0 + skin) * h_built_a[a];
  }
  [[nodiscard]] bool covers_b(std::size_t b, double h) const {
    return kernel_radius * h + drift <= kernel_radius * (1.0 + skin) * h_built_b[b];
  }
  /// The same for the core: a pair outside it was at least R (1 + core_skin) max(h_built)
  /// apart, so it stays outside R max(h_a, h_b) while both of its particles pass these.
  [[nodiscard]] bool core_covers_a(std::size_t a, double h) const {
    return kernel_radius * h + drift <= kernel_radius * (1.0 + core_skin) * h_built_a[a];
  }
  [[nodiscard]] bool core_covers_b(std::size_t b, double h) const {
    return kernel_radius * h + drift <= kernel_radius * (1.0 + core_skin) * h_built_b[b];
  }
  /// End of the entries a pair loop visits for particle a of this side.
  [[nodiscard]] std::uint64_t end(std::size_t a) const {
    return core_only ? core_end[a] : offsets[a + 1];
  }
};

/// Whether the pair loops of `ab` and its transpose `ba` may visit only their cores: true if the
/// core covers every h of both sets (h_a, h_b: the sets' current h; ab's drift up to date).
/// Sets core_only on both.
void decide_core(CrossList& ab, CrossList& ba, const std::vector<double>& h_a,
                 const std::vector<double>& h_b);

/// Builds the A -> B list with the cell grid of B: each a gathers the b within its own reach,
/// each b the a within its reach that a did not gather; entries of each a are then sorted.
/// Positions need not lie in the box (each set's own list keeps them unwrapped between its
/// builds): the images refer to the positions as they are.
template <int Dim>
void build_cross_neighbours(const ParticleSet<Dim>& A, const ParticleSet<Dim>& B,
                            const Box<Dim>& box, double kernel_radius, double skin, CrossList& list,
                            double core_skin = 0.0);

/// Slow O(N_A N_B images) oracle with the same criterion (for tests).
template <int Dim>
void brute_force_cross_neighbours(const ParticleSet<Dim>& A, const ParticleSet<Dim>& B,
                                  const Box<Dim>& box, double kernel_radius, double skin,
                                  CrossList& list, double core_skin = 0.0);

/// The B -> A list of the same pairs (image negated), entries of each b ordered by a.
CrossList transpose(const CrossList& ab, std::size_t b_count);

}  // namespace multigrain::solver
