// The parameters scenes share: numerics, dust numerics and variables, per-phase lists, and
// the refusal of another method's parameters.
#include "scene_support.hpp"

#include "multigrain/solver/dust_variables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace multigrain::scenes {

using namespace multigrain::solver;

namespace detail {

/// Parameters every scene shares (numerics, not physics).
std::vector<ParamSpec> numerics_params(const std::string& default_alpha,
                                       const std::string& default_beta) {
  return {
      choice("kernel", "cubic", {"cubic", "quintic", "wendland-c2", "wendland-c4"},
             "smoothing kernel"),
      number("hfact", "0", "", "h = hfact (m/rho)^(1/dim); 0 = kernel default (1.2 cubic)", 0.0,
             3.0),
      number("alpha", default_alpha, "", "artificial viscosity alpha (0 = off)", 0.0, 10.0),
      number("beta", default_beta, "", "artificial viscosity beta", 0.0, 20.0),
      number("htol", "1e-4", "", "relative tolerance of the h-rho iteration", 1e-14, 0.1, false,
             true),
      number("ccour", "0.3", "", "Courant factor", 0.0, 1.0, true, false),
      number("cforce", "0.25", "", "force time-step factor", 0.0, 1.0, true, false),
      number("cdust", "0.5", "",
             "dust-diffusion time step, as a fraction of the integrator's stability limit (<= 1 "
             "is stable)",
             0.0, 1.0, true, false),
      number("dust-mass-tol", "1e-3", "",
             "one-fluid dust: stop when a species' dust mass drifts by more than this (relative)",
             0.0, 1.0, true, false),
      number("skin", "0.1", "", "neighbour-list skin, relative to the kernel support", 0.0, 1.0,
             true, false),
      number("core-skin", "0.01", "", "inner (core) skin of the neighbour list, at most --skin",
             0.0, 1.0),
      integer("threads", "0", "OpenMP threads (0 = default)", 0, 1024),
  };
}

void apply_numerics(const ParamValues& v, Physics& phys) {
  phys.kernel = kernel_from_name(v.choice("kernel"));
  phys.hfact = v.number("hfact");
  if (phys.hfact != 0.0 && phys.hfact < 0.8)
    throw ParameterError("parameter --hfact must be 0 (default) or in [0.8, 3]");
  const double alpha = v.number("alpha"), beta = v.number("beta");
  if (alpha > 0 || beta > 0)
    phys.viscosity = Viscosity{alpha, beta};
  else
    phys.viscosity.reset();
  phys.h_tolerance = v.number("htol");
  phys.courant = v.number("ccour");
  phys.force_factor = v.number("cforce");
  phys.neighbour_skin = v.number("skin");
  phys.neighbour_core_skin = v.number("core-skin");
  phys.threads = int(v.integer("threads"));
}

void apply_dust_numerics(const ParamValues& v, Physics& phys) {
  if (const auto* two = std::get_if<TwoFluid>(&phys.dust);
      two && two->integration == DragIntegration::kExplicit && v.has("cdrag"))
    phys.drag_factor = v.number("cdrag");
  if (std::holds_alternative<OneFluid>(phys.dust)) {
    phys.dust_factor = v.number("cdust");
    phys.dust_mass_tolerance = v.number("dust-mass-tol");
  }
}

ParamSpec dust_flux_limit_param(const std::string& default_value, bool with_tva) {
  std::string help =
      "one-fluid dust: cap every stopping time at h/c_s (the flux limiter of Ballabio et al. "
      "2018): keeps the dust step from collapsing where tau grows (low density), and changes the "
      "result only where tau > h/c_s";
  if (!with_tva) return choice("dust-flux-limit", default_value, {"on", "off"}, help);
  help +=
      ", more of the column as h shrinks (1D, 800 particles: the 1 mm front +14.6 %); tva: cap "
      "it at 1/Omega instead, where the terminal-velocity approximation stops holding (St = 1), "
      "whatever the resolution; auto: tva in 1D (as many steps as on there, 1 mm front +0.01 % "
      "at 800 particles), on in 3D (tva takes 1.6x the steps of on in the relaxed column)";
  return choice("dust-flux-limit", default_value, {"auto", "on", "off", "tva"}, help);
}

ParamSpec visc_eps_factor_param() {
  return choice("visc-eps-factor", "off", {"on", "off"},
                "one-fluid dust: multiply the artificial viscosity by the gas fraction 1 - eps "
                "(as the paper's eq. 40; open upstream, Phantom issue 857)");
}

ParamSpec dust_energy_flux_param() {
  return choice("dust-energy-flux", "enthalpy", {"enthalpy", "energy"},
                "adiabatic one-fluid dust: what the gas carries as it moves against the dust, its "
                "enthalpy u + P/rho_g (with the pressure work and the drag heating) or its "
                "internal energy u alone (Price & Laibe 2015, as Phantom: first-order error in "
                "t_s)");
}

ParamSpec dust_moment_param(const char* fallback) {
  return choice("dust-moment", fallback, {"plain", "normalised"},
                "one-fluid dust: the SPH dust operator as is, or divided pair by pair by the "
                "particles' second moment of the kernel gradient (removes its lattice bias, 2 % "
                "in 1D)");
}

ParamSpec dust_variable_param(const char* fallback) {
  return choice("variable", fallback, {"theta", "sqrt-eps-rho", "sqrt-dtg", "eps"},
                "one-fluid dust: the evolved variable per species, theta = asin sqrt(eps_j) (the "
                "paper), S = sqrt(eps_j rho) (Price & Laibe 2015) or s = sqrt(eps_j/(1 - eps)) "
                "(Ballabio et al. 2018; keeps the total eps below 1), all three with the flux of "
                "eq. 41; or eps_j itself with its own flux, the arithmetic mean of eps t_s in the "
                "pair in place of eq. 41's geometric one, capped by the donor's share, and a "
                "positivity time-step bound (fronts advance without lag: dust diffusion 4x more "
                "accurate; drift-limited steps where the pressure gradient is steep)");
}

DustVariable dust_variable_of(const ParamValues& v) {
  const std::string name = v.choice("variable");
  for (DustVariable d : dust_variable::kAll)
    if (name == dust_variable::option_name(d)) return d;
  throw ParameterError("parameter --variable: '" + name +
                       "' is not one of {theta, sqrt-eps-rho, sqrt-dtg, eps}");
}

void refuse_other_method_params(const ParamValues& v, const std::vector<ParamSpec>& specs,
                                const std::vector<const char*>& names, const char* method,
                                const char* why) {
  const auto text = v.as_text();
  for (const char* name : names) {
    const ParamSpec& spec = find_by_name(specs, name, "parameter");
    if (v.was_given(name) && text.at(name) != spec.default_value)
      throw ParameterError(
          fmt::format("parameter --{}: applies to --method {} only ({})", name, method, why));
  }
}

ParamSpec cdrag_spec(const char* help) {
  return number("cdrag", "0.9", "", help, 0.0, 1.0, true, false);
}

void append(std::vector<ParamSpec>& to, std::vector<ParamSpec> from) {
  for (auto& s : from) to.push_back(std::move(s));
}

int dimension_1_or_3(const ParamValues& v, const char* scene) {
  const int dim = int(v.integer("dim"));
  if (dim == 2) throw ParameterError(fmt::format("parameter --dim: {} supports 1 or 3", scene));
  return dim;
}

std::size_t phase_count(const ParamValues& v, const std::vector<std::string>& lists) {
  const std::size_t from_lists = species_count(v, lists);
  if (!v.has("species") || v.integer("species") == 0) return from_lists;
  const auto n = std::size_t(v.integer("species"));
  for (const auto& name : lists)
    if (v.has(name) && v.list(name).size() != 1 && v.list(name).size() != n)
      throw ParameterError(fmt::format(
          "parameter --{} has {} values, but --species is {} (give one value per phase, or one "
          "for all)",
          name, v.list(name).size(), n));
  return n;
}

std::string join_numbers(const std::vector<double>& values) {
  std::string text;
  for (std::size_t j = 0; j < values.size(); ++j)
    text += fmt::format("{}{:.17g}", j ? "," : "", values[j]);
  return text;
}

}  // namespace detail
}  // namespace multigrain::scenes
