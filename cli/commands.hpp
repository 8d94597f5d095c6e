// The `multigrain` subcommands; each registers itself on the CLI11 app and runs when selected.
#pragma once

#include <filesystem>

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "multigrain/common/params.hpp"

namespace multigrain::cli {

/// Adds one `--name` text option per parameter spec to `app`, storing raw text in `storage`.
/// After parsing, `given_text(app, storage)` returns only the options the user gave.
void add_param_options(CLI::App& app, const std::vector<ParamSpec>& specs,
                       std::map<std::string, std::string>& storage);
std::map<std::string, std::string> given_text(const CLI::App& app,
                                              const std::map<std::string, std::string>& storage);

/// An output path must be writable before any work is done: its directory exists and is a
/// writable directory, and the path itself is not a directory (ParameterError naming --option).
void check_output_path(const std::string& option, const std::string& path);
/// No two of the named paths (option, path; empty: not given) are one file, unless the pair of
/// options is in `may_share` (ParameterError naming both options).
void check_distinct_paths(const std::vector<std::pair<std::string, std::string>>& paths,
                          const std::vector<std::pair<std::string, std::string>>& may_share = {});

/// JSON text for a file or stdout. Strings from outside (a path, a Phantom header's fileident)
/// may hold bytes that are not UTF-8, which JSON cannot carry: each is written as U+FFFD, where
/// nlohmann's default would throw after the run.
inline std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

/// An installed tree's data (PREFIX/share/multigrain, found from the binary's own path, so that
/// the install is relocatable); empty when the binary runs from its build tree.
std::filesystem::path installed_share_dir();

void add_analytic_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_list_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_run_command(CLI::App& app);

}  // namespace multigrain::cli
