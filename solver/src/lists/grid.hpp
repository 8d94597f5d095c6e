// Uniform cell grid over a particle set's box (internal to the neighbour builders): periodic
// axes span the box, open axes the particles' extent.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver::detail {

template <int Dim>
struct Grid {
  std::array<int, Dim> n{};
  std::array<double, Dim> lo{};
  std::array<double, Dim> width{};
  std::size_t total = 1;

  Grid(const ParticleSet<Dim>& p, const Box<Dim>& box, double cell_size) {
    for (int d = 0; d < Dim; ++d) {
      double a = box.lo[d], b = box.hi[d];
      if (!box.periodic[d]) {
        const auto [mn, mx] = std::minmax_element(p.x[d].begin(), p.x[d].end());
        a = *mn;
        b = *mx + 1e-12 * (1.0 + std::abs(*mx));
      }
      const double L = std::max(b - a, 1e-300);
      const double cells = std::clamp(std::floor(L / cell_size), 1.0, double(1 << 20));
      n[d] = int(cells);
      lo[d] = a;
      width[d] = L / cells;
      total *= std::size_t(n[d]);
    }
  }
  [[nodiscard]] int coord(int d, double x) const {
    return std::clamp(int((x - lo[d]) / width[d]), 0, n[d] - 1);
  }
  [[nodiscard]] std::size_t index(const std::array<int, Dim>& c) const {
    std::size_t i = 0;
    for (int d = 0; d < Dim; ++d) i = i * std::size_t(n[d]) + std::size_t(c[d]);
    return i;
  }
};

/// A grid of cells of at least `cell_size`, made coarser while there would be far more cells
/// than particles (a sparse open axis).
template <int Dim>
inline Grid<Dim> make_grid(const ParticleSet<Dim>& p, const Box<Dim>& box, double cell_size) {
  Grid<Dim> g(p, box, cell_size);
  while (g.total > 4 * p.size() + 64) {
    cell_size *= 1.5;
    g = Grid<Dim>(p, box, cell_size);
  }
  return g;
}

template <int Dim>
inline std::vector<std::size_t> cell_of(const ParticleSet<Dim>& p, const Grid<Dim>& g) {
  const std::size_t n = p.size();
  std::vector<std::size_t> c(n);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) {
    std::array<int, Dim> cc;
    for (int d = 0; d < Dim; ++d) cc[d] = g.coord(d, p.x[d][i]);
    c[i] = g.index(cc);
  }
  return c;
}

/// The cells a reach around coordinate x spans along `axis`, with the periodic image of each
/// (through the infinite tiling of the box on a periodic axis; up to the edges on an open one),
/// appended to cells and images (cleared first). Returns false if an image index exceeds
/// max_image.
template <int Dim>
inline bool axis_cells(const Grid<Dim>& g, const Box<Dim>& box, int axis, double x, double reach,
                       int max_image, std::vector<int>& cells, std::vector<int>& images) {
  cells.clear();
  images.clear();
  bool ok = true;
  const int n = g.n[axis];
  const int c = g.coord(axis, x);
  const int span = int(std::ceil(reach / g.width[axis] - 1e-12));
  for (int off = -span; off <= span; ++off) {
    const int raw = c + off;
    if (box.periodic[axis]) {
      const int image = raw >= 0 ? raw / n : -((-raw + n - 1) / n);
      ok &= std::abs(image) <= max_image;
      cells.push_back(raw - image * n);
      images.push_back(image);
    } else if (raw >= 0 && raw < n) {
      cells.push_back(raw);
      images.push_back(0);
    }
  }
  return ok;
}

}  // namespace multigrain::solver::detail
