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
      if (box.periodic[d] && cell_size > 0.5 * L)
        throw std::runtime_error("neighbour search: periodic box length " + std::to_string(L) +
                                 " on axis " + std::to_string(d) +
                                 " is shorter than twice the kernel support " +
                                 std::to_string(cell_size) + "; use more particles or a longer box");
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
  // Unique neighbour cell coordinates per axis (fewer than 3 cells on a periodic axis would
  // otherwise visit a cell twice).
  auto neighbour_coords = [&](int d, int c) {
    std::array<int, 3> out{};
    int k = 0;
    for (int off = -1; off <= 1; ++off) {
      int cc = c + off;
      if (box.periodic[d]) cc = (cc + g.n[d]) % g.n[d];
      else if (cc < 0 || cc >= g.n[d]) continue;
      bool seen = false;
      for (int j = 0; j < k; ++j) seen |= out[j] == cc;
      if (!seen) out[k++] = cc;
    }
    return std::pair{out, k};
  };

  list.skin = skin;
  list.h_built = p.h;
  list.offsets.assign(n + 1, 0);
  const int threads = n > 4096 ? omp_get_max_threads() : 1;
  std::vector<std::vector<std::uint32_t>> buffers(threads);
  std::vector<std::size_t> chunk_begin(threads + 1, n);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t begin = n * std::size_t(t) / std::size_t(nt);
    const std::size_t end = n * std::size_t(t + 1) / std::size_t(nt);
    chunk_begin[t] = begin;
    auto& buf = buffers[t];
    buf.clear();
    buf.reserve((end - begin) * 64);
    std::array<int, Dim> ca;
    for (std::size_t a = begin; a < end; ++a) {
      for (int d = 0; d < Dim; ++d) ca[d] = g.coord(d, p.x[d][a]);
      const std::size_t before = buf.size();
      const double ha = p.h[a];
      auto visit = [&](std::size_t cell) {
        for (std::size_t k = start[cell]; k < start[cell + 1]; ++k) {
          const std::uint32_t b = members[k];
          if (b == a) continue;
          double r2 = 0.0;
          for (int d = 0; d < Dim; ++d) {
            const double dx = box.separation(d, p.x[d][a], p.x[d][b]);
            r2 += dx * dx;
          }
          const double rmax = reach * std::max(ha, p.h[b]);
          if (r2 < rmax * rmax) buf.push_back(b);
        }
      };
      if constexpr (Dim == 1) {
        const auto [c0, k0] = neighbour_coords(0, ca[0]);
        for (int i = 0; i < k0; ++i) visit(std::size_t(c0[i]));
      } else if constexpr (Dim == 2) {
        const auto [c0, k0] = neighbour_coords(0, ca[0]);
        const auto [c1, k1] = neighbour_coords(1, ca[1]);
        for (int i = 0; i < k0; ++i)
          for (int j = 0; j < k1; ++j) visit(g.index({c0[i], c1[j]}));
      } else {
        const auto [c0, k0] = neighbour_coords(0, ca[0]);
        const auto [c1, k1] = neighbour_coords(1, ca[1]);
        const auto [c2, k2] = neighbour_coords(2, ca[2]);
        for (int i = 0; i < k0; ++i)
          for (int j = 0; j < k1; ++j)
            for (int l = 0; l < k2; ++l) visit(g.index({c0[i], c1[j], c2[l]}));
      }
      // The order (fixed cell traversal, then cell members in particle order) depends only on
      // the positions, never on the thread count.
      list.offsets[a + 1] = buf.size() - before;
    }
  }
  for (std::size_t a = 0; a < n; ++a) list.offsets[a + 1] += list.offsets[a];
  list.indices.resize(list.offsets[n]);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    if (buffers[t].empty()) continue;
    std::copy(buffers[t].begin(), buffers[t].end(),
              list.indices.begin() + std::ptrdiff_t(list.offsets[chunk_begin[t]]));
  }
}

template <int Dim>
void brute_force_neighbours(const Particles<Dim>& p, const Box<Dim>& box, double kernel_radius,
                            double skin, NeighbourList& list) {
  const std::size_t n = p.size();
  const double reach = kernel_radius * (1.0 + skin);
  list.skin = skin;
  list.h_built = p.h;
  list.offsets.assign(n + 1, 0);
  list.indices.clear();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      double r2 = 0.0;
      for (int d = 0; d < Dim; ++d) {
        const double dx = box.separation(d, p.x[d][a], p.x[d][b]);
        r2 += dx * dx;
      }
      const double rmax = reach * std::max(p.h[a], p.h[b]);
      if (r2 < rmax * rmax) list.indices.push_back(std::uint32_t(b));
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
