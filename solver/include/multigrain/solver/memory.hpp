// Large particle and neighbour arrays on transparent huge pages where the kernel offers them
// (Linux madvise(MADV_HUGEPAGE); the usual "madvise" THP setting ignores memory not asked
// for). Pair loops gather from arrays of tens of MB: with 4 KiB pages most gathers miss the
// TLB, and list builds page-fault on fresh buffers (measured, 3D sound wave with 1.1e5
// particles, A/B of two binaries: whole run 2-5% faster on one thread, 6-10% on two, list
// build 35% faster).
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
