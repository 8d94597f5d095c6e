// Validation of physics settings and kernel names (see physics.hpp).
#include "multigrain/solver/physics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "multigrain/common/params.hpp"

namespace multigrain::solver {

void Physics::validate() const {
  auto require = [](bool ok, const std::string& msg) {
    if (!ok) throw ParameterError(msg);
  };
  require(dim == 1 || dim == 2 || dim == 3,
          fmt::format("parameter --dim: {} is not 1, 2 or 3", dim));
  require(hfact == 0.0 || (hfact >= 0.8 && hfact <= 3.0),
          fmt::format("parameter --hfact: {} is outside the allowed range [0.8, 3]", hfact));
  if (const auto* iso = std::get_if<Isothermal>(&gas))
    require(iso->cs > 0 && std::isfinite(iso->cs), "parameter --cs must be in (0, inf)");
  if (const auto* ad = std::get_if<Adiabatic>(&gas))
    require(ad->gamma > 1 && std::isfinite(ad->gamma), "parameter --gamma must be in (1, inf)");
  if (viscosity) {
    require(viscosity->alpha >= 0 && viscosity->alpha <= 10,
            "parameter --alpha must be in [0, 10]");
    require(viscosity->beta >= 0 && viscosity->beta <= 20, "parameter --beta must be in [0, 20]");
  }
  if (conductivity)
    require(conductivity->alpha_u >= 0 && conductivity->alpha_u <= 10,
            "parameter --alphau must be in [0, 10]");
  if (gravity) require(gravity->omega > 0, "parameter --Omega must be in (0, inf)");
  require(h_tolerance > 0 && h_tolerance < 0.1, "parameter --htol must be in (0, 0.1)");
  require(courant > 0 && courant <= 1, "parameter --ccour must be in (0, 1]");
  require(force_factor > 0 && force_factor <= 1, "parameter --cforce must be in (0, 1]");
  require(dust_factor > 0 && dust_factor <= 1, "parameter --cdust must be in (0, 1]");
  require(drag_factor > 0 && drag_factor <= 1, "parameter --cdrag must be in (0, 1]");
  if (const auto* one = one_fluid()) one->validate();
  if (const auto* two = std::get_if<TwoFluid>(&dust)) two->validate();
  require(dust_mass_tolerance > 0 && dust_mass_tolerance <= 1,
          "parameter --dust-mass-tol must be in (0, 1]");
  require(theta_margin > 0 && theta_margin <= 1, "dust theta margin must be in (0, 1]");
  require(!fixed_particles || one_fluid(),
          "fixed particles need one-fluid dust (nothing else would evolve)");
  require(neighbour_skin > 0 && neighbour_skin <= 1, "parameter --skin must be in (0, 1]");
  require(neighbour_core_skin >= 0 && neighbour_core_skin <= neighbour_skin,
          fmt::format("parameter --core-skin: {} is outside the allowed range [0, {}] (at most "
                      "--skin)",
                      neighbour_core_skin, neighbour_skin));
  require(threads >= 0 && threads <= 1024, "parameter --threads must be in [0, 1024]");
}

const std::vector<double>& law_values(const StoppingLaw& law) {
  return std::visit([](const auto& l) -> const std::vector<double>& { return l.value; }, law);
}

const char* law_parameter(const StoppingLaw& law) {
  if (std::holds_alternative<ConstTs>(law)) return "ts";
  if (std::holds_alternative<ConstTau>(law)) return "tau";
  if (std::holds_alternative<Epstein>(law)) return "sizes";
  return "K";
}

namespace {
void require_positive_values(const StoppingLaw& law, const char* what) {
  for (double value : law_values(law))
    if (!(value > 0 && std::isfinite(value)))
      throw ParameterError(fmt::format("parameter --{}: {} {} must be in (0, inf)",
                                       law_parameter(law), what, value));
  if (const auto* epstein = std::get_if<Epstein>(&law))
    if (!(epstein->grain_density > 0 && std::isfinite(epstein->grain_density)))
      throw ParameterError(fmt::format("parameter --graindens: {} must be in (0, inf)",
                                       epstein->grain_density));
}
}  // namespace

void OneFluid::validate() const {
  if (species() < 1 || species() > 100)
    throw ParameterError(
        fmt::format("parameter --species: {} is outside the allowed range [1, 100]", species()));
  require_positive_values(law, "stopping time / drag coefficient");
  if (dust_flux != DustFlux::kMean && variable != DustVariable::kEps)
    throw ParameterError(
        "parameter --dust-flux: donor and limited need --variable eps (the other variables' "
        "updates divide by their own dust, which an upwind inflow into an empty particle would "
        "not)");
  if (!(stopping_time_cap > 0.0))
    throw ParameterError(fmt::format(
        "parameter --dust-flux-limit: the stopping-time cap {} is outside the allowed range "
        "(0, inf]",
        stopping_time_cap));
}

void TwoFluid::validate() const {
  if (phases() < 1 || phases() > 100)
    throw ParameterError(fmt::format(
        "parameter --species: {} dust phases is outside the allowed range [1, 100]", phases()));
  require_positive_values(drag, "drag parameter");
}

KernelKind kernel_from_name(const std::string& name) {
  if (name == CubicSpline::name) return KernelKind::kCubic;
  if (name == QuinticSpline::name) return KernelKind::kQuintic;
  if (name == WendlandC2::name) return KernelKind::kWendlandC2;
  if (name == WendlandC4::name) return KernelKind::kWendlandC4;
  throw ParameterError(fmt::format(
      "parameter --kernel: '{}' is not one of {{cubic, quintic, wendland-c2, wendland-c4}}", name));
}

std::string kernel_name(KernelKind k) {
  switch (k) {
    case KernelKind::kCubic:
      return std::string(CubicSpline::name);
    case KernelKind::kQuintic:
      return std::string(QuinticSpline::name);
    case KernelKind::kWendlandC2:
      return std::string(WendlandC2::name);
    case KernelKind::kWendlandC4:
      return std::string(WendlandC4::name);
  }
  return "unknown";
}

double default_hfact(KernelKind k) {
  switch (k) {
    case KernelKind::kCubic:
      return CubicSpline::default_hfact;
    case KernelKind::kQuintic:
      return QuinticSpline::default_hfact;
    case KernelKind::kWendlandC2:
      return WendlandC2::default_hfact;
    case KernelKind::kWendlandC4:
      return WendlandC4::default_hfact;
  }
  return 1.2;
}

}  // namespace multigrain::solver
