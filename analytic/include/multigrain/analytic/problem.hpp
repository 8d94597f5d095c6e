// Registry of analytic problems for the command line: name, parameters, and evaluation.
// Each problem is backed by a small class in this library; the registry only adapts parameters.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "multigrain/common/params.hpp"
#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

struct ProblemInfo {
  std::string name;
  std::string summary;  // one line for `multigrain list`
  std::vector<ParamSpec> params;
  std::string default_t;  // used when --t is not given
  std::string default_x;  // used when --x is not given
  /// Builds the solution from validated parameters and evaluates it at time t on points x.
  /// Throws ParameterError for inconsistent parameter combinations.
  std::function<Table(const ParamValues&, double t, const std::vector<double>& x)> evaluate;
};

/// All problems, in the order `multigrain list` shows them.
const std::vector<ProblemInfo>& problems();
/// The problem called `name`; throws ParameterError (listing the known names) otherwise.
const ProblemInfo& find_problem(const std::string& name);

}  // namespace multigrain::analytic
