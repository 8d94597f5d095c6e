// Scenes: named initial conditions with built-in defaults. A scene declares the physics it
// needs, places particles, and knows how to compare a snapshot with its exact solution. The one
// layer that joins the SPH library (multigrain::solver) and the exact solutions
// (multigrain::analytic).
#pragma once

#include <array>
#include <cmath>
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
  /// The constant removed from the simulated field before comparing (a linear wave's SPH
  /// lattice density bias), 0 where none is.
  double offset = 0.0;
  /// The offset an independent lattice sum predicts, and |offset - expected| relative to the
  /// exact background; NaN where no prediction is made.
  double expected_offset = NAN, offset_error = NAN;
};

/// Particle averages of |simulated - exact| (L1), its root mean square (L2) and maximum.
Norms error_norms(const std::vector<double>& simulated, const std::vector<double>& exact);

/// One field of a snapshot beside its exact solution at the same particles: the coordinate the
/// scene compares along (its `SceneSetup::coordinate`), the simulated and the exact values, and
/// the constant already removed from `simulated` (see Norms::offset).
struct FieldComparison {
  std::vector<double> coordinate, simulated, exact;
  double offset = 0.0;
  double expected_offset = NAN, offset_error = NAN;  // see Norms
};
using Comparisons = std::map<std::string, FieldComparison>;

/// The norms of every compared field.
std::map<std::string, Norms> error_norms(const Comparisons& comparisons);
/// A comparison of a field whose background differs from the exact one by a factor (the SPH
/// density of a lattice is biased by ~0.2 % of its background, far above a linear wave's
/// amplitude): the perturbation about the particle mean, relative to that mean, is compared
/// with the exact one relative to its mean, and the difference of the means is kept as
/// `offset`. For a uniform lattice the mean is its unperturbed SPH density to O(amplitude^2).
/// `expected_bias`, when given, is the lattice's relative SPH density bias from an independent
/// computation (lattice_density_bias): the removed offset is then checked against it.
FieldComparison compare_unbiased(std::vector<double> coordinate, std::vector<double> simulated,
                                 std::vector<double> exact, double expected_bias = NAN);

/// The relative SPH density bias b = <rho_SPH> / rho_nominal - 1 of an equal-mass particle
/// lattice filling a periodic box, by brute force: every particle and periodic image summed
/// with the kernel written out on its own (Monaghan 1992, ARA&A 30, 543, eq. 2.6 for M4; Morris
/// 1996, PhD thesis, for M6; normalisations as tabulated by Price 2012, JCP 231, 759, eq. 7), h
/// iterated to h = hfact (m/rho)^(1/dim) to round-off, averaged over a sample of particles. It
/// shares no code with the solver's kernels or neighbour search, so a kernel off in its
/// normalisation shows as a disagreement. NaN for kernels it does not write out (Wendland).
double lattice_density_bias(solver::KernelKind kernel, int dim, double hfact,
                            const std::array<std::vector<double>, 3>& x,
                            const std::array<double, 3>& lo, const std::array<double, 3>& hi);

struct SceneSetup {
  Physics physics;
  InitialState state;
  double tmax = 1.0;
  /// What `compare` runs along: "x", "z" (a column) or "r" (a radial profile).
  std::string coordinate = "x";
  /// Every compared field of a snapshot beside its exact solution, keyed by the analytic
  /// problem's column names (the data behind the report's profile figures).
  std::function<Comparisons(const Snapshot&)> compare;
  /// Error norms against the exact solution: the norms of `compare`.
  std::function<std::map<std::string, Norms>(const Snapshot&)> errors;
  /// Further per-species results beside the norms (e.g. settling fronts), as named lists; may
  /// be empty.
  std::function<std::map<std::string, std::vector<double>>(const Snapshot&)> extra_results;
  /// > 0: the run's JSON also gives the errors and extra results at every multiple of this time
  /// up to tmax ("outputs"; the run's steps land on them).
  double output_every = 0.0;
  /// Where the set-up leaves the validity of its model (printed by `run`, kept in its JSON).
  std::vector<std::string> warnings;
  /// Sets `compare` and the `errors` derived from it.
  void set_compare(std::function<Comparisons(const Snapshot&)> comparison);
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
