// A snapshot of any code against an exact solution, in the norms of `run`: what `multigrain
// check` prints for each file, as a library (the command, a user's own tests, the Python
// module). The time and the physical parameters the file carries come from it (Phantom's
// headers: readers/phantom_mapping.hpp); the rest are given or default, and the result says
// which came from where.
#include "multigrain/check/check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "multigrain/common/params.hpp"
#include "multigrain/readers/phantom_mapping.hpp"
#include "multigrain/readers/readers.hpp"

namespace multigrain::check {
namespace {

using nlohmann::json;
using readers::phantom_column_geometry;
using readers::phantom_params;
using readers::phantom_settling_frame;
using readers::PhantomColumn;

json totals_json(const solver::Snapshot& s, const readers::SnapshotFile& f) {
  const auto set_totals = [&](const auto& set) {
    double mass = 0;
    std::array<double, 3> momentum{};
    for (std::size_t a = 0; a < set.m.size(); ++a) {
      mass += set.m[a];
      for (int d = 0; d < s.dim; ++d) momentum[std::size_t(d)] += set.m[a] * set.v[d][a];
    }
    return json{{"mass", mass},
                {"momentum", std::vector<double>(momentum.begin(), momentum.begin() + s.dim)}};
  };
  json t;
  t["gas"] = set_totals(s);
  for (std::size_t j = 0; j < s.dust_phases.size(); ++j)
    t["dust" + std::to_string(j + 1)] = set_totals(s.dust_phases[j]);
  if (!s.eps.empty()) {
    json dust = json::array();
    for (const auto& eps : s.eps) {
      double m = 0;
      for (std::size_t a = 0; a < eps.size(); ++a) m += s.m[a] * eps[a];
      dust.push_back(m);
    }
    t["dust_mass"] = dust;  // per one-fluid species: sum of m eps_j
    if (f.header.contains("mdust_in")) t["header_mdust_in"] = f.header.at("mdust_in");
  }
  return t;
}

json check_file(const scenes::SceneInfo& scene, const std::map<std::string, std::string>& given,
                const std::string& path, const std::string& format) {
  readers::SnapshotFile file = readers::read_snapshot(path, format);
  // A time the exact solution cannot be evaluated at is the file's fault, said as such.
  if (!std::isfinite(file.snapshot.t) || file.snapshot.t < 0)
    throw std::runtime_error(
        fmt::format("{}: its time t = {} is not finite and >= 0", path, file.snapshot.t));
  if (file.snapshot.size() == 0 && file.snapshot.dust_phases.empty())
    throw std::runtime_error(fmt::format("{}: no particles to compare", path));
  std::map<std::string, std::string> params, sources, derived;
  double x_shift = 0.0;
  if (file.format == "multigrain" || file.format == "csv") {
    if (!file.scene.empty() && file.scene != scene.name)
      throw ParameterError(
          fmt::format("{} was written by scene '{}', not '{}'", path, file.scene, scene.name));
    // The file holds every value of its run, defaults too; a default taken as given would
    // clash with a parameter that excludes it (--sizes beside the default --smin) and turn a
    // scene's "was it given" choices, so only the values that differ from the default count.
    for (const auto& [k, v] : file.params)
      if (std::any_of(scene.params.begin(), scene.params.end(),
                      [&](const ParamSpec& s) { return s.name == k && s.default_value != v; }))
        params[k] = v;
  } else {
    params = phantom_params(scene.name, file, x_shift, derived);
  }
  for (auto& [k, v] : params) sources[k] = derived.contains(k) ? derived[k] : "file";
  // A value the file gives is the file's fault, not the command line's: named as such (exit 1).
  for (const auto& [k, v] : params) try {
      static_cast<void>(ParamValues::parse(scene.params, {{k, v}}));
    } catch (const ParameterError& e) {
      throw std::runtime_error(fmt::format("{}: the file's value of {} ('{}', {}) is refused: {}",
                                           path, k, v, sources[k], e.what()));
    }
  const auto has_param = [&](const std::string& name) {
    return std::any_of(scene.params.begin(), scene.params.end(),
                       [&](const ParamSpec& s) { return s.name == name; });
  };
  if (file.snapshot.t > 0 && has_param("tmax")) {
    params["tmax"] = fmt::format("{}", file.snapshot.t);
    sources["tmax"] = "file (time)";
  }
  // The settling column's relaxation only prepares a run's initial state, which check does not
  // run (a 3D column at the default resolution would be relaxed for nothing).
  if (has_param("relax")) {
    params["relax"] = "0";
    sources["relax"] = "check (no run)";
  }
  for (const auto& [k, v] : given) {
    params[k] = v;
    sources[k] = "given";
  }
  ParamValues values = ParamValues::parse(scene.params, params);
  solver::Snapshot snap = file.snapshot;
  std::map<std::string, double> frame_scales;
  if (scene.name == "settling" && file.format.starts_with("phantom")) {
    phantom_settling_frame(snap, file, values, frame_scales);
    // The column's width and midplane resolution from the dump: our scene's default 200 across
    // is a 1D count (4e7 particles in 3D, 80 GB, built only to be compared against), and its
    // particles set where the dust top parts a layer, which a column unlike the file's misplaces.
    if (values.integer("dim") == 3 && file.box_known) {
      const PhantomColumn column =
          phantom_column_geometry(snap, file, frame_scales, values.number("zmax"), path);
      for (const auto& [name, value] : column.params)
        if (!given.contains(name)) {
          params[name] = value;
          sources[name] = column.notes.at(name);
        }
      values = ParamValues::parse(scene.params, params);
    }
  }
  for (const auto& spec : scene.params)
    if (!sources.contains(spec.name)) sources[spec.name] = "default";
  const scenes::SceneSetup setup = scene.build(values);
  if (x_shift != 0.0) {
    // Into our frame; positions wrapped into [0, L).
    const double L = values.number("L");
    const auto shift = [&](std::vector<double>& x) {
      for (double& v : x) v = std::fmod(std::fmod(v + x_shift, L) + L, L);
    };
    shift(snap.x[0]);
    for (auto& ph : snap.dust_phases) shift(ph.x[0]);
  }
  if (snap.dim != setup.physics.dim && snap.dim != 3)
    throw ParameterError(fmt::format("{} is {}D; the problem was set up in {}D (--dim)", path,
                                     snap.dim, setup.physics.dim));
  if (snap.dust_phases.size() != setup.state.dust_phases.size())
    throw ParameterError(fmt::format(
        "{} holds {} two-fluid dust phase(s) but the problem has {} (--species, per-phase lists)",
        path, snap.dust_phases.size(), setup.state.dust_phases.size()));
  if (!setup.state.u.empty() && snap.u.empty())
    throw ParameterError(fmt::format(
        "{} holds no internal energy (an isothermal run?) but problem '{}' is adiabatic here", path,
        scene.name));
  if (snap.eps.size() != setup.state.eps.size())
    throw ParameterError(fmt::format("{} holds {} one-fluid dust species but the problem has {}",
                                     path, snap.eps.size(), setup.state.eps.size()));
  json j;
  j["file"] = path;
  j["format"] = file.format;
  j["t"] = snap.t;
  j["particles"] = file.counts;
  nlohmann::json p = json::object();
  for (const auto& [k, v] : values.as_text()) p[k] = v;
  j["params"] = p;
  j["param_sources"] = sources;
  j["frame"] = {
      {"x_shift", x_shift},
      {"note", x_shift != 0.0 ? "x + x_shift, wrapped into [0, L): the file's wave starts "
                                "at xmin, ours at 0"
                              : "as in the file"}};
  for (const auto& [k, v] : frame_scales) j["frame"][k] = v;
  if (!frame_scales.empty())
    j["frame"]["note"] = "Phantom's y (vertical) is our z, lengths in H, time in 1/Omega";
  j["notes"] = file.notes;
  json errors = json::object();
  const auto norms = setup.errors(snap);
  // An empty set or a non-finite norm is never agreement (0 points would print 0.0 errors).
  if (norms.empty())
    throw std::runtime_error(
        fmt::format("{}: nothing in it could be compared with '{}'", path, scene.name));
  for (const auto& [name, n] : norms) {
    if (n.count == 0)
      throw std::runtime_error(fmt::format(
          "{}: no particle could be compared in field {} (0 points: unknown particle types, or "
          "none inside the compared region)",
          path, name));
    if (!std::isfinite(n.L1) || !std::isfinite(n.L2) || !std::isfinite(n.Linf))
      throw std::runtime_error(fmt::format(
          "{}: the error of {} is not finite (L1 {}, Linf {}): a non-finite value in the file "
          "or its exact solution",
          path, name, n.L1, n.Linf));
    errors[name] = {{"L1", n.L1}, {"L2", n.L2}, {"Linf", n.Linf}, {"points", n.count}};
    if (n.offset != 0.0) errors[name]["offset"] = n.offset;  // reported, not silently removed
  }
  j["errors"] = errors;
  if (setup.extra_results)
    for (const auto& [name, list] : setup.extra_results(snap)) j[name] = list;
  j["totals"] = totals_json(file.snapshot, file);
  return j;
}

}  // namespace

nlohmann::json check_snapshot(const scenes::SceneInfo& scene,
                              const std::map<std::string, std::string>& given,
                              const std::string& path, const std::string& format) {
  ParamValues::parse(scene.params, given);
  return check_file(scene, given, path, format);
}

nlohmann::json check_snapshot(const std::string& problem,
                              const std::map<std::string, std::string>& given,
                              const std::string& path, const std::string& format) {
  return check_snapshot(scenes::find_scene(problem), given, path, format);
}

}  // namespace multigrain::check
