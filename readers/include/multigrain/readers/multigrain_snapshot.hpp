// Our own snapshot format, HDF5: written here (by `run --out`, `--checkpoint`), read by
// read_multigrain_hdf5 (readers.hpp). The solver itself needs no HDF5.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "multigrain/solver/snapshot.hpp"

namespace multigrain::readers {

/// What a snapshot file says of the run beside its particles.
struct SnapshotMetadata {
  std::string scene;
  std::map<std::string, std::string> params;
  std::string code_version;
  /// A checkpoint's intermediate outputs so far (the run's JSON "outputs", as JSON text), so
  /// that a restart reports all of them; empty: none (not written).
  std::string outputs_json = {};
  std::string units = "code units (G-free, scene-defined); see scene help";
};

/// Writes an HDF5 file (atomically: temporary file, then rename). Datasets carry `units` and
/// `description` attributes; the root carries time, step, scene, parameters and code version.
void write_multigrain_hdf5(const std::filesystem::path& path, const solver::Snapshot& s,
                           const SnapshotMetadata& meta);

}  // namespace multigrain::readers
