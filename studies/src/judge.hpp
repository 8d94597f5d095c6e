// Internal to the studies library: what the harness (harness.cpp) shares with the judge
// (judge.cpp) beyond the public judge() and bound_use() of studies.hpp.
#pragma once

#include <string>

#include "multigrain/studies/studies.hpp"

namespace multigrain::studies::detail {

/// The resolution of a run: N^(1/nu) along "n", else the numeric value of the axis parameter.
double resolution_of(const Study& study, const RunRecord& run);
/// A run's labels as "name=value, ...", for messages.
std::string labels_text(const RunRecord& run);
/// A check in words, for the JSON and the report.
std::string describe(const Check& c);

}  // namespace multigrain::studies::detail
