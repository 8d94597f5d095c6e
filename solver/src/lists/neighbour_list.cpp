// Cell-grid neighbour search (see neighbours.hpp).
#include "multigrain/solver/lists/neighbour_list.hpp"

#include "grid.hpp"
#include "multigrain/solver/memory.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <new>
#include <stdexcept>
#include <string>

namespace multigrain::solver {
namespace {

using detail::cell_of;
using detail::Grid;
using detail::make_grid;

double max_h(const std::vector<double>& h) {
  return h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
}

}  // namespace

template <int Dim>
void permute(ParticleSet<Dim>& p, const std::vector<std::uint32_t>& perm) {
  std::vector<double> tmp(p.size());
  const std::size_t n = perm.size();
  auto apply = [&](std::vector<double>& v) {
    if (v.empty()) return;
#pragma omp parallel for schedule(static) if (n > 4096)
    for (std::size_t i = 0; i < n; ++i) tmp[i] = v[perm[i]];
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
  std::vector<double> block;
  for (auto& f : p.fields) {
    const std::size_t nc = f.components;
    if (nc == 1) {
      apply(f.value);
      apply(f.rate);
      continue;
    }
    block.resize(f.value.size());  // particle-major blocks of `components` values
    for (auto* v : {&f.value, &f.rate}) {
#pragma omp parallel for schedule(static) if (n > 4096)
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < nc; ++j) block[i * nc + j] = (*v)[perm[i] * nc + j];
      v->swap(block);
    }
  }
  std::vector<std::uint32_t> ids(p.size());
  for (std::size_t i = 0; i < perm.size(); ++i) ids[i] = p.id[perm[i]];
  p.id.swap(ids);
}

template <int Dim>
std::vector<std::uint32_t> sort_by_cell(ParticleSet<Dim>& p, const Box<Dim>& box,
                                        double cell_size) {
  const Grid<Dim> g = make_grid(p, box, cell_size);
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
double neighbour_cell_size(const ParticleSet<Dim>& p, double kernel_radius, double skin) {
  // The median h sets the cell size: with strongly varying h (a disc column's low-density top)
  // a cell sized on the largest h would put most particles in a few cells.
  if (p.size() == 0) return 1.0;
  std::vector<double> h = p.h;
  auto mid = h.begin() + std::ptrdiff_t(h.size() / 2);
  std::nth_element(h.begin(), mid, h.end());
  return kernel_radius * (1.0 + skin) * *mid;
}

template <int Dim>
void build_neighbours(const ParticleSet<Dim>& p, const Box<Dim>& box, double kernel_radius,
                      double skin, NeighbourList& list, double core_skin) {
  if (!(core_skin >= 0.0 && core_skin <= skin))
    throw std::invalid_argument("neighbour search: core_skin must be in [0, skin]");
  const std::size_t n = p.size();
  const double reach = kernel_radius * (1.0 + skin);
  const double core_reach = kernel_radius * (1.0 + core_skin);
  const Grid<Dim> g = make_grid(p, box, neighbour_cell_size(p, kernel_radius, skin));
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
  const auto period = image_periods(box);

  // Pass 1 (gather): each a collects every b within reach h_a, visiting the cells its own reach
  // spans; on a periodic axis through the infinite tiling of the box (each offset is one cell
  // of one image), on an open axis up to the edges. Pairs that b does not gather itself
  // (reach h_b <= r < reach h_a) are recorded for pass 2, which adds the mirror entry, so the
  // final lists are symmetric: r < reach max(h_a, h_b).
  const int threads = n > 4096 ? omp_get_max_threads() : 1;
  auto& buffers = list.scratch.indices;
  auto& image_buffers = list.scratch.images;
  auto& mirrors = list.scratch.mirrors;
  buffers.resize(std::size_t(threads));
  image_buffers.resize(std::size_t(threads));
  mirrors.resize(std::size_t(threads));
  std::vector<std::size_t> chunk_begin(threads + 1, n);
  std::vector<std::uint64_t> own(n + 1, 0), own_core(n, 0);
  std::string error;
  std::size_t out_of_memory_at = 0;  // the first particle (+1) of a share that did not fit
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t begin = n * std::size_t(t) / std::size_t(nt);
    const std::size_t end = n * std::size_t(t + 1) / std::size_t(nt);
    chunk_begin[t] = begin;
    // Thread-local vector headers (moved in from the scratch and back at the end): push_back
    // on headers that share a cache line with the other threads' would false-share.
    std::vector<std::uint32_t> buf = std::move(buffers[t]), imgs = std::move(image_buffers[t]);
    std::vector<NeighbourList::Mirror> mir = std::move(mirrors[t]);
    buf.clear();
    imgs.clear();
    mir.clear();
    reserve_huge(buf, (end - begin) * 64);
    reserve_huge(imgs, (end - begin) * 64);
    std::array<std::vector<int>, Dim> axis_cell, axis_image;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> skin_entries;
    // An allocation that fails in here must not escape the parallel region (std::terminate,
    // no message, no last good state): it is recorded and thrown after it.
    try {
      for (std::size_t a = begin; a < end; ++a) {
        const double ha = p.h[a], ra = reach * ha, ra2 = ra * ra;
        bool too_wide = false;
        for (int d = 0; d < Dim; ++d)
          too_wide |= !detail::axis_cells(g, box, d, p.x[d][a], ra, NeighbourList::kMaxImage,
                                          axis_cell[d], axis_image[d]);
        if (too_wide) {
#pragma omp critical
          error = "neighbour search: the kernel support of particle " + std::to_string(p.id[a]) +
                  " (" + std::to_string(ra) + ") spans more than " +
                  std::to_string(NeighbourList::kMaxImage) +
                  " periodic box lengths; use a longer box or more particles";
          continue;
        }
        const std::size_t before = buf.size();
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
            if (r2 < ra2) {
              // Core entries first, the skin after them (see NeighbourList).
              const double core = core_reach * std::max(ha, p.h[b]);
              const bool in_core = r2 < core * core;
              if (in_core) {
                buf.push_back(b);
                imgs.push_back(code);
              } else {
                skin_entries.emplace_back(b, code);
              }
              const double rb = reach * p.h[b];
              if (!(r2 < rb * rb)) {  // b does not gather a: mirror entry (b, a, -image)
                const std::array<int, 3> back{-image[0], -image[1], -image[2]};
                mir.push_back({b, std::uint32_t(a), NeighbourList::pack(back), in_core});
              }
            }
          }
        };
        std::array<int, 3> cc{0, 0, 0};
        for (std::size_t i = 0; i < axis_cell[0].size(); ++i) {
          cc[0] = axis_cell[0][i];
          image[0] = axis_image[0][i];
          shifted[0] = p.x[0][a] - image[0] * period[0];
          if constexpr (Dim == 1) {
            visit(std::size_t(cc[0]));
          } else {
            for (std::size_t j = 0; j < axis_cell[1].size(); ++j) {
              cc[1] = axis_cell[1][j];
              image[1] = axis_image[1][j];
              shifted[1] = p.x[1][a] - image[1] * period[1];
              if constexpr (Dim == 2) {
                visit(g.index({cc[0], cc[1]}));
              } else {
                for (std::size_t l = 0; l < axis_cell[2].size(); ++l) {
                  cc[2] = axis_cell[2][l];
                  image[2] = axis_image[2][l];
                  shifted[2] = p.x[2][a] - image[2] * period[2];
                  visit(g.index({cc[0], cc[1], cc[2]}));
                }
              }
            }
          }
        }
        own_core[a] = buf.size() - before;
        for (const auto& [b, code] : skin_entries) {
          buf.push_back(b);
          imgs.push_back(code);
        }
        skin_entries.clear();
        own[a + 1] = buf.size() - before;
      }
    } catch (const std::bad_alloc&) {
      // Nothing that allocates here: the message is written after the region.
#pragma omp atomic write
      out_of_memory_at = begin + 1;
    }
    buffers[t] = std::move(buf);
    image_buffers[t] = std::move(imgs);
    mirrors[t] = std::move(mir);
  }
  if (out_of_memory_at > 0)
    throw std::runtime_error(
        "neighbour search: out of memory for the neighbour lists (one thread's share, from "
        "particle " +
        std::to_string(p.id[out_of_memory_at - 1]) +
        "): the smoothing lengths grew, or the run is too large for this machine");
  if (!error.empty()) throw std::runtime_error(error);

  // Pass 2 (serial, so the order is fixed): entries of a are its own core, the mirrored core
  // (in order of the particle that gathered them), its own skin, the mirrored skin.
  // Independent of the thread count.
  std::vector<std::uint64_t> extra_core(n, 0), extra_skin(n, 0);
  for (int t = 0; t < threads; ++t)
    for (const auto& e : mirrors[t]) ++(e.core ? extra_core : extra_skin)[e.to];
  for (std::size_t a = 0; a < n; ++a) own[a + 1] += own[a];
  list.start(kernel_radius, skin, core_skin, p.h);
  list.core_end.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    list.offsets[a + 1] = list.offsets[a] + (own[a + 1] - own[a]) + extra_core[a] + extra_skin[a];
    list.core_end[a] = list.offsets[a] + own_core[a] + extra_core[a];
  }
  resize_huge(list.indices, list.offsets[n]);
  resize_huge(list.images, list.offsets[n]);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    auto from = std::ptrdiff_t(0);
    const std::size_t end = n * std::size_t(t + 1) / std::size_t(threads);
    auto copy = [&](std::uint64_t count, std::uint64_t at) {
      const auto c = std::ptrdiff_t(count), to = std::ptrdiff_t(at);
      std::copy(buffers[t].begin() + from, buffers[t].begin() + from + c,
                list.indices.begin() + to);
      std::copy(image_buffers[t].begin() + from, image_buffers[t].begin() + from + c,
                list.images.begin() + to);
      from += c;
    };
    for (std::size_t a = chunk_begin[t]; a < end; ++a) {
      copy(own_core[a], list.offsets[a]);
      copy(own[a + 1] - own[a] - own_core[a], list.core_end[a]);
    }
  }
  std::vector<std::uint64_t> fill_core(n), fill_skin(n);
  for (std::size_t a = 0; a < n; ++a) {
    fill_core[a] = list.offsets[a] + own_core[a];
    fill_skin[a] = list.core_end[a] + (own[a + 1] - own[a] - own_core[a]);
  }
  for (int t = 0; t < threads; ++t)
    for (const auto& e : mirrors[t]) {
      auto& at = (e.core ? fill_core : fill_skin)[e.to];
      list.indices[at] = e.from;
      list.images[at++] = e.image;
    }
  list.mark_images();
}

template <int Dim>
void brute_force_neighbours(const ParticleSet<Dim>& p, const Box<Dim>& box, double kernel_radius,
                            double skin, NeighbourList& list, double core_skin) {
  const std::size_t n = p.size();
  const double reach = kernel_radius * (1.0 + skin);
  const double core_reach = kernel_radius * (1.0 + core_skin);
  const auto period = image_periods(box);
  // Every image within reach: |image| <= reach max h / L + 1 on periodic axes.
  std::array<int, 3> extent{0, 0, 0};
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d]) extent[d] = int(reach * max_h(p.h) / period[d]) + 1;
  list.start(kernel_radius, skin, core_skin, p.h);
  list.core_end.assign(n, 0);
  list.indices.clear();
  list.images.clear();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> skin_entries;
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
            const double hmax = std::max(p.h[a], p.h[b]);
            const double rmax = reach * hmax, rcore = core_reach * hmax;
            if (r2 < rcore * rcore) {
              list.indices.push_back(std::uint32_t(b));
              list.images.push_back(NeighbourList::pack(s));
            } else if (r2 < rmax * rmax) {
              skin_entries.emplace_back(std::uint32_t(b), NeighbourList::pack(s));
            }
          }
    }
    list.core_end[a] = list.indices.size();
    for (const auto& [b, code] : skin_entries) {
      list.indices.push_back(b);
      list.images.push_back(code);
    }
    skin_entries.clear();
    list.offsets[a + 1] = list.indices.size();
  }
  list.mark_images();
}

#define MULTIGRAIN_INSTANTIATE(D)                                                               \
  template void permute<D>(ParticleSet<D>&, const std::vector<std::uint32_t>&);                 \
  template std::vector<std::uint32_t> sort_by_cell<D>(ParticleSet<D>&, const Box<D>&, double);  \
  template void build_neighbours<D>(const ParticleSet<D>&, const Box<D>&, double, double,       \
                                    NeighbourList&, double);                                    \
  template double neighbour_cell_size<D>(const ParticleSet<D>&, double, double);                \
  template void brute_force_neighbours<D>(const ParticleSet<D>&, const Box<D>&, double, double, \
                                          NeighbourList&, double);
MULTIGRAIN_INSTANTIATE(1)
MULTIGRAIN_INSTANTIATE(2)
MULTIGRAIN_INSTANTIATE(3)
#undef MULTIGRAIN_INSTANTIATE

}  // namespace multigrain::solver
