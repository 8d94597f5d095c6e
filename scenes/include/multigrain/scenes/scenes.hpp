// Scenes: named initial conditions with built-in defaults. A scene declares the physics it
// needs, places particles, and knows how to compare a snapshot with its exact solution. The one
// layer that joins the SPH library (multigrain::solver) and the exact solutions
// (multigrain::analytic).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "multigrain/common/params.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/run.hpp"

namespace multigrain::scenes {

using solver::InitialState;
using solver::Physics;
using solver::Snapshot;

struct Norms {
  double L1 = 0.0, L2 = 0.0, Linf = 0.0;
  std::size_t count = 0;
};

/// Particle averages of |simulated - exact| (L1), its root mean square (L2) and maximum.
Norms error_norms(const std::vector<double>& simulated, const std::vector<double>& exact);

struct SceneSetup {
  Physics physics;
  InitialState state;
  double tmax = 1.0;
  /// Error norms against the exact solution, keyed by the analytic problem's column names.
  std::function<std::map<std::string, Norms>(const Snapshot&)> errors;
};

struct SceneInfo {
  std::string name;
  std::string summary;
  std::vector<ParamSpec> params;
  std::function<SceneSetup(const ParamValues&)> build;
};

const std::vector<SceneInfo>& scenes();
const SceneInfo& find_scene(const std::string& name);

/// Builds a scene from parameter text (defaults for anything not given).
SceneSetup build_scene(const std::string& name, const std::map<std::string, std::string>& params);

}  // namespace multigrain::scenes
