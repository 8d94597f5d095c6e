// The list of analytic problems known to the command line.
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "problems.hpp"

namespace multigrain::analytic {

const std::vector<ProblemInfo>& problems() {
  static const std::vector<ProblemInfo> all = {
      dustywave_problem(),
      dustybox_problem(),
      soundwave_problem(),
      diffusion_problem(),
      dustyshock_problem(),
      sod_problem(),
      dustyshock_drag_problem(),
      settling_front_problem(),
      settling_problem(),
  };
  return all;
}

const ProblemInfo& find_problem(const std::string& name) {
  return find_by_name(problems(), name, "problem");
}

// A given option that the problem never read does not apply to it (--rhod of a one-species
// problem given --tau, say): refused, as `run` refuses them, before any row is written.
void refuse_unread(const ProblemInfo& problem, const ParamValues& values) {
  const auto unread = values.given_but_unread();
  if (unread.empty()) return;
  std::string names;
  for (const auto& name : unread) names += (names.empty() ? "--" : ", --") + name;
  throw ParameterError(
      fmt::format("parameter {}: given, but problem {} does not use it with "
                  "the other options given; leave it out",
                  names, problem.name));
}

// The last guard: a value that overflowed (dustyshock at --dtg 1e300 had printed inf) is an
// error naming the column, the position and the time, never a row of the CSV.
void refuse_non_finite(const ProblemInfo& problem, const Table& tab, double t) {
  for (std::size_t c = 0; c < tab.columns.size(); ++c)
    for (std::size_t i = 0; i < tab.rows(); ++i)
      if (!std::isfinite(tab.columns[c][i]))
        throw std::runtime_error(fmt::format(
            "analytic {}: {} = {} at x = {}, t = {}: the parameters are beyond the range where "
            "the solution can be evaluated in double precision",
            problem.name, tab.names[c], tab.columns[c][i], tab.columns[0][i], t));
}

void refuse_bad_time(double t) {
  if (!(t >= 0) || !std::isfinite(t))
    throw ParameterError(fmt::format("parameter --t: {} must be finite and >= 0", t));
}

Table evaluate(const std::string& name, const std::map<std::string, std::string>& params, double t,
               const std::vector<double>& x) {
  const ProblemInfo& problem = find_problem(name);
  const ParamValues values = ParamValues::parse(problem.params, params);
  refuse_bad_time(t);
  Table table = problem.evaluate(values, t, x);
  refuse_unread(problem, values);
  refuse_non_finite(problem, table, t);
  return table;
}

std::vector<ParamSpec> drag_param_specs(const std::string& default_K) {
  return {
      list(non_negative("K", default_K, "density/time",
                        "drag coefficient per species (0 = no coupling)")),
      list(positive("tau", "", "time",
                    "stopping time per species, tau_j = rho_d,j/K_j (instead of --K)")),
      positive("ts", "", "time",
               "one-species stopping time t_s = rho_d rho_g/(K (rho_g+rho_d)) (instead of --K)"),
  };
}

std::vector<double> drag_coefficients(const ParamValues& values, double rho_g,
                                      const std::vector<double>& rho_d) {
  const int given = int(values.was_given("K")) + int(values.was_given("tau")) +
                    int(values.was_given("ts"));
  if (given > 1)
    throw ParameterError("give only one of --K, --tau and --ts (they all set the drag)");
  const std::size_t n = rho_d.size();
  std::vector<double> K(n);
  if (values.was_given("ts")) {
    if (n != 1)
      throw ParameterError(fmt::format(
          "parameter --ts is the one-species stopping time; with {} species use --tau or --K", n));
    const double ts = values.number("ts");
    K[0] = rho_d[0] * rho_g / (ts * (rho_g + rho_d[0]));
  } else if (values.was_given("tau")) {
    const auto tau = species_list(values, "tau", n);
    for (std::size_t j = 0; j < n; ++j) K[j] = rho_d[j] / tau[j];
  } else {
    K = species_list(values, "K", n);
  }
  return K;
}

std::string species_column(const std::string& base, std::size_t j, std::size_t n) {
  return n == 1 ? base : fmt::format("{}{}", base, j + 1);
}

}  // namespace multigrain::analytic
