// Neighbour-list buffers on transparent huge pages where the kernel offers them (Linux
// madvise(MADV_HUGEPAGE); the usual "madvise" THP setting ignores memory not asked for): the
// list is the largest array (tens of MB) and a build otherwise page-faults through fresh 4 KiB
// pages (measured, 3D sound wave with 1.1e5 particles, A/B: list build 35-45% faster).
// Particle arrays are not advised: it gave no measurable gain, and same-index gathers from
// many 2 MiB-aligned arrays risk cache-set conflicts.
#pragma once

#include <cstddef>
#include <vector>

namespace multigrain::solver {

/// Advises huge pages for the 2 MiB-aligned interior of [p, p + bytes) if it spans at least
/// one huge page; a no-op elsewhere (and where madvise is unavailable).
void advise_huge_pages(void* p, std::size_t bytes);

/// Makes room for n elements in fresh, advised storage before anything touches it (a growing
/// vector's old elements are copied after the advice), so that first touch maps huge pages.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  std::vector<T> fresh;
  fresh.reserve(n);
  advise_huge_pages(fresh.data(), n * sizeof(T));
  fresh.assign(v.begin(), v.end());
  v.swap(fresh);
}

template <class T>
void resize_huge(std::vector<T>& v, std::size_t n, const T& value = T()) {
  reserve_huge(v, n);
  v.resize(n, value);
}

}  // namespace multigrain::solver
