// Neighbour search with a uniform cell grid (linear-time build), periodic or open per axis.
// The list of particle a holds every b with |r_ab| < R (1 + skin) max(h_a, h_b), so that one
// build serves the density iteration (while h_a grows by less than the skin) and the symmetric
// force pass. Each entry carries the periodic image of b it refers to, so a kernel may reach
// beyond half a periodic box (several images of one particle, or of itself, are then separate
// entries) and pair loops need no minimum-image logic: r_ab = r_a - r_b - image * L.
// The list is a two-level Verlet list: the entries of a start with its core,
// r < R (1 + core_skin) max(h_a, h_b) at the build's h, which the pair loops alone visit while
// every particle's h and displacement stay within the core margin; the full skin then covers
// larger changes, and the list is rebuilt (particles re-sorted by cell) only when that is used
// up. Positions must not be wrapped into the periodic box between builds (the images would
// change); wrapping is done before each build.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

struct NeighbourList {
  std::vector<std::uint64_t> offsets;   // entries of a: [offsets[a], offsets[a+1])
  std::vector<std::uint32_t> indices;   // the neighbour b
  std::vector<std::uint32_t> images;    // its periodic image, packed (see image())
  std::vector<std::uint64_t> core_end;  // core entries of a: [offsets[a], core_end[a])
  // 1 if an entry of a refers to a periodic image other than b itself: the pair loops skip the
  // image arithmetic (a third of the density sum's operations) for the others, most particles
  // of a large box.
  std::vector<std::uint8_t> imaged;
  double kernel_radius = 2.0;
  double skin = 0.0;
  double core_skin = 0.0;
  std::vector<double> h_built;  // h of each particle when the list was built
  /// Bound on |displacement_a| + |displacement_b| of any pair since the build (twice the
  /// largest displacement); kept up to date by whoever moves the particles.
  double drift = 0.0;

  /// Build scratch, kept between builds so that rebuilding every step allocates nothing.
  struct Mirror {
    std::uint32_t to, from, image;
    bool core;
  };
  struct Scratch {
    std::vector<std::vector<std::uint32_t>> indices, images;
    std::vector<std::vector<Mirror>> mirrors;
  } scratch;

  static constexpr int kMaxImage = 7;  // |image| per axis, 4 bits each
  /// Image index along `axis` of a packed code.
  static int image(std::uint32_t code, int axis) { return int((code >> (4 * axis)) & 15u) - 8; }
  static constexpr std::uint32_t pack(const std::array<int, 3>& image) {
    return std::uint32_t(image[0] + 8) | (std::uint32_t(image[1] + 8) << 4) |
           (std::uint32_t(image[2] + 8) << 8);
  }
  [[nodiscard]] std::size_t pairs() const { return indices.size(); }
  /// The parameters and build-time h of a new list, with no drift yet (both builders start so).
  void start(double radius, double list_skin, double list_core_skin, const std::vector<double>& h) {
    kernel_radius = radius;
    skin = list_skin;
    core_skin = list_core_skin;
    drift = 0.0;
    h_built = h;
    offsets.assign(h.size() + 1, 0);
  }
  /// Sets `imaged` from the entries (both builders end with it).
  void mark_images() {
    const std::size_t n = offsets.size() - 1;
    constexpr std::uint32_t kNoImage = pack({0, 0, 0});
    imaged.assign(n, 0);
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t any = 0;
      for (std::uint64_t k = offsets[a]; k < offsets[a + 1]; ++k) any |= images[k] ^ kNoImage;
      imaged[a] = any != 0;
    }
  }
  /// True when the list holds every b with |r_ab| < R h for particle a at smoothing length h
  /// (and, if it holds for every particle, every pair within R max(h_a, h_b)): a pair missing
  /// from the list was at least R (1 + skin) h_built apart at the build, and has closed by at
  /// most `drift` since.
  [[nodiscard]] bool covers(std::size_t a, double h) const {
    return kernel_radius * h + drift <= kernel_radius * (1.0 + skin) * h_built[a];
  }
  /// The same for the core entries alone.
  [[nodiscard]] bool core_covers(std::size_t a, double h) const {
    return kernel_radius * h + drift <= kernel_radius * (1.0 + core_skin) * h_built[a];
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
std::vector<std::uint32_t> sort_by_cell(ParticleSet<Dim>& p, const Box<Dim>& box, double cell_size);

/// Cell size used by the search (and the spatial sort): the reach of the median h.
template <int Dim>
double neighbour_cell_size(const ParticleSet<Dim>& p, double kernel_radius, double skin);

/// Builds the list: gathers within each particle's own reach, then adds mirror entries. Entries
/// of a are ordered core first (see NeighbourList). Positions must lie in the box on periodic
/// axes.
template <int Dim>
void build_neighbours(const ParticleSet<Dim>& p, const Box<Dim>& box, double kernel_radius,
                      double skin, NeighbourList& list, double core_skin = 0.0);

/// Slow O(N^2 images) oracle with the same criteria, core and skin (for tests).
template <int Dim>
void brute_force_neighbours(const ParticleSet<Dim>& p, const Box<Dim>& box, double kernel_radius,
                            double skin, NeighbourList& list, double core_skin = 0.0);

/// Applies `perm` (new -> old) to every per-particle array.
template <int Dim>
void permute(ParticleSet<Dim>& p, const std::vector<std::uint32_t>& perm);

}  // namespace multigrain::solver
