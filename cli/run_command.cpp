// `multigrain run <scene>`: runs a scene and prints (or writes) the JSON summary of design.md;
// `--out FILE.h5` writes the final snapshot (atomically).
#include <fmt/format.h>

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/scenes/scenes.hpp"

namespace multigrain::cli {
namespace {

struct RunCliOptions {
  std::map<std::string, std::string> params;
  std::string out, json;
};

nlohmann::json summary(const std::string& scene, const ParamValues& values,
                       const scenes::SceneSetup& setup, const solver::RunResult& r) {
  nlohmann::json j;
  j["scene"] = scene;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : values.as_text()) params[k] = v;
  j["params"] = params;
  j["dim"] = setup.physics.dim;
  j["kernel"] = solver::kernel_name(setup.physics.kernel);
  j["particles"] = r.final.size();
  j["steps"] = r.steps;
  j["t_end"] = r.final.t;
  j["wall_seconds"] = r.wall_seconds;
  j["pass_seconds"] = r.pass_seconds;
  j["neighbour_pairs"] = r.neighbour_pairs;
  j["neighbour_builds"] = r.neighbour_builds;
  j["seconds_per_particle_step"] =
      r.steps > 0 ? r.wall_seconds / (double(r.steps) * double(r.final.size())) : 0.0;
  j["dt_min"] = r.dt_min;
  j["dt_max"] = r.dt_max;
  nlohmann::json errors = nlohmann::json::object();
  if (setup.errors)
    for (const auto& [name, n] : setup.errors(r.final)) {
      if (n.count == 0)  // no particle in the measured region: no error, not a zero error
        errors[name] = {{"L1", nullptr}, {"L2", nullptr}, {"Linf", nullptr}, {"points", 0}};
      else
        errors[name] = {{"L1", n.L1}, {"L2", n.L2}, {"Linf", n.Linf}, {"points", n.count}};
    }
  j["errors"] = errors;
  const auto& a = r.totals_initial;
  const auto& b = r.totals_final;
  double dp = 0.0;
  for (int d = 0; d < 3; ++d) dp = std::max(dp, std::abs(b.momentum[d] - a.momentum[d]));
  const double pscale = a.momentum_scale > 0 ? a.momentum_scale : 1.0;
  nlohmann::json cons;
  cons["mass"] = std::abs(b.mass - a.mass) / a.mass;
  cons["momentum"] = dp / pscale;  // relative to sum m|v| at t = 0
  if (setup.physics.adiabatic())
    cons["energy"] = std::abs(b.energy - a.energy) / std::abs(a.energy);
  else
    cons["energy"] = nullptr;  // isothermal gas: total energy is not conserved
  cons["dust_mass"] = nlohmann::json::array();
  for (std::size_t s = 0; s < a.dust_mass.size(); ++s)  // relative drift per species
    cons["dust_mass"].push_back(a.dust_mass[s] > 0
                                    ? std::abs(b.dust_mass[s] - a.dust_mass[s]) / a.dust_mass[s]
                                    : std::abs(b.dust_mass[s] - a.dust_mass[s]));
  j["conservation"] = cons;
  return j;
}

/// An output path must be writable before any work is done: its directory exists and is a
/// writable directory, and the path itself is not a directory.
void check_output_path(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw ParameterError(
        fmt::format("parameter --{}: '{}' is a directory, not a file", option, path));
  if (!fs::is_directory(dir, ec))
    throw ParameterError(
        fmt::format("parameter --{}: directory '{}' does not exist", option, dir.string()));
  if (::access(dir.c_str(), W_OK) != 0)
    throw ParameterError(
        fmt::format("parameter --{}: directory '{}' is not writable", option, dir.string()));
}

void run_scene(const scenes::SceneInfo& scene, const CLI::App& sub, const RunCliOptions& opts) {
  check_output_path("out", opts.out);
  check_output_path("json", opts.json);
  const ParamValues values = ParamValues::parse(scene.params, given_text(sub, opts.params));
  const scenes::SceneSetup setup = scene.build(values);
  solver::RunOptions ro;
  ro.tmax = setup.tmax;
  const auto result = solver::run(setup.physics, setup.state, ro);
  if (!opts.out.empty()) {
    solver::SnapshotMetadata meta;
    meta.scene = scene.name;
    meta.params = values.as_text();
    meta.code_version = "0.1.0";
    solver::write_hdf5(opts.out, result.final, meta);
  }
  const std::string text = summary(scene.name, values, setup, result).dump(2) + "\n";
  if (opts.json.empty())
    std::cout << text;
  else
    write_text_atomically(opts.json, text);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "run an SPH scene and print its JSON summary");
  cmd->require_subcommand(1);
  for (const auto& scene : scenes::scenes()) {
    auto* sub = cmd->add_subcommand(scene.name, scene.summary);
    auto opts = std::make_shared<RunCliOptions>();
    add_param_options(*sub, scene.params, opts->params);
    sub->add_option("--out", opts->out, "write the final snapshot to this HDF5 file");
    sub->add_option("--json", opts->json, "write the JSON summary to this file instead of stdout");
    sub->callback([&scene, sub, opts] { run_scene(scene, *sub, *opts); });
  }
}

}  // namespace multigrain::cli
