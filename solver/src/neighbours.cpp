// Cell-grid neighbour search (see neighbours.hpp).
#include "multigrain/solver/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace multigrain::solver {
namespace {

template <int Dim>
struct Grid {
  std::array<int, Dim> n{};
  std::array<double, Dim> lo{};
  std::array<double, Dim> width{};
  std::size_t total = 1;

  Grid(const Particles<Dim>& p, const Box<Dim>& box, double cell_size) {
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

template <int Dim>
std::vector<std::size_t> cell_of(const Particles<Dim>& p, const Grid<Dim>& g) {
  std::vector<std::size_t> c(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::array<int, Dim> cc;
    for (int d = 0; d < Dim; ++d) cc[d] = g.coord(d, p.x[d][i]);
    c[i] = g.index(cc);
  }
  return c;
}

double max_h(const std::vector<double>& h) {
  return h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
}

}  // namespace

template <int Dim>
void permute(Particles<Dim>& p, const std::vector<std::uint32_t>& perm) {
  std::vector<double> tmp(p.size());
  auto apply = [&](std::vector<double>& v) {
    if (v.empty()) return;
    for (std::size_t i = 0; i < perm.size(); ++i) tmp[i] = v[perm[i]];
    v.swap(tmp);
  };
  for (int d = 0; d < Dim; ++d) {
    apply(p.x[d]);
    apply(p.v[d]);
    apply(p.a[d]);
  }
  apply(p.m);
  apply(p.h);
  apply(p.rho);
  apply(p.omega);
  apply(p.u);
  apply(p.du);
  std::vector<std::uint32_t> ids(p.size());
  for (std::size_t i = 0; i < perm.size(); ++i) ids[i] = p.id[perm[i]];
  p.id.swap(ids);
}

template <int Dim>
std::vector<std::uint32_t> sort_by_cell(Particles<Dim>& p, const Box<Dim>& box,
                                        double cell_size) {
  const Grid<Dim> g(p, box, cell_size);
  const auto cells = cell_of(p, g);
  // Counting sort: stable, so equal inputs give equal orders (deterministic).
  std::vector<std::size_t> count(g.total + 1, 0);
  for (std::size_t c : cells) ++count[c + 1];
  for (std::size_t c = 0; c < g.total; ++c) count[c + 1] += count[c];
  std::vector<std::uint32_t> perm(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) perm[count[cells[i]]++] = std::uint32_t(i);
  permute(p, perm);
  return perm;
}

template <int Dim>
void build_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                      double skin, NeighbourList& list) {
  const std::size_t n = p.size();
  const double reach = kernel_radius * (1.0 + skin);
  const Grid<Dim> g(p, box, reach * max_h(p.h));
  const auto cells = cell_of(p, g);
  // Cell start offsets (particles need not be sorted, but are after sort_by_cell).
  std::vector<std::size_t> start(g.total + 1, 0);
  for (std::size_t c : cells) ++start[c + 1];
  for (std::size_t c = 0; c < g.total; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> members(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cells[i]]++] = std::uint32_t(i);
  }
  // Per axis, the cells to visit and the periodic image each stands for. On a periodic axis the
  // offsets run over as many cells as the reach spans, through the infinite tiling of the box
  // (so short boxes and fewer than three cells work); on an open axis they stop at the edges.
  const double cell_reach = reach * max_h(p.h);
  struct AxisCells {
    std::array<int, 2 * NeighbourList::kMaxImage + 3> cell{}, image{};
    int count = 0;
  };
  std::array<int, Dim> span{};
  for (int d = 0; d < Dim; ++d) {
    span[d] = box.periodic[d] ? int(std::ceil(cell_reach / g.width[d] - 1e-12)) : 1;
    if (box.periodic[d] && (span[d] + g.n[d] - 1) / g.n[d] > NeighbourList::kMaxImage)
      throw std::runtime_error("neighbour search: kernel support " + std::to_string(cell_reach) +
                               " spans more than " + std::to_string(NeighbourList::kMaxImage) +
                               " periodic box lengths on axis " + std::to_string(d) +
                               "; use a longer box or more particles");
  }
  auto axis_cells = [&](int d, int c) {
    AxisCells out;
    for (int off = -span[d]; off <= span[d]; ++off) {
      const int raw = c + off;
      if (box.periodic[d]) {
        const int image = raw >= 0 ? raw / g.n[d] : -((-raw + g.n[d] - 1) / g.n[d]);
        out.cell[out.count] = raw - image * g.n[d];
        out.image[out.count] = image;
        ++out.count;
      } else if (raw >= 0 && raw < g.n[d]) {
        out.cell[out.count] = raw;
        out.image[out.count] = 0;
        ++out.count;
      }
    }
    return out;
  };
  const auto period = image_periods(box);

  list.skin = skin;
  list.h_built = p.h;
  list.offsets.assign(n + 1, 0);
  const int threads = n > 4096 ? omp_get_max_threads() : 1;
  std::vector<std::vector<std::uint32_t>> buffers(threads), image_buffers(threads);
  std::vector<std::size_t> chunk_begin(threads + 1, n);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t begin = n * std::size_t(t) / std::size_t(nt);
    const std::size_t end = n * std::size_t(t + 1) / std::size_t(nt);
    chunk_begin[t] = begin;
    auto& buf = buffers[t];
    auto& imgs = image_buffers[t];
    buf.clear();
    imgs.clear();
    buf.reserve((end - begin) * 64);
    imgs.reserve((end - begin) * 64);
    std::array<AxisCells, Dim> axes;
    for (std::size_t a = begin; a < end; ++a) {
      for (int d = 0; d < Dim; ++d) axes[d] = axis_cells(d, g.coord(d, p.x[d][a]));
      const std::size_t before = buf.size();
      const double ha = p.h[a];
      std::array<int, 3> image{0, 0, 0};
      std::array<double, Dim> shifted;  // r_a minus the image displacement
      auto visit = [&](std::size_t cell) {
        const std::uint32_t code = NeighbourList::pack(image);
        const bool own_image = image == std::array<int, 3>{0, 0, 0};
        for (std::size_t k = start[cell]; k < start[cell + 1]; ++k) {
          const std::uint32_t b = members[k];
          if (b == a && own_image) continue;
          double r2 = 0.0;
          for (int d = 0; d < Dim; ++d) {
            const double dx = shifted[d] - p.x[d][b];
            r2 += dx * dx;
          }
          const double rmax = reach * std::max(ha, p.h[b]);
          if (r2 < rmax * rmax) {
            buf.push_back(b);
            imgs.push_back(code);
          }
        }
      };
      std::array<int, 3> cc{0, 0, 0};
      for (int i = 0; i < axes[0].count; ++i) {
        cc[0] = axes[0].cell[i];
        image[0] = axes[0].image[i];
        shifted[0] = p.x[0][a] - image[0] * period[0];
        if constexpr (Dim == 1) {
          visit(std::size_t(cc[0]));
        } else {
          for (int j = 0; j < axes[1].count; ++j) {
            cc[1] = axes[1].cell[j];
            image[1] = axes[1].image[j];
            shifted[1] = p.x[1][a] - image[1] * period[1];
            if constexpr (Dim == 2) {
              visit(g.index({cc[0], cc[1]}));
            } else {
              for (int l = 0; l < axes[2].count; ++l) {
                cc[2] = axes[2].cell[l];
                image[2] = axes[2].image[l];
                shifted[2] = p.x[2][a] - image[2] * period[2];
                visit(g.index({cc[0], cc[1], cc[2]}));
              }
            }
          }
        }
      }
      // The order (fixed cell traversal, then cell members in particle order) depends only on
      // the positions, never on the thread count.
      list.offsets[a + 1] = buf.size() - before;
    }
  }
  for (std::size_t a = 0; a < n; ++a) list.offsets[a + 1] += list.offsets[a];
  list.indices.resize(list.offsets[n]);
  list.images.resize(list.offsets[n]);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    if (buffers[t].empty()) continue;
    const auto at = std::ptrdiff_t(list.offsets[chunk_begin[t]]);
    std::copy(buffers[t].begin(), buffers[t].end(), list.indices.begin() + at);
    std::copy(image_buffers[t].begin(), image_buffers[t].end(), list.images.begin() + at);
  }
}

template <int Dim>
void brute_force_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                            double skin, NeighbourList& list) {
  const std::size_t n = p.size();
  const double reach = kernel_radius * (1.0 + skin);
  const auto period = image_periods(box);
  // Every image within reach: |image| <= reach max h / L + 1 on periodic axes.
  std::array<int, 3> extent{0, 0, 0};
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d]) extent[d] = int(reach * max_h(p.h) / period[d]) + 1;
  list.skin = skin;
  list.h_built = p.h;
  list.offsets.assign(n + 1, 0);
  list.indices.clear();
  list.images.clear();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      std::array<int, 3> s{};
      for (s[0] = -extent[0]; s[0] <= extent[0]; ++s[0])
        for (s[1] = -extent[1]; s[1] <= extent[1]; ++s[1])
          for (s[2] = -extent[2]; s[2] <= extent[2]; ++s[2]) {
            if (a == b && s == std::array<int, 3>{0, 0, 0}) continue;
            double r2 = 0.0;
            for (int d = 0; d < Dim; ++d) {
              const double dx = p.x[d][a] - p.x[d][b] - s[d] * period[d];
              r2 += dx * dx;
            }
            const double rmax = reach * std::max(p.h[a], p.h[b]);
            if (r2 < rmax * rmax) {
              list.indices.push_back(std::uint32_t(b));
              list.images.push_back(NeighbourList::pack(s));
            }
          }
    }
    list.offsets[a + 1] = list.indices.size();
  }
}

#define MULTIGRAIN_INSTANTIATE(D)                                                              \
  template void permute<D>(Particles<D>&, const std::vector<std::uint32_t>&);                  \
  template std::vector<std::uint32_t> sort_by_cell<D>(Particles<D>&, const Box<D>&, double);   \
  template void build_neighbours<D>(const Particles<D>&, const Box<D>&, double, double,        \
                                    NeighbourList&);                                           \
  template void brute_force_neighbours<D>(const Particles<D>&, const Box<D>&, double, double, \
                                          NeighbourList&);
MULTIGRAIN_INSTANTIATE(1)
MULTIGRAIN_INSTANTIATE(2)
MULTIGRAIN_INSTANTIATE(3)
#undef MULTIGRAIN_INSTANTIATE

}  // namespace multigrain::solver
