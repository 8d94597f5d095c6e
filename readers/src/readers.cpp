// multigrain's own HDF5 snapshots (solver/src/snapshot.cpp writes them), and the format
// dispatch of read_snapshot.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "hdf5_support.hpp"
#include "multigrain/common/params.hpp"
#include "multigrain/readers/readers.hpp"

namespace multigrain::readers {

const std::vector<std::string>& snapshot_formats() {
  static const std::vector<std::string> formats = {"auto", "phantom", "phantom-h5", "multigrain"};
  return formats;
}

SnapshotFile read_multigrain_hdf5(const std::filesystem::path& path) {
  detail::H5File file(path);
  SnapshotFile f;
  f.format = "multigrain";
  solver::Snapshot& s = f.snapshot;
  s.t = file.number_attribute("/", "time");
  s.step = long(file.number_attribute("/", "step"));
  s.dim = int(file.number_attribute("/", "dimensions"));
  if (s.dim < 1 || s.dim > 3)
    throw std::runtime_error(fmt::format("{}: dimensions = {} (1 to 3)", path.string(), s.dim));
  f.scene = file.string_attribute("/", "scene");
  if (file.has("parameters"))
    for (const auto& name : file.attribute_names("parameters"))
      f.params[name] = file.string_attribute("parameters", name);
  const char* axes[3] = {"x", "y", "z"};
  const auto read_set = [&](const std::string& prefix, auto& set) {
    for (int d = 0; d < s.dim; ++d) {
      set.x[d] = file.read(prefix + axes[d]);
      set.v[d] = file.read(prefix + "v" + axes[d]);
    }
    set.m = file.read(prefix + "m");
    set.h = file.read(prefix + "h");
    set.rho = file.read(prefix + "rho");
    const std::size_t n = set.m.size();
    for (int d = 0; d < s.dim; ++d)
      if (set.x[d].size() != n || set.v[d].size() != n)
        throw std::runtime_error(
            fmt::format("{}: {}positions or velocities of {} particles, "
                        "masses of {}",
                        path.string(), prefix, set.x[d].size(), n));
    if (set.h.size() != n || set.rho.size() != n)
      throw std::runtime_error(
          fmt::format("{}: {}h or rho of the wrong length", path.string(), prefix));
  };
  read_set("", s);
  if (file.has("u")) s.u = file.read("u");
  for (int j = 1; file.has("eps" + std::to_string(j)); ++j)
    s.eps.push_back(file.read("eps" + std::to_string(j)));
  for (int j = 1; file.has("dust" + std::to_string(j)); ++j) {
    solver::Snapshot::Phase phase;
    read_set("dust" + std::to_string(j) + "/", phase);
    s.dust_phases.push_back(std::move(phase));
  }
  f.counts["gas"] = s.size();
  for (std::size_t j = 0; j < s.dust_phases.size(); ++j)
    f.counts["dust phase " + std::to_string(j + 1)] = s.dust_phases[j].size();
  f.header["time"] = {s.t};
  return f;
}

SnapshotFile read_snapshot(const std::filesystem::path& path, const std::string& format) {
  const auto& formats = snapshot_formats();
  if (std::find(formats.begin(), formats.end(), format) == formats.end())
    throw ParameterError(fmt::format(
        "parameter --format: '{}' is not one of auto, phantom, phantom-h5, multigrain", format));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ParameterError(
        fmt::format("snapshot '{}' does not exist or is not a file", path.string()));
  if (format == "phantom") return read_phantom_native(path);
  if (format == "phantom-h5") return read_phantom_hdf5(path);
  if (format == "multigrain") return read_multigrain_hdf5(path);
  if (!detail::is_hdf5(path)) return read_phantom_native(path);
  // HDF5: phantom2hdf5 writes /header and /particles; multigrain a `scene` attribute.
  bool phantom = false;
  {
    detail::H5File file(path);
    phantom = file.has("header") && file.has("particles");
  }
  return phantom ? read_phantom_hdf5(path) : read_multigrain_hdf5(path);
}

}  // namespace multigrain::readers
