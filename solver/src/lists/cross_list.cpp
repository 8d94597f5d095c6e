// Cell-grid neighbour search between two particle sets (see cross_list.hpp).
#include "multigrain/solver/lists/cross_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>
#include <tuple>

#include "grid.hpp"

namespace multigrain::solver {
namespace {

using Entry = std::pair<std::uint32_t, std::uint32_t>;  // (index in the other set, image)

double max_of(const std::vector<double>& h) {
  return h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
}

double median_of(std::vector<double> h) {
  auto mid = h.begin() + std::ptrdiff_t(h.size() / 2);
  std::nth_element(h.begin(), mid, h.end());
  return *mid;
}

/// For every query particle q of Q: the targets t of T (through the grid of T) with
/// r_qt < reach h_q and keep(q, t, r2), as (t, image of t) with r_qt = x_q - x_t - image L.
template <int Dim, class Keep>
std::vector<std::vector<Entry>> gather(const ParticleSet<Dim>& Q, const ParticleSet<Dim>& T,
                                       const Box<Dim>& box, double reach, Keep keep) {
  std::vector<std::vector<Entry>> found(Q.size());
  if (T.size() == 0 || Q.size() == 0) return found;
  const auto g = detail::make_grid(T, box, reach * median_of(T.h));
  const auto cells = detail::cell_of(T, g);
  std::vector<std::size_t> start(g.total + 1, 0);
  for (std::size_t c : cells) ++start[c + 1];
  for (std::size_t c = 0; c < g.total; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> members(T.size());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < T.size(); ++i) members[fill[cells[i]]++] = std::uint32_t(i);
  }
  const auto period = image_periods(box);
  std::string error;
  std::size_t out_of_memory_at = 0;  // the particle (+1) whose list did not fit, if any
  const std::size_t n = Q.size();
#pragma omp parallel for schedule(guided) if (n > 4096)
  for (std::size_t q = 0; q < n; ++q) try {
      const double rq = reach * Q.h[q], rq2 = rq * rq;
      std::array<std::vector<int>, 3> cell, image;
      bool too_wide = false;
      for (int d = 0; d < Dim; ++d)
        too_wide |= !detail::axis_cells(g, box, d, Q.x[d][q], rq, NeighbourList::kMaxImage, cell[d],
                                        image[d]);
      for (int d = Dim; d < 3; ++d) {
        cell[d] = {0};
        image[d] = {0};
      }
      if (too_wide) {
#pragma omp critical
        error = "cross-set neighbour search: the kernel support of particle " +
                std::to_string(Q.id[q]) + " spans more than " +
                std::to_string(NeighbourList::kMaxImage) + " periodic box lengths";
        continue;
      }
      auto& out = found[q];
      for (std::size_t i = 0; i < cell[0].size(); ++i)
        for (std::size_t j = 0; j < cell[1].size(); ++j)
          for (std::size_t k = 0; k < cell[2].size(); ++k) {
            const std::array<int, 3> im{image[0][i], image[1][j], image[2][k]};
            const std::array<int, 3> cc{cell[0][i], cell[1][j], cell[2][k]};
            std::array<int, Dim> c;
            for (int d = 0; d < Dim; ++d) c[d] = cc[d];
            const std::size_t ci = g.index(c);
            for (std::size_t s = start[ci]; s < start[ci + 1]; ++s) {
              const std::uint32_t t = members[s];
              double r2 = 0.0;
              for (int d = 0; d < Dim; ++d) {
                const double dx = Q.x[d][q] - T.x[d][t] - im[d] * period[d];
                r2 += dx * dx;
              }
              if (r2 < rq2 && keep(q, t, r2)) out.emplace_back(t, NeighbourList::pack(im));
            }
          }
    } catch (const std::bad_alloc&) {
      // A failed allocation must not escape the parallel region (std::terminate), and nothing
      // here may allocate: the message is written after the region.
#pragma omp atomic write
      out_of_memory_at = q + 1;
    }
  if (out_of_memory_at > 0)
    throw std::runtime_error("cross-set neighbour search: out of memory at particle " +
                             std::to_string(Q.id[out_of_memory_at - 1]) +
                             ": the smoothing lengths grew, or the run is too large for this "
                             "machine");
  if (!error.empty()) throw std::runtime_error(error);
  return found;
}

std::array<int, 3> unpack(std::uint32_t code) {
  return {NeighbourList::image(code, 0), NeighbourList::image(code, 1),
          NeighbourList::image(code, 2)};
}

std::uint32_t negated(std::uint32_t code) {
  const auto s = unpack(code);
  return NeighbourList::pack({-s[0], -s[1], -s[2]});
}

/// Fills `list` from the entries of each a (sorted here: the core, then the rest, each by b
/// and image), starting it with the build's h; the entries' images refer to A's and B's
/// positions as they are.
template <int Dim>
void fill(std::vector<std::vector<Entry>>& entries, const ParticleSet<Dim>& A,
          const ParticleSet<Dim>& B, const Box<Dim>& box, double kernel_radius, double skin,
          double core_skin, CrossList& list) {
  list.kernel_radius = kernel_radius;
  list.skin = skin;
  list.core_skin = core_skin;
  list.core_only = false;
  list.drift = 0.0;
  list.h_built_a = A.h;
  list.h_built_b = B.h;
  list.offsets.assign(A.size() + 1, 0);
  list.core_end.assign(A.size(), 0);
  const auto period = image_periods(box);
  const double core_reach = kernel_radius * (1.0 + core_skin);
  for (std::size_t a = 0; a < A.size(); ++a) {
    auto& e = entries[a];
    std::sort(e.begin(), e.end());
    const auto rest = std::stable_partition(e.begin(), e.end(), [&](const Entry& entry) {
      const auto [b, code] = entry;
      double r2 = 0.0;
      for (int d = 0; d < Dim; ++d) {
        const double dx = A.x[d][a] - B.x[d][b] - NeighbourList::image(code, d) * period[d];
        r2 += dx * dx;
      }
      const double r = core_reach * std::max(A.h[a], B.h[b]);
      return r2 < r * r;
    });
    list.core_end[a] = list.offsets[a] + std::uint64_t(rest - e.begin());
    list.offsets[a + 1] = list.offsets[a] + e.size();
  }
  list.indices.resize(list.offsets.back());
  list.images.resize(list.offsets.back());
  for (std::size_t a = 0; a < A.size(); ++a)
    for (std::size_t k = 0; k < entries[a].size(); ++k) {
      list.indices[list.offsets[a] + k] = entries[a][k].first;
      list.images[list.offsets[a] + k] = entries[a][k].second;
    }
}

}  // namespace

/// The positions, h, masses and ids of `p` with positions wrapped into the box, and the
/// number of box lengths each was shifted by per axis (for the images of the final entries).
template <int Dim>
ParticleSet<Dim> wrapped(const ParticleSet<Dim>& p, const Box<Dim>& box,
                         std::vector<std::array<int, 3>>& shift) {
  ParticleSet<Dim> w;
  w.x = p.x;
  w.h = p.h;
  w.m = p.m;
  w.id = p.id;
  shift.assign(p.size(), {0, 0, 0});
  for (int d = 0; d < Dim; ++d) {
    if (!box.periodic[d]) continue;
    for (std::size_t a = 0; a < p.size(); ++a) {
      w.x[d][a] = box.wrap(d, p.x[d][a]);
      shift[a][d] = int(std::lround((p.x[d][a] - w.x[d][a]) / box.length(d)));
    }
  }
  return w;
}

template <int Dim>
void build_cross_neighbours(const ParticleSet<Dim>& A_in, const ParticleSet<Dim>& B_in,
                            const Box<Dim>& box, double kernel_radius, double skin, CrossList& list,
                            double core_skin) {
  // The sets' positions may be unwrapped (their own lists keep them so between builds): search
  // with wrapped copies, then shift each entry's image back to the positions as they are.
  std::vector<std::array<int, 3>> shift_a, shift_b;
  const ParticleSet<Dim> A = wrapped(A_in, box, shift_a), B = wrapped(B_in, box, shift_b);
  const double reach = kernel_radius * (1.0 + skin);
  // Pairs within a's reach, gathered by a; then pairs within b's reach but outside a's,
  // gathered by b and handed to a (image negated). Together: r < reach max(h_a, h_b).
  auto entries = gather(A, B, box, reach, [](std::size_t, std::size_t, double) { return true; });
  const auto from_b = gather(B, A, box, reach, [&](std::size_t, std::size_t a, double r2) {
    const double ra = reach * A.h[a];
    return !(r2 < ra * ra);
  });
  for (std::size_t b = 0; b < B.size(); ++b)
    for (const auto& [a, code] : from_b[b])
      entries[a].emplace_back(std::uint32_t(b), negated(code));
  for (std::size_t a = 0; a < A.size(); ++a)
    for (auto& [b, code] : entries[a]) {
      auto s = unpack(code);
      for (int d = 0; d < Dim; ++d) s[d] += shift_a[a][d] - shift_b[b][d];
      code = NeighbourList::pack(s);
    }
  fill(entries, A_in, B_in, box, kernel_radius, skin, core_skin, list);
}

template <int Dim>
void brute_force_cross_neighbours(const ParticleSet<Dim>& A, const ParticleSet<Dim>& B,
                                  const Box<Dim>& box, double kernel_radius, double skin,
                                  CrossList& list, double core_skin) {
  const double reach = kernel_radius * (1.0 + skin);
  const auto period = image_periods(box);
  std::array<int, 3> extent{0, 0, 0};
  const double hmax = std::max(max_of(A.h), max_of(B.h));
  for (int d = 0; d < Dim; ++d) {
    if (!box.periodic[d]) continue;
    // Positions may be unwrapped: reach further by how far any lies outside the box.
    double excess = 0.0;
    for (const auto* p : {&A, &B})
      for (double x : p->x[d]) excess = std::max({excess, x - box.hi[d], box.lo[d] - x});
    extent[d] = int((reach * hmax + 2.0 * excess) / period[d]) + 1;
  }
  std::vector<std::vector<Entry>> entries(A.size());
  for (std::size_t a = 0; a < A.size(); ++a)
    for (std::size_t b = 0; b < B.size(); ++b) {
      std::array<int, 3> s{};
      for (s[0] = -extent[0]; s[0] <= extent[0]; ++s[0])
        for (s[1] = -extent[1]; s[1] <= extent[1]; ++s[1])
          for (s[2] = -extent[2]; s[2] <= extent[2]; ++s[2]) {
            double r2 = 0.0;
            for (int d = 0; d < Dim; ++d) {
              const double dx = A.x[d][a] - B.x[d][b] - s[d] * period[d];
              r2 += dx * dx;
            }
            const double r = reach * std::max(A.h[a], B.h[b]);
            if (r2 < r * r) entries[a].emplace_back(std::uint32_t(b), NeighbourList::pack(s));
          }
    }
  fill(entries, A, B, box, kernel_radius, skin, core_skin, list);
}

CrossList transpose(const CrossList& ab, std::size_t b_count) {
  CrossList ba;
  ba.kernel_radius = ab.kernel_radius;
  ba.skin = ab.skin;
  ba.core_skin = ab.core_skin;
  ba.core_only = ab.core_only;
  ba.drift = ab.drift;
  ba.h_built_a = ab.h_built_b;
  ba.h_built_b = ab.h_built_a;
  const std::size_t a_count = ab.offsets.size() - 1;
  // Core membership is a property of the pair (its criterion is symmetric): each b's core is
  // the transpose of the a-side cores, placed first.
  std::vector<std::uint64_t> core_count(b_count, 0);
  ba.offsets.assign(b_count + 1, 0);
  for (std::size_t a = 0; a < a_count; ++a)
    for (std::uint64_t k = ab.offsets[a]; k < ab.offsets[a + 1]; ++k) {
      const std::uint32_t b = ab.indices[k];
      ++ba.offsets[b + 1];
      if (k < ab.core_end[a]) ++core_count[b];
    }
  for (std::size_t b = 0; b < b_count; ++b) ba.offsets[b + 1] += ba.offsets[b];
  ba.core_end.resize(b_count);
  for (std::size_t b = 0; b < b_count; ++b) ba.core_end[b] = ba.offsets[b] + core_count[b];
  ba.indices.resize(ab.pairs());
  ba.images.resize(ab.pairs());
  ba.source.resize(ab.pairs());
  ba.target.resize(ab.pairs());
  std::vector<std::uint64_t> at_core(ba.offsets.begin(), ba.offsets.end() - 1);
  std::vector<std::uint64_t> at_rest(ba.core_end);
  // Walking a in order fills each b's core and rest, each ordered by a (and by image within
  // one a).
  for (std::size_t a = 0; a < a_count; ++a)
    for (std::uint64_t k = ab.offsets[a]; k < ab.offsets[a + 1]; ++k) {
      const std::uint32_t b = ab.indices[k];
      const std::uint64_t to = k < ab.core_end[a] ? at_core[b]++ : at_rest[b]++;
      ba.indices[to] = std::uint32_t(a);
      ba.source[to] = k;
      ba.target[k] = to;
      ba.images[to] = negated(ab.images[k]);
    }
  return ba;
}

void decide_core(CrossList& ab, CrossList& ba, const std::vector<double>& h_a,
                 const std::vector<double>& h_b) {
  bool core = ab.core_end.size() == h_a.size();
  for (std::size_t a = 0; core && a < h_a.size(); ++a) core = ab.core_covers_a(a, h_a[a]);
  for (std::size_t b = 0; core && b < h_b.size(); ++b) core = ab.core_covers_b(b, h_b[b]);
  ab.core_only = ba.core_only = core;
}

#define MULTIGRAIN_INSTANTIATE(D)                                                             \
  template void build_cross_neighbours<D>(const ParticleSet<D>&, const ParticleSet<D>&,       \
                                          const Box<D>&, double, double, CrossList&, double); \
  template void brute_force_cross_neighbours<D>(const ParticleSet<D>&, const ParticleSet<D>&, \
                                                const Box<D>&, double, double, CrossList&,    \
                                                double);
MULTIGRAIN_INSTANTIATE(1)
MULTIGRAIN_INSTANTIATE(2)
MULTIGRAIN_INSTANTIATE(3)
#undef MULTIGRAIN_INSTANTIATE

}  // namespace multigrain::solver
