// What a Phantom dump means in our terms (the mapping behind `multigrain check` on Phantom's
// files): the scene parameters its header and particles carry, and its settling column's frame.
#pragma once

#include <map>
#include <string>

#include "multigrain/common/params.hpp"
#include "multigrain/readers/readers.hpp"
#include "multigrain/solver/snapshot.hpp"

namespace multigrain::readers {

/// A header entry's first value, or `fallback` when the dump has none.
double header_value(const SnapshotFile& f, const std::string& tag, double fallback);

/// Parameters a Phantom dump carries for a problem (its header has no drag settings: K, t_s
/// and the initial states of the shock tubes must be given, or take our defaults, which are
/// Phantom's), and the frame shift that puts its wave in ours (Phantom's DUSTYWAVE starts as
/// A sin(k(x - xmin)) on [xmin, xmax], ours as A sin(k x) on [0, L)). Where a value is derived
/// rather than read, how it was derived goes into `how` (the JSON's param_sources).
std::map<std::string, std::string> phantom_params(const std::string& problem, const SnapshotFile& f,
                                                  double& x_shift,
                                                  std::map<std::string, std::string>& how);

/// Phantom's settling column in our code units and axes: z (ours, in H) from y (Phantom's
/// vertical, in udist), time in 1/Omega from utime; the scales go into `frame`.
void phantom_settling_frame(solver::Snapshot& s, const SnapshotFile& f, const ParamValues& values,
                            std::map<std::string, double>& frame);

/// Phantom's 3D column in our frame, as our scene's parameters: its box width in H, and its
/// lattice when the particle count is that of Phantom's dustsettle column n across (n x rows x
/// 24, scenes' --column phantom), else our layers with n from the midplane spacing h/hfact.
struct PhantomColumn {
  std::map<std::string, std::string> params, notes;
};
PhantomColumn phantom_column_geometry(const solver::Snapshot& s, const SnapshotFile& f,
                                      const std::map<std::string, double>& frame, double zmax,
                                      const std::string& path);

}  // namespace multigrain::readers
