// The two-fluid drag model a scene's parameters ask for: its law, its integration, and the
// stopping times that bound an explicit run.
#include "scene_support.hpp"

#include "multigrain/solver/dust_variables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace multigrain::scenes {

using namespace multigrain::solver;

namespace detail {

double min_stopping_time(double rho_g, const std::vector<double>& rho_d,
                         const std::vector<double>& K) {
  double ts = INFINITY;
  for (std::size_t j = 0; j < rho_d.size(); ++j)
    ts = std::min(ts, mixture_stopping_time(rho_g, rho_d[j], K[j]));
  return ts;
}

namespace {
StoppingLaw constant_k(std::vector<double> K) {
  for (double k : K)
    if (!(k > 0)) throw ParameterError("parameter --K: two-fluid drag needs K > 0 for every phase");
  return ConstK{std::move(K)};
}
}  // namespace

TwoFluid two_fluid_model(const ParamValues& v, std::vector<double> K) {
  return two_fluid_model(v, constant_k(std::move(K)));
}

StoppingLaw given_drag_law(const ParamValues& v, const std::vector<double>& K) {
  // The linear (and uniform) exact solutions see only the background K_j, whichever law gives
  // them; the simulation keeps the law as given.
  if (v.was_given("tau")) return ConstTau{species_list(v, "tau", K.size())};
  if (v.was_given("ts")) return ConstTs{{v.number("ts")}};
  return constant_k(K);
}

TwoFluid two_fluid_model(const ParamValues& v, StoppingLaw law) {
  TwoFluid model;
  model.drag = std::move(law);
  model.reconstruct = Reconstruction::kOff;
  if (v.has("reconstruct")) {
    const std::string rec = v.choice("reconstruct");
    model.reconstruct = rec == "off"      ? Reconstruction::kOff
                        : rec == "linear" ? Reconstruction::kLinear
                                          : Reconstruction::kMc;
  }
  model.integration =
      v.choice("drag") == "explicit" ? DragIntegration::kExplicit : DragIntegration::kImplicit;
  return model;
}

void refuse_endless_explicit_drag(const Physics& phys, double ts_min, double tmax) {
  const auto* model = std::get_if<TwoFluid>(&phys.dust);
  if (!model || model->integration != DragIntegration::kExplicit) return;
  const double steps = tmax / (phys.drag_factor * ts_min);
  if (steps > 1e6)
    throw ParameterError(fmt::format(
        "parameter --drag: explicit drag needs dt <= {} t_s = {:.3g}, about {:.2g} steps to "
        "t = {}; use --drag implicit (stable at any dt/t_s)",
        phys.drag_factor, phys.drag_factor * ts_min, steps, tmax));
}

}  // namespace detail
}  // namespace multigrain::scenes
