// Neighbour search with a uniform cell grid (linear-time build), periodic or open per axis.
// The list of particle a holds every b with |r_ab| < R (1 + skin) max(h_a, h_b), so that one
// build serves the density iteration (while h_a grows by less than the skin) and the symmetric
// force pass. Each entry carries the periodic image of b it refers to, so a kernel may reach
// beyond half a periodic box (several images of one particle, or of itself, are then separate
// entries) and pair loops need no minimum-image logic: r_ab = r_a - r_b - image * L.
// The build also sorts particles by cell for memory locality.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/particles.hpp"

namespace multigrain::solver {

struct NeighbourList {
  std::vector<std::uint64_t> offsets;  // entries of a: [offsets[a], offsets[a+1])
  std::vector<std::uint32_t> indices;  // the neighbour b
  std::vector<std::uint32_t> images;   // its periodic image, packed (see image())
  double skin = 0.0;
  std::vector<double> h_built;  // h of each particle when the list was built

  /// Build scratch, kept between builds so that rebuilding every step allocates nothing.
  struct Mirror {
    std::uint32_t to, from, image;
  };
  struct Scratch {
    std::vector<std::vector<std::uint32_t>> indices, images;
    std::vector<std::vector<Mirror>> mirrors;
  } scratch;

  static constexpr int kMaxImage = 7;  // |image| per axis, 4 bits each
  /// Image index along `axis` of a packed code.
  static int image(std::uint32_t code, int axis) {
    return int((code >> (4 * axis)) & 15u) - 8;
  }
  static std::uint32_t pack(const std::array<int, 3>& image) {
    return std::uint32_t(image[0] + 8) | (std::uint32_t(image[1] + 8) << 4) |
           (std::uint32_t(image[2] + 8) << 8);
  }
  [[nodiscard]] std::size_t pairs() const { return indices.size(); }
  /// True when particle a's smoothing length has outgrown the list.
  [[nodiscard]] bool covers(std::size_t a, double h) const {
    return h <= h_built[a] * (1.0 + skin);
  }
};

/// Period per axis for separations: the box length on periodic axes, 0 on open ones, so that
/// r_a - r_b - image * period is the separation of a list entry.
template <int Dim>
std::array<double, Dim> image_periods(const Box<Dim>& box) {
  std::array<double, Dim> L{};
  for (int d = 0; d < Dim; ++d) L[d] = box.periodic[d] ? box.length(d) : 0.0;
  return L;
}

/// Reorders particles by cell (cells in lexicographic order) so that neighbours are close in
/// memory. Returns the permutation applied (new index -> old index).
template <int Dim>
std::vector<std::uint32_t> sort_by_cell(Particles<Dim>& p, const Box<Dim>& box, double cell_size);

/// Cell size used by the search (and the spatial sort): the reach of the median h.
template <int Dim>
double neighbour_cell_size(const Particles<Dim>& p, double kernel_radius, double skin);

/// Builds the list: gathers within each particle's own reach, then adds mirror entries.
template <int Dim>
void build_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                      double skin, NeighbourList& list);

/// Slow O(N^2 images) oracle with the same criterion (for tests).
template <int Dim>
void brute_force_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                            double skin, NeighbourList& list);

/// Applies `perm` (new -> old) to every per-particle array.
template <int Dim>
void permute(Particles<Dim>& p, const std::vector<std::uint32_t>& perm);

}  // namespace multigrain::solver
