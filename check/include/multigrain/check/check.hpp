// A snapshot of any code checked against an exact solution in the norms of `multigrain run`:
// the same result, key for key, as one entry of `multigrain check`'s "snapshots" in its JSON
// (file, format, t, particles, params, param_sources, frame, notes, errors, totals, and the
// scene's extra results).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "multigrain/scenes/scenes.hpp"

namespace multigrain::check {

/// Checks the snapshot at `path` (format: auto, phantom, phantom-h5, multigrain or csv) against
/// problem `problem` with the parameters `given` (as on the command line, without "--"); the
/// rest come from the file where it carries them, else the defaults. Throws ParameterError for
/// a bad parameter, std::runtime_error for a file that cannot be read or compared (never an
/// empty comparison passed as agreement).
nlohmann::json check_snapshot(const std::string& problem,
                              const std::map<std::string, std::string>& given,
                              const std::string& path, const std::string& format = "auto");
/// The same for a scene already looked up.
nlohmann::json check_snapshot(const scenes::SceneInfo& scene,
                              const std::map<std::string, std::string>& given,
                              const std::string& path, const std::string& format = "auto");

}  // namespace multigrain::check
