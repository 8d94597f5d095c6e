// multigrain's own HDF5 snapshots (solver/src/snapshot.cpp writes them), and the format
// dispatch of read_snapshot.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "hdf5_support.hpp"
#include "multigrain/common/params.hpp"
#include "multigrain/readers/readers.hpp"

namespace multigrain::readers {

const std::vector<std::string>& snapshot_formats() {
  static const std::vector<std::string> formats = {"auto", "phantom", "phantom-h5", "multigrain",
                                                   "csv"};
  return formats;
}

namespace {

/// Every value of a dataset must satisfy `ok`; else the file, the dataset, the particle, the
/// value and the allowed range are named (a NaN density or a negative mass is the file's fault,
/// and never reaches a comparison or a restart).
template <class Ok>
void require_all(const std::filesystem::path& path, const std::string& dataset,
                 const std::vector<double>& values, std::size_t n, Ok ok, const char* range) {
  if (values.size() != n)
    throw std::runtime_error(fmt::format("{}: dataset {} has {} values for {} particles",
                                         path.string(), dataset, values.size(), n));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!ok(values[i]))
      throw std::runtime_error(fmt::format("{}: dataset {}, particle {}: {} is not in {}",
                                           path.string(), dataset, i, values[i], range));
}
bool finite(double v) {
  return std::isfinite(v);
}
// Quiet comparisons: an ordered comparison with NaN raises the invalid flag (trapped in the
// debug build), and a NaN is exactly what is looked for here.
bool positive(double v) {
  return std::isfinite(v) && std::isgreater(v, 0.0);
}

SnapshotFile read_multigrain_hdf5_here(const std::filesystem::path& path);

}  // namespace

SnapshotFile read_multigrain_hdf5(const std::filesystem::path& path) {
  detail::refuse_if_libhdf5_crashes(path, [&] { read_multigrain_hdf5_here(path); });
  return read_multigrain_hdf5_here(path);
}

namespace {

/// read_multigrain_hdf5 in this process.
SnapshotFile read_multigrain_hdf5_here(const std::filesystem::path& path) {
  detail::H5File file(path);
  SnapshotFile f;
  f.format = "multigrain";
  solver::Snapshot& s = f.snapshot;
  s.t = file.number_attribute("/", "time");
  if (!std::isfinite(s.t) || s.t < 0)
    throw std::runtime_error(
        fmt::format("{}: attribute time = {} is not in [0, inf)", path.string(), s.t));
  const double step = file.number_attribute("/", "step");
  // Checked before the cast: a double beyond long's range cast to long is undefined.
  if (!std::isfinite(step) || step < 0 || step > 1e15 || step != std::floor(step))
    throw std::runtime_error(fmt::format(
        "{}: attribute step = {} is not a whole number in [0, 1e15]", path.string(), step));
  s.step = long(step);
  s.dim = int(file.number_attribute("/", "dimensions"));
  if (s.dim < 1 || s.dim > 3)
    throw std::runtime_error(fmt::format("{}: dimensions = {} (1 to 3)", path.string(), s.dim));
  f.scene = file.string_attribute("/", "scene");
  if (file.has_attribute("/", "outputs")) f.outputs_json = file.string_attribute("/", "outputs");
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
    for (int d = 0; d < s.dim; ++d) {
      require_all(path, prefix + axes[d], set.x[d], n, finite, "(-inf, inf)");
      require_all(path, prefix + "v" + axes[d], set.v[d], n, finite, "(-inf, inf)");
    }
    require_all(path, prefix + "m", set.m, n, positive, "(0, inf)");
    require_all(path, prefix + "h", set.h, n, positive, "(0, inf)");
    require_all(path, prefix + "rho", set.rho, n, positive, "(0, inf)");
  };
  read_set("", s);
  if (file.has("u")) {
    s.u = file.read("u");
    require_all(
        path, "u", s.u, s.size(),
        [](double v) { return std::isfinite(v) && std::isgreaterequal(v, 0.0); }, "[0, inf)");
  }
  for (int j = 1; file.has("eps" + std::to_string(j)); ++j) {
    s.eps.push_back(file.read("eps" + std::to_string(j)));
    require_all(
        path, "eps" + std::to_string(j), s.eps.back(), s.size(),
        [](double v) { return std::isgreaterequal(v, 0.0) && std::islessequal(v, 1.0); }, "[0, 1]");
  }
  for (int j = 1; file.has("dust" + std::to_string(j)); ++j) {
    solver::Snapshot::Phase phase;
    read_set("dust" + std::to_string(j) + "/", phase);
    s.dust_phases.push_back(std::move(phase));
  }
  if (file.has("restart")) {  // a checkpoint (multigrain run --checkpoint)
    for (const auto& name : file.members("restart")) {
      s.restart[name] = file.read("restart/" + name);
      const auto& values = s.restart[name];
      require_all(path, "restart/" + name, values, values.size(), finite, "(-inf, inf)");
    }
    for (const auto& name : file.attribute_names("restart")) {
      // A bound or an output time may be infinite (none); NaN is no number at all.
      const double v = file.number_attribute("restart", name);
      if (std::isnan(v) || (std::isinf(v) && v < 0))
        throw std::runtime_error(
            fmt::format("{}: restart attribute {} = {} is not a number (finite, or +inf for none)",
                        path.string(), name, v));
      s.restart_numbers[name] = v;
    }
  }
  f.counts["gas"] = s.size();
  for (std::size_t j = 0; j < s.dust_phases.size(); ++j)
    f.counts["dust phase " + std::to_string(j + 1)] = s.dust_phases[j].size();
  f.header["time"] = {s.t};
  return f;
}

}  // namespace

SnapshotFile read_csv(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::ostringstream text;
  text << file.rdbuf();
  return read_csv_text(text.str(), path.string());
}

SnapshotFile read_csv_text(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  SnapshotFile f;
  f.format = "csv";
  solver::Snapshot& s = f.snapshot;
  std::string line;
  bool have_time = false;
  std::vector<std::string> columns;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (line[0] == '#') {  // "# t = 0.5" (the time) and free comments
      const auto eq = line.find('=');
      std::string key = line.substr(1, eq == std::string::npos ? std::string::npos : eq - 1);
      key.erase(0, key.find_first_not_of(' '));
      key.erase(key.find_last_not_of(' ') + 1);
      if (key == "t" && eq != std::string::npos) {
        try {
          s.t = std::stod(line.substr(eq + 1));
          have_time = true;
        } catch (const std::exception&) {
          throw std::runtime_error(
              fmt::format("{}:{}: the time is not a number", name, line_number));
        }
      }
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(" \r") + 1);
      cells.push_back(cell);
    }
    if (columns.empty()) {
      columns = cells;
      const auto has = [&](const std::string& c) {
        return std::find(columns.begin(), columns.end(), c) != columns.end();
      };
      for (const char* required : {"x", "vx", "m"})
        if (!has(required))
          throw std::runtime_error(
              fmt::format("{}: no '{}' column (the layout: type, x, y, z, "
                          "vx, vy, vz, m, h, rho, u, eps1 ...)",
                          name, required));
      // The dimension is the last axis present; every axis below it, and each axis's
      // velocity, must be there too (found by fuzzing: x and z without y).
      s.dim = has("z") ? 3 : has("y") ? 2 : 1;
      for (int d = 0; d < 3; ++d) {
        const std::string axis(1, "xyz"[d]);
        if (d < s.dim && !has(axis))
          throw std::runtime_error(fmt::format("{}: a '{}' column but no '{}' column", name,
                                               std::string(1, "xyz"[s.dim - 1]), axis));
        if (has("v" + axis) != (d < s.dim))
          throw std::runtime_error(fmt::format(
              "{}: {}D positions need the velocity columns {} (and no others): '{}' is {}", name,
              s.dim, std::string("vx,vy,vz").substr(0, std::size_t(4 * s.dim - 1)), "v" + axis,
              d < s.dim ? "missing" : "extra"));
      }
      continue;
    }
    if (cells.size() != columns.size())
      throw std::runtime_error(fmt::format("{}:{}: {} values for {} columns", name, line_number,
                                           cells.size(), columns.size()));
    std::map<std::string, double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      std::size_t used = 0;
      double value = 0;
      try {
        value = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cells[c].size() || cells[c].empty())
        throw std::runtime_error(fmt::format("{}:{}: column '{}': '{}' is not a number", name,
                                             line_number, columns[c], cells[c]));
      if (!std::isfinite(value))
        throw std::runtime_error(fmt::format("{}:{}: column '{}': '{}' is not finite", name,
                                             line_number, columns[c], cells[c]));
      row[columns[c]] = value;
    }
    // The ranges our own HDF5 reader holds a file to: a mass or density that is not positive,
    // a negative energy or a dust fraction outside [0, 1] is the file's error, not a result.
    const auto require_in = [&](const std::string& column, auto allowed, const char* range) {
      const auto it = row.find(column);
      if (it != row.end() && !allowed(it->second))
        throw std::runtime_error(fmt::format("{}:{}: column '{}': {} is not in {}", name,
                                             line_number, column, it->second, range));
    };
    require_in(
        "m", [](double v) { return v > 0; }, "(0, inf)");
    require_in(
        "h", [](double v) { return v > 0; }, "(0, inf)");
    require_in(
        "rho", [](double v) { return v > 0; }, "(0, inf)");
    require_in(
        "u", [](double v) { return v >= 0; }, "[0, inf)");
    for (int j = 1; row.contains("eps" + std::to_string(j)); ++j)
      require_in(
          "eps" + std::to_string(j), [](double v) { return v >= 0 && v <= 1; }, "[0, 1]");
    const double type_value = row.contains("type") ? row["type"] : 0.0;
    if (!(type_value >= 0 && type_value <= 100) || type_value != std::floor(type_value))
      throw std::runtime_error(
          fmt::format("{}:{}: type {} (a whole number: 0 gas, 1 ... 100 dust phases)", name,
                      line_number, type_value));
    const int type = int(type_value);
    const auto fill = [&](auto& set) {
      const char* axes[3] = {"x", "y", "z"};
      for (int d = 0; d < s.dim; ++d) {
        set.x[d].push_back(row.at(axes[d]));
        set.v[d].push_back(row.at(std::string("v") + axes[d]));
      }
      set.m.push_back(row["m"]);
      set.h.push_back(row.contains("h") ? row["h"] : 0.0);
      set.rho.push_back(row.contains("rho") ? row["rho"] : 0.0);
    };
    if (type == 0) {
      fill(s);
      if (row.contains("u")) s.u.push_back(row["u"]);
      for (int j = 1; row.contains("eps" + std::to_string(j)); ++j) {
        if (s.eps.size() < std::size_t(j)) s.eps.resize(std::size_t(j));
        s.eps[std::size_t(j - 1)].push_back(row["eps" + std::to_string(j)]);
      }
    } else {
      if (s.dust_phases.size() < std::size_t(type)) s.dust_phases.resize(std::size_t(type));
      fill(s.dust_phases[std::size_t(type - 1)]);
    }
  }
  if (columns.empty()) throw std::runtime_error(fmt::format("{}: no header row", name));
  if (!have_time) throw std::runtime_error(fmt::format("{}: no '# t = <time>' line", name));
  if (std::find(columns.begin(), columns.end(), "rho") == columns.end())
    throw std::runtime_error(fmt::format("{}: no 'rho' column", name));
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
        "parameter --format: '{}' is not one of auto, phantom, phantom-h5, multigrain, csv",
        format));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ParameterError(
        fmt::format("snapshot '{}' does not exist or is not a file", path.string()));
  if (format == "phantom") return read_phantom_native(path);
  if (format == "phantom-h5") return read_phantom_hdf5(path);
  if (format == "multigrain") return read_multigrain_hdf5(path);
  if (format == "csv" || (format == "auto" && path.extension() == ".csv")) return read_csv(path);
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
