// Registry of analytic problems for the command line: name, parameters, and evaluation.
// Each problem is backed by a small class in this library; the registry only adapts parameters.
#pragma once

#include <functional>
#include <map>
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

/// Problem `name` at time t on the positions x, with `params` (by name without "--", as text as
/// on the command line; the rest default): the table `multigrain analytic` prints. Throws
/// ParameterError naming a bad, inconsistent or unread parameter or a bad t, and
/// std::runtime_error where a value is not finite (beyond double precision).
Table evaluate(const std::string& name, const std::map<std::string, std::string>& params, double t,
               const std::vector<double>& x);
/// The checks evaluate() makes, for a caller that evaluates itself: a time that is not finite
/// and >= 0 and a given parameter the problem did not read (ParameterError), and a non-finite
/// value in the table at time t.
void refuse_bad_time(double t);
void refuse_unread(const ProblemInfo& problem, const ParamValues& values);
void refuse_non_finite(const ProblemInfo& problem, const Table& table, double t);

// The drag-parameter convention shared by the problems and the scenes built on them.
/// Parameter specs for per-species drag: --K (list), --tau (list), --ts (one species only).
std::vector<ParamSpec> drag_param_specs(const std::string& default_K);

/// Drag coefficients K_j from whichever of --K, --tau (tau_j = rho_d,j / K_j) or --ts (the
/// one-species t_s of Laibe & Price 2011 eq. 7: t_s = rho_d rho_g / (K (rho_g + rho_d))) was
/// given; giving more than one is an error. rho_d holds the per-species dust densities.
std::vector<double> drag_coefficients(const ParamValues& values, double rho_g,
                                      const std::vector<double>& rho_d);

/// Column names for per-species quantities: "rho_d" for one species, "rho_d1".. for several
/// (the problems' columns; a scene comparing with them names its fields the same way).
std::string species_column(const std::string& base, std::size_t j, std::size_t n);

}  // namespace multigrain::analytic
