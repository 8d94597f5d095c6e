// Reading other codes' snapshots (and our own) into a solver::Snapshot, for `multigrain check`:
// Phantom's native dump format (Fortran sequential records, tagged header blocks; Phantom's
// src/main/utils_dumpfiles.f90 and readwrite_dumps.f90 define it), Phantom's HDF5 layout as
// written by its phantom2hdf5 converter, and multigrain's own HDF5 snapshots. Bad files give a
// runtime_error naming the file and what is wrong (truncated record, missing array, ...).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "multigrain/solver/snapshot.hpp"

namespace multigrain::readers {

struct SnapshotFile {
  solver::Snapshot snapshot;  // gas (or mixture) particles, and any two-fluid dust phases
  std::string format;         // "phantom", "phantom-h5", "multigrain" or "csv"
  /// Header values by tag; a repeated tag (an array, e.g. massoftype, grainsize) keeps all.
  std::map<std::string, std::vector<double>> header;
  /// Scene parameters the file carries (multigrain's `parameters` group; none for Phantom).
  std::map<std::string, std::string> params;
  std::string scene;  // the scene that wrote it (multigrain), else ""
  /// A multigrain checkpoint's intermediate outputs so far (JSON text), else "".
  std::string outputs_json;
  /// The periodic box, where the file says (Phantom: xmin ... zmax).
  std::array<double, 3> lo{}, hi{};
  bool box_known = false;
  /// Particle counts per Phantom type (1 gas, 7 the first dust type), or {gas, dust phases}.
  std::map<std::string, std::size_t> counts;
  /// How the file was read (e.g. density from h, dead particles skipped), for the JSON.
  std::vector<std::string> notes;
};

/// "auto" picks by content: Phantom's native magic numbers, or HDF5 with a /header group
/// (phantom2hdf5) or a `scene` attribute (multigrain). Throws ParameterError for an unknown
/// format name and runtime_error for an unreadable file.
SnapshotFile read_snapshot(const std::filesystem::path& path, const std::string& format = "auto");

/// The formats read_snapshot accepts.
const std::vector<std::string>& snapshot_formats();

/// Phantom's native dump alone (exposed for the fuzz target and tests).
SnapshotFile read_phantom_native(const std::filesystem::path& path);
SnapshotFile read_phantom_native_bytes(const std::string& bytes, const std::string& name);
SnapshotFile read_phantom_hdf5(const std::filesystem::path& path);
SnapshotFile read_multigrain_hdf5(const std::filesystem::path& path);
/// The CSV layout for any other code: a line "# t = <time>", a header row, then one row per
/// particle. Columns: type (0 gas, j >= 1 the j-th two-fluid dust phase; absent: all gas), x
/// (y, z: the dimension is the last present), vx (vy, vz), m, rho (required), h, u, eps1 ...
/// (one-fluid dust fractions). Other columns are ignored.
SnapshotFile read_csv(const std::filesystem::path& path);
/// The CSV layout from text in memory (`name` for messages; the fuzz target's entry).
SnapshotFile read_csv_text(const std::string& text, const std::string& name);

}  // namespace multigrain::readers
