// What every snapshot a reader returns must hold, whatever the bytes it read: each array of a
// particle set as long as the set, over `axes` position and velocity axes (Phantom's reader
// always fills three; ours the snapshot's dimension). A fuzz target aborts (a finding) when one
// does not.
#pragma once

#include <cstdlib>

#include "multigrain/readers/readers.hpp"

namespace multigrain::fuzz {

inline void abort_unless_consistent(const solver::Snapshot& s, int axes) {
  for (int d = 0; d < axes; ++d)
    if (s.x[std::size_t(d)].size() != s.size() || s.v[std::size_t(d)].size() != s.size())
      std::abort();
  if (s.h.size() != s.size() || s.rho.size() != s.size()) std::abort();
  for (const auto& eps : s.eps)
    if (eps.size() != s.size()) std::abort();
  for (const auto& phase : s.dust_phases)
    if (phase.h.size() != phase.size() || phase.x[0].size() != phase.size()) std::abort();
}

}  // namespace multigrain::fuzz
