// `multigrain check <problem> FILE...`: another code's snapshot (Phantom's native or HDF5
// dumps) or our own, against the same exact solution and in the same norms as `run`
// (multigrain::check does the work); this file is its command line and its output.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "multigrain/check/check.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/scenes/scenes.hpp"

namespace multigrain::cli {
namespace {

using nlohmann::json;

struct CheckCliOptions {
  std::map<std::string, std::string> params;
  std::vector<std::string> files;
  std::string format = "auto", json;
};

void check_command(const scenes::SceneInfo& scene, const CLI::App& sub, const CheckCliOptions& o) {
  const auto given = given_text(sub, o.params);
  ParamValues::parse(scene.params, given);  // bad parameters before reading any file
  check_output_path("json", o.json);
  for (const auto& file : o.files) check_distinct_paths({{"json", o.json}, {"files", file}});
  json out;
  out["problem"] = scene.name;
  out["snapshots"] = json::array();
  for (const auto& file : o.files)
    out["snapshots"].push_back(check::check_snapshot(scene, given, file, o.format));
  const std::string text = json_text(out, 2);
  if (o.json.empty())
    std::cout << text;
  else
    write_text_atomically(o.json, text);
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check",
      "compare snapshots of any code (Phantom native or HDF5, multigrain) with an exact "
      "solution, in the norms of run");
  cmd->require_subcommand(1);
  for (const auto& scene : scenes::scenes()) {
    auto* sub = cmd->add_subcommand(scene.name, scene.summary);
    auto opts = std::make_shared<CheckCliOptions>();
    add_param_options(*sub, scene.params, opts->params);
    sub->add_option("files", opts->files, "snapshot files")->required();
    sub->add_option("--format", opts->format,
                    "auto (by content; .csv by name), phantom, phantom-h5, multigrain or csv")
        ->capture_default_str();
    sub->add_option("--json", opts->json, "write the JSON here instead of stdout");
    sub->callback([&scene, sub, opts] { check_command(scene, *sub, *opts); });
  }
}

}  // namespace multigrain::cli
