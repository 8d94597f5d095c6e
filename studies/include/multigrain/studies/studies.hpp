// Verification studies: a scene x parameter sweep compared with its exact solution, with the
// accuracy it promises stated as checks (error bounds, convergence orders, conservation,
// invariance), run by `multigrain verify` and rendered by `multigrain report`. Studies are data,
// in one registry (registry.cpp); this header is the harness that runs and judges them.
#pragma once

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "multigrain/scenes/scenes.hpp"

namespace multigrain::studies {

/// One value of a swept axis: a label and the parameters it sets (usually one, e.g. n = 64; a
/// bundle where parameters change together, e.g. species = 10 with rhod = 0.1).
struct Variant {
  std::string label;
  std::map<std::string, std::string> params;
};

/// A swept axis; a study's runs are the product of its axes.
struct Axis {
  std::string name;
  std::vector<Variant> values;
};
/// An axis that sets one parameter to each value in turn.
Axis axis(const std::string& param, const std::vector<std::string>& values);

enum class CheckKind {
  kBound,           // error <= value (on the finest run of each group)
  kAtLeast,         // error >= value: a known defect is reproduced (finest run of each group)
  kOrder,           // fitted order along the resolution axis within value +- max(tolerance,
                    // 2 sigma), per group; one_sided: only the lower edge
  kConservation,    // conservation drift <= value on every run
  kSameAcrossRuns,  // the error norm of `field` agrees across the runs of each group to `value`
                    // relative; with no field: the final states (every particle array, by its
                    // digest), errors and conservation identical, bit for bit
  kListBound,       // max |entry| of the run summary's list `field` (e.g. front_rel_error) over
                    // `items` (1-based; all if empty) <= value, on the finest run of each group
  kSameFields,      // the simulated field `field`, particle by particle, agrees across the runs
                    // of each group: max |a_i - b_i| / max |a| <= value
  kListAtLeast,     // min |entry| of the run summary's list `field` over `items` >= value: a
                    // known defect reproduced (finest run of each group)
  kFronts,          // every resolved settling front at every output and the end: |front_rel_error|
                    // <= value once it has fallen >= fallen_spacings local spacings, else
                    // |front_error_spacings| <= tolerance (the finest run of each group)
  kOffset,          // the constant removed from `field` (a lattice's SPH density bias) agrees
                    // with an independent brute-force lattice sum: |offset - expected| /
                    // background <= value, on every run
  kSane,            // every run of the group finished with every error norm finite and, for
                    // one-fluid dust, every eps_j >= 0 and their sum < 1 (a stress cell); the
                    // measurement is the number of runs that do not
};

struct Check {
  CheckKind kind = CheckKind::kBound;
  /// An error field (a column name of the scene's analytic problem), or for kConservation one
  /// of mass, momentum, energy, dust_mass (the largest over species).
  std::string field{};
  std::string norm = "L1";  // L1, L2 or Linf
  double value = 0.0;
  double tolerance = 0.0;  // kOrder: accepted shortfall below `value`
  /// Only runs whose variants carry these labels, by axis name (e.g. {"reconstruct", "mc"}).
  std::map<std::string, std::string> where{};
  /// Why this is the expectation (e.g. "second order: smooth flow, cubic kernel").
  std::string reason{};
  /// kListBound: the entries judged (1-based), all if empty.
  std::vector<int> items{};
  /// kOrder: only the lower edge is judged, for the reason given in `reason` (e.g. a lattice
  /// that superconverges); otherwise the order must lie in the band on both sides.
  bool one_sided = false;
  /// kOrder: runs coarser than this resolution are left out of the fit (a pre-asymptotic start
  /// the reason names); 0: every run.
  double fit_from = 0.0;
  /// List checks: judged at every output of the run ("outputs") as well as at its end.
  bool every_output = false;
  /// kFronts: the fall, in local particle spacings, from which a front is judged as a fraction
  /// of its fall rather than in spacings.
  double fallen_spacings = 15.0;
  /// Why the bound may sit within 10 % of the measured value. A check that passes with less
  /// margin than that and gives no such reason fails: a bound is set from an error model, not at
  /// the last measurement.
  std::string tight_reason{};
  /// A known failure, and where it is being worked on: the check is run and shown as measured,
  /// and the study passes only while it still FAILS (strict: a known failure that starts to
  /// pass is reported, so that the mark is removed and the bound becomes a promise).
  std::string known_failure{};
};

/// How close a check's measurement is to its bound: measured / bound for upper bounds, bound /
/// measured for lower ones, |order - expected| / half-width for orders; NaN where it means
/// nothing (bit-for-bit identity).
double bound_use(const Check& check, double measured, double uncertainty);

/// Least squares of log(error) against log(resolution): the order is minus the slope, with the
/// slope's standard error (0 with fewer than three points). Positive, finite values expected.
std::pair<double, double> fit_order(const std::vector<double>& resolution,
                                    const std::vector<double>& error);

/// A number another code reached on the same problem, in our norm of `field`; `where` names the
/// run it stands beside by its axis labels (e.g. {"n", "16"}; empty: the study's last run).
struct PeerReference {
  std::string code{}, field{}, norm{};
  double value = 0.0;
  std::string source{};
  std::map<std::string, std::string> where = {};
};

struct Study {
  std::string name{};
  std::string scene{};
  std::string summary{};
  std::string set = "quick";                  // quick (CI) or full
  std::map<std::string, std::string> params{};  // fixed for every run
  std::vector<Axis> axes{};
  /// The axis along which orders are fitted and "finest" is taken ("" when there is none). For
  /// "n" the resolution is N^(1/nu), N the particle count; otherwise the axis value itself.
  std::string resolution = "n";
  /// nu of N^(1/nu): 0 = the run's dimension; 1 for a slab whose cross-section is fixed.
  int resolved_dims = 0;
  std::vector<Check> checks{};
  /// Fields drawn against their exact solution (the finest run of each group).
  std::vector<std::string> profile_fields{};
  /// The resolution axis is a step size (e.g. the Courant factor): resolution is its inverse.
  bool resolution_inverted = false;
  /// The profile figure's runs, by axis label (e.g. {"n", "100"}); empty: the finest of each group.
  std::map<std::string, std::string> profile_where{};
  /// Published or measured numbers of other codes for this study's runs, in the same norm.
  std::vector<PeerReference> peers{};
  /// Its wall times are its result (a work-precision study): its runs go after every other,
  /// one at a time on one thread, so that nothing else runs beside them, and none is taken from
  /// the cache (their times would come from another batch).
  bool timed = false;
};

/// Every study, quick and full.
const std::vector<Study>& registry();

struct CheckResult {
  const Check* check = nullptr;
  std::string group;  // the labels of the run group it judged ("" for the whole study)
  bool passed = false;
  double measured = 0.0;
  double uncertainty = 0.0;  // kOrder: standard error of the fitted slope (0 if < 3 points)
  std::string detail;
  /// bound_use(): measured / bound (or its kind's equivalent); NaN where it means nothing.
  double use = NAN;
  /// The verdict of the check itself, before a known failure is taken into account.
  bool met = false;
};

struct RunRecord {
  std::map<std::string, std::string> labels;  // axis name -> variant label
  std::map<std::string, std::string> params;  // every parameter given to the scene
  nlohmann::json summary;  // `multigrain run`'s JSON summary, or {"failed": message}
  bool from_cache = false;
  [[nodiscard]] bool failed() const { return summary.contains("failed"); }
};

struct StudyResult {
  const Study* study = nullptr;
  std::vector<RunRecord> runs;
  std::vector<CheckResult> checks;
  bool passed = false;
  double wall_seconds = 0.0;  // sum over its runs
};

struct VerifyOptions {
  std::string set = "quick";  // quick: the quick studies; full: every study
  std::string only;           // ECMAScript regex on study names ("" = all)
  int jobs = 0;               // concurrent runs (0: one per core)
  /// A directory of finished runs: a run found there (same scene, parameters and binary) is
  /// not redone, so an interrupted verify or report resumes. Empty: no cache.
  std::filesystem::path cache;
  bool profiles = false;  // keep the compared fields of the finest runs (for figures)
  /// Called once per finished run (from the calling thread) with a progress line.
  std::function<void(const std::string& line)> progress;
};

/// The studies a set and filter select; throws ParameterError for an unknown set or a bad regex,
/// and for a filter that selects nothing.
std::vector<const Study*> select(const std::string& set, const std::string& only);

std::vector<StudyResult> verify(const VerifyOptions& options);

/// The verdicts of a study's checks on finished runs (what verify() does once its runs are in).
std::vector<CheckResult> judge(const Study& study, const std::vector<RunRecord>& runs);

/// Every number behind every verdict.
nlohmann::json to_json(const std::vector<StudyResult>& results, const VerifyOptions& options);

/// The error norms of a snapshot against the scene's exact solution, as run_summary's "errors".
nlohmann::json errors_json(const scenes::SceneSetup& setup, const solver::Snapshot& snap);
/// One entry of a run's "outputs" (SceneSetup::output_every): time, step, errors and the
/// scene's extra results at that snapshot.
nlohmann::json output_summary(const scenes::SceneSetup& setup, const solver::Snapshot& snap);

/// The JSON summary of a run (design.md's keys), shared by `multigrain run` and the studies.
nlohmann::json run_summary(const std::string& scene, const ParamValues& values,
                           const scenes::SceneSetup& setup, const solver::RunResult& r);

/// The compared fields of a snapshot, sorted by coordinate and thinned to at most max_points.
nlohmann::json profile_json(const scenes::SceneSetup& setup, const solver::Snapshot& snap,
                            const std::vector<std::string>& fields, std::size_t max_points);

/// The command that reproduces a run.
std::string run_command(const std::string& scene, const std::map<std::string, std::string>& params);

}  // namespace multigrain::studies
