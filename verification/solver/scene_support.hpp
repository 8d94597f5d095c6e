// Running a scene by name in a test: its final state and error norms against its exact solution.
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "multigrain/scenes/scenes.hpp"

namespace multigrain::test_support {

struct Outcome {
  solver::RunResult run;
  std::map<std::string, scenes::Norms> errors;
  /// The scene's extra results of the final state (e.g. settling's fronts), when asked for.
  std::map<std::string, std::vector<double>> extra;
};

/// extra_results: also evaluate the scene's extra results (settling's reference and fronts cost
/// a PDE solve, so only the tests that read them ask).
inline Outcome run_scene(const std::string& scene, const std::map<std::string, std::string>& params,
                         bool extra_results = false) {
  const scenes::SceneSetup setup = scenes::build_scene(scene, params);
  solver::RunOptions opt;
  opt.tmax = setup.tmax;
  Outcome o;
  o.run = solver::run(setup.physics, setup.state, opt);
  o.errors = setup.errors(o.run.final);
  if (extra_results && setup.extra_results) o.extra = setup.extra_results(o.run.final);
  return o;
}

/// The largest of one norm over every field of an error table, e.g. worst(errors, &Norms::Linf).
inline double worst(const std::map<std::string, scenes::Norms>& errors,
                    double scenes::Norms::*norm) {
  double largest = 0.0;
  for (const auto& [name, n] : errors) largest = std::max(largest, n.*norm);
  return largest;
}

}  // namespace multigrain::test_support
