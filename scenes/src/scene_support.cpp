// The numerics parameters every scene shares, and the error norms.
#include "scene_support.hpp"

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
  phys.dust_factor = v.number("cdust");
  phys.dust_mass_tolerance = v.number("dust-mass-tol");
  phys.neighbour_skin = v.number("skin");
  phys.neighbour_core_skin = v.number("core-skin");
  phys.threads = int(v.integer("threads"));
}

void append(std::vector<ParamSpec>& to, std::vector<ParamSpec> from) {
  for (auto& s : from) to.push_back(std::move(s));
}

double initial_h(const Physics& phys, double m, double rho) {
  const double hf = phys.hfact > 0 ? phys.hfact : default_hfact(phys.kernel);
  return hf * std::pow(m / rho, 1.0 / phys.dim);
}

TwoFluid two_fluid_model(const ParamValues& v, std::vector<double> K) {
  for (double k : K)
    if (!(k > 0)) throw ParameterError("parameter --K: two-fluid drag needs K > 0 for every phase");
  TwoFluid model;
  model.drag = ConstK{std::move(K)};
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

Norms error_norms(const std::vector<double>& simulated, const std::vector<double>& exact) {
  Norms nrm;
  nrm.count = simulated.size();
  for (std::size_t i = 0; i < simulated.size(); ++i) {
    const double e = std::abs(simulated[i] - exact[i]);
    nrm.L1 += e;
    nrm.L2 += e * e;
    nrm.Linf = std::max(nrm.Linf, e);
  }
  if (nrm.count > 0) {
    nrm.L1 /= double(nrm.count);
    nrm.L2 = std::sqrt(nrm.L2 / double(nrm.count));
  }
  return nrm;
}

}  // namespace multigrain::scenes
