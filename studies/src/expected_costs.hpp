// Internal to the studies library: what each run of a study is expected to cost, for the
// progress line's estimate and the cost printed before a set starts (harness.cpp).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace multigrain::studies::detail {

/// The wall seconds each run (named "study labels", as the progress line names it) is expected
/// to take: its last measurement in the cache's .expected-costs.json (written by any build: a run
/// that a new build must redo still costs about what it did), else the committed baseline
/// (studies/expected_costs.json, measured on one 2-core machine), else unknown. An
/// estimate only: an unreadable .expected-costs.json is taken as empty and rewritten.
class ExpectedCosts {
 public:
  explicit ExpectedCosts(const std::filesystem::path& cache);
  [[nodiscard]] std::optional<double> of(const std::string& run) const;
  /// A finished run's wall seconds, kept by save().
  void record(const std::string& run, double seconds);
  /// Writes .expected-costs.json atomically into the cache (nothing without one).
  void save() const;
  /// Where the baseline was measured (its "measured" text).
  [[nodiscard]] static std::string baseline_source();

 private:
  std::filesystem::path file_;
  std::map<std::string, double> measured_;
};

}  // namespace multigrain::studies::detail
