// Internal: one factory per analytic problem (each defined next to its solution class) and
// parameter helpers shared between problems.
#pragma once

#include <vector>

#include "multigrain/analytic/problem.hpp"

namespace multigrain::analytic {

ProblemInfo dustywave_problem();
ProblemInfo dustybox_problem();
ProblemInfo soundwave_problem();
ProblemInfo diffusion_problem();
ProblemInfo dustyshock_problem();
ProblemInfo sod_problem();
ProblemInfo dustyshock_drag_problem();
ProblemInfo settling_front_problem();
ProblemInfo settling_problem();

/// Parameter specs for per-species drag: --K (list), --tau (list), --ts (one species only).
std::vector<ParamSpec> drag_param_specs(const std::string& default_K);

/// Drag coefficients K_j from whichever of --K, --tau (tau_j = rho_d,j / K_j) or --ts (the
/// one-species t_s of Laibe & Price 2011 eq. 7: t_s = rho_d rho_g / (K (rho_g + rho_d))) was
/// given; giving more than one is an error. rho_d holds the per-species dust densities.
std::vector<double> drag_coefficients(const ParamValues& values, double rho_g,
                                      const std::vector<double>& rho_d);

/// Column names for per-species quantities: "rho_d" for one species, "rho_d1".. for several.
std::string species_column(const std::string& base, std::size_t j, std::size_t n);

}  // namespace multigrain::analytic
