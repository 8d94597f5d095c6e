// The numerics parameters every scene shares, and the error norms.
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

LatticePoints wave_lattice(const ParamValues& v, int dim, int n, double dx) {
  const int ny = dim == 3 ? int(v.integer("ny")) : 1;
  // A 1D lattice is a row: no --lattice to choose.
  const LatticeKind kind =
      dim == 3 && v.choice("lattice") == "close" ? LatticeKind::kClosePacked : LatticeKind::kCubic;
  if (dim == 3 && kind == LatticeKind::kClosePacked && ny % 2 != 0)
    throw ParameterError(fmt::format(
        "parameter --ny: {} rows do not tile a periodic close-packed slab; give an even number",
        ny));
  // Close-packed layers stack ABC: a multiple of 3 layers (at least ny) in z.
  const int nz = kind == LatticeKind::kClosePacked ? 3 * ((ny + 2) / 3) : ny;
  return make_lattice(dim, kind, {n, ny, nz}, dx, {0, 0, 0});
}

double initial_h(const Physics& phys, double m, double rho) {
  const double hf = phys.hfact > 0 ? phys.hfact : default_hfact(phys.kernel);
  return hf * std::pow(m / rho, 1.0 / phys.dim);
}

std::map<std::string, std::vector<double>> velocity_oscillations(
    const Comparisons& compared, const std::vector<std::string>& fields) {
  std::map<std::string, std::vector<double>> out;
  for (const std::string& field : fields) {
    const FieldComparison& f = compared.at(field);
    std::vector<std::size_t> order(f.coordinate.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return f.coordinate[a] < f.coordinate[b]; });
    double plateau = 0.0, top = -INFINITY, tv_sim = 0.0, tv_exact = 0.0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      plateau = std::max(plateau, f.exact[order[k]]);
      top = std::max(top, f.simulated[order[k]]);
      if (k > 0) {
        tv_sim += std::abs(f.simulated[order[k]] - f.simulated[order[k - 1]]);
        tv_exact += std::abs(f.exact[order[k]] - f.exact[order[k - 1]]);
      }
    }
    const bool ok = plateau > 0 && order.size() > 1;
    out["shock_overshoot"].push_back(ok ? (top - plateau) / plateau : NAN);
    out["shock_tv_excess"].push_back(ok ? (tv_sim - tv_exact) / plateau : NAN);
  }
  return out;
}

std::vector<double> shock_tube_positions(int n, double rhoL, double rhoR, double shift) {
  // Periodic [-1, 1): left state on [-1, 0), right state on [0, 1). The second interface at
  // x = +-1 launches its waves away from |x| < 0.5, where errors are measured, until t ~ 0.28.
  const double dxL = 1.0 / n, m = rhoL * dxL, dxR = m / rhoR;
  const int nR = int(std::lround(1.0 / dxR));
  if (std::abs(nR * dxR - 1.0) > 1e-9)
    throw ParameterError(fmt::format(
        "parameter --n: {} gives a non-integer number of right-state particles ({}); choose n "
        "a multiple of rhoL/rhoR = {}",
        n, 1.0 / dxR, rhoL / rhoR));
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(-1.0 + (i + 0.5 + (i + 1 < n ? shift : 0.0)) * dxL);
  for (int i = 0; i < nR; ++i) x.push_back((i + 0.5 + (i + 1 < nR ? shift : 0.0)) * dxR);
  return x;
}

int gaussian_column(const Physics& phys, int n, double rho0, double H, double zmax, double Lxy,
                    InitialState& st) {
  return stratified_column(
      phys, n,
      [rho0, H](double z) {
        return rho0 * H * std::sqrt(kPi / 2) * std::erf(std::abs(z) / (std::sqrt(2.0) * H));
      },
      [rho0, H](double z) { return rho0 * std::exp(-z * z / (2 * H * H)); }, zmax, Lxy, st);
}

int stratified_column(const Physics& phys, int n, const std::function<double(double)>& mass_below,
                      const std::function<double(double)>& density, double zmax, double Lxy,
                      InitialState& st, bool phantom_lattice) {
  st.dim = phys.dim;
  // Mass from the bottom, -zmax, to z.
  auto cumulative = [&](double z) { return std::copysign(mass_below(z), z) + mass_below(zmax); };
  const double column_mass = cumulative(zmax);  // per unit area
  const int zaxis = phys.dim - 1;
  double m;
  if (phys.dim == 1) {
    // Uniform spacing on [-zmax, zmax], then stretched to the Gaussian.
    m = column_mass / n;
    st.periodic = {false, false, false};
    const auto line = make_lattice(1, LatticeKind::kCubic, {n, 1, 1}, 2 * zmax / n, {-zmax, 0, 0});
    st.x = line.x;
    stretch_map(st.x[0], -zmax, zmax, cumulative, density);
  } else {
    // Layers whose in-plane count follows the local spacing (nearly isotropic everywhere), or
    // Phantom's one stretched lattice.
    const auto column =
        phantom_lattice ? make_phantom_column(Lxy, n, zmax, cumulative, density)
                        : make_stratified_column(
                              Lxy, n, zmax,
                              [&](double z) { return cumulative(z) - 0.5 * column_mass; }, density);
    m = column.mass;
    st.x = column.points.x;
    st.periodic = {true, true, false};
    for (int d = 0; d < 2; ++d) {
      st.lo[d] = 0;
      st.hi[d] = column.points.hi[d];
    }
  }
  st.lo[zaxis] = -zmax;
  st.hi[zaxis] = zmax;
  const std::size_t np = st.x[0].size();
  st.m.assign(np, m);
  for (int d = 0; d < phys.dim; ++d) st.v[d].assign(np, 0.0);
  st.h.resize(np);
  for (std::size_t i = 0; i < np; ++i) st.h[i] = initial_h(phys, m, density(st.x[zaxis][i]));
  return zaxis;
}

void shock_tube_gas(const ParamValues& v, const Physics& phys, InitialState& st) {
  const double gamma = v.number("gamma"), rhoL = v.number("rhoL"), rhoR = v.number("rhoR");
  const double PL = v.number("PL"), PR = v.number("PR");
  const int n = int(v.integer("n"));
  const double m = rhoL * (1.0 / n);
  st.dim = 1;
  st.lo = {-1, 0, 0};
  st.hi = {1, 0, 0};
  st.periodic = {true, false, false};
  st.x[0] = shock_tube_positions(n, rhoL, rhoR, 0.0);
  const std::size_t np = st.x[0].size();
  st.m.assign(np, m);
  st.v[0].assign(np, 0.0);
  st.h.resize(np);
  st.u.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    const bool left = st.x[0][i] < 0;
    const double rho = left ? rhoL : rhoR, P = left ? PL : PR;
    st.h[i] = initial_h(phys, m, rho);
    st.u[i] = P / ((gamma - 1) * rho);
  }
}

void check_shock_tube_tmax(double tmax, double gamma) {
  if (tmax > 0.28 * std::sqrt(1.4 / gamma))
    throw ParameterError(
        "parameter --tmax: must be <= 0.28 (waves from the periodic image "
        "reach the measured region later)");
}

double min_stopping_time(double rho_g, const std::vector<double>& rho_d,
                         const std::vector<double>& K) {
  double ts = INFINITY;
  for (std::size_t j = 0; j < rho_d.size(); ++j)
    ts = std::min(ts, mixture_stopping_time(rho_g, rho_d[j], K[j]));
  return ts;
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

std::map<std::string, Norms> error_norms(const Comparisons& comparisons) {
  std::map<std::string, Norms> norms;
  for (const auto& [name, c] : comparisons) {
    Norms n = error_norms(c.simulated, c.exact);
    n.offset = c.offset;
    n.expected_offset = c.expected_offset;
    n.offset_error = c.offset_error;
    norms[name] = n;
  }
  return norms;
}

FieldComparison compare_unbiased(std::vector<double> coordinate, std::vector<double> simulated,
                                 std::vector<double> exact, double expected_bias) {
  // The lattice's SPH density is its background times (1 + b), and so is the perturbation on
  // it: the perturbation relative to the unperturbed SPH density is compared with the exact
  // one relative to its background, rho_sim -> mean_exact + (rho_sim - mean_sim) mean_exact /
  // mean_sim. (Removing only the offset left b A, 1.8e-7 for A = 1e-4 in 1D: the floor of
  // the sound wave's density convergence.)
  const double count = double(std::max<std::size_t>(simulated.size(), 1));
  double mean_sim = 0.0, mean_exact = 0.0;
  for (std::size_t i = 0; i < simulated.size(); ++i) {
    mean_sim += simulated[i];
    mean_exact += exact[i];
  }
  mean_sim /= count;
  mean_exact /= count;
  const double scale = mean_sim != 0.0 ? mean_exact / mean_sim : 1.0;
  for (double& x : simulated) x = mean_exact + (x - mean_sim) * scale;
  FieldComparison c{std::move(coordinate), std::move(simulated), std::move(exact),
                    mean_sim - mean_exact};
  if (std::isfinite(expected_bias) && mean_exact != 0.0) {
    c.expected_offset = expected_bias * mean_exact;
    c.offset_error = std::abs(c.offset - c.expected_offset) / std::abs(mean_exact);
  }
  return c;
}

void SceneSetup::set_compare(std::function<Comparisons(const Snapshot&)> comparison) {
  compare = std::move(comparison);
  errors = [c = compare](const Snapshot& snap) { return error_norms(c(snap)); };
}

}  // namespace multigrain::scenes
