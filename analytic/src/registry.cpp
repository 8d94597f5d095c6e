// The list of analytic problems known to the command line.
#include <fmt/format.h>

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
