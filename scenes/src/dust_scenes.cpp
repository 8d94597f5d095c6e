// Two-fluid dust scenes: dustybox (1D/3D, one or several dust phases) and dustywave (1D) against
// the exact N-species solutions of the analytic library (dustyshock: its own file).
// Over 400 lines: two scenes that share their phases' parameters, their lattice placement and
// their comparison against the same N-species library; apart, each would repeat the other's.
#include <fmt/format.h>

#include <cmath>

#include "multigrain/analytic/dustybox.hpp"
#include "multigrain/analytic/problem.hpp"
#include "multigrain/solver/lattice.hpp"
#include "scene_support.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

/// DUSTYBOX (Laibe & Price 2011, MNRAS 418, 1491; Phantom's test: 24 per side, rho_g = rho_d =
/// 1, K = 0.35, v_d = 1, v_g = 0): a uniform periodic gas lattice and one lattice per dust phase,
/// offset by half a spacing along every axis (--offset 0 puts them on the gas particles; both
/// work: D vanishes at r = 0 and the lattice sums of D agree to 0.1 %), each phase moving at
/// its own velocity and relaxing by drag. Errors of v_g and every v_d,j against the exact
/// exp(M t) of the analytic problem of the same name, over every particle. With --sizes the drag
/// is Epstein's (tau_j = rho_grain s_j/(rho_g v_th)): subsonic, the same exp(M t); with Kwok's
/// supersonic correction (one phase, 1D), the closed form of analytic::kwok_relative_velocity.
SceneSetup dustybox(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = dimension_1_or_3(v, "dustybox");
  static_cast<void>(v.choice("method"));  // its one choice, two-fluid: a --method given applies
  apply_numerics(v, phys);
  phys.gas = Isothermal{v.number("cs")};
  const double rho_g = v.number("rhog");
  const std::size_t phases = phase_count(v, {"rhod", "vd", "K", "tau", "sizes"});
  const auto rho_d = species_list(v, "rhod", phases), v_d = species_list(v, "vd", phases);
  // Drag: constant K (--K, --tau or --ts), or Epstein drag on grains of radius --sizes.
  const bool epstein = v.has("sizes");
  const bool supersonic = epstein && v.integer("supersonic") != 0;
  const double cs = v.number("cs");
  std::vector<double> K;  // the drag coefficients of the exact solution (subsonic drag)
  double grain_density = 0.0;
  std::vector<double> sizes;
  if (epstein) {
    if (v.was_given("K") || v.was_given("tau") || v.was_given("ts"))
      throw ParameterError(
          "parameter --sizes: give --sizes (Epstein drag) or one of --K, --tau, --ts, not both");
    if (supersonic && (phases > 1 || phys.dim != 1))
      throw ParameterError(
          "parameter --supersonic: the exact relaxation with Kwok's correction is for one phase "
          "in 1D (in 3D each pair's correction sees its projected velocity difference, not "
          "|v_d - v_g|); use --supersonic 0, or --dim 1 with one phase");
    sizes = species_list(v, "sizes", phases);
    grain_density = v.number("graindens");
    // tau_j = rho_grain s_j/(rho_g v_th), v_th = sqrt(8/pi) c_s (isothermal): K_j = rho_d,j/tau_j.
    const double v_th = std::sqrt(8.0 / kPi) * cs;
    for (std::size_t j = 0; j < phases; ++j)
      K.push_back(rho_d[j] * rho_g * v_th / (grain_density * sizes[j]));
    phys.dust = two_fluid_model(v, Epstein{sizes, grain_density, supersonic});
  } else {
    K = analytic::drag_coefficients(v, rho_g, rho_d);
    // Uniform velocities: nothing to reconstruct (the scene has no --reconstruct).
    phys.dust = two_fluid_model(v, given_drag_law(v, K));
  }
  apply_dust_numerics(v, phys);
  const int n = int(v.integer("n"));
  const double dx = 1.0 / n, shift = v.integer("offset") ? 0.5 * dx : 0.0;
  auto lattice = [&](double offset) {
    return make_lattice(phys.dim, LatticeKind::kCubic, {n, n, n}, dx, {offset, offset, offset});
  };
  const auto gas = lattice(0.0);
  InitialState& st = s.state;
  st.dim = phys.dim;
  st.lo = gas.lo;
  st.hi = gas.hi;
  st.periodic = {true, true, true};
  st.x = gas.x;
  const std::size_t np = st.x[0].size();
  const double volume = std::pow(dx, phys.dim);
  st.m.assign(np, rho_g * volume);
  st.h.assign(np, initial_h(phys, rho_g * volume, rho_g));
  for (int d = 0; d < phys.dim; ++d) st.v[d].assign(np, d == 0 ? v.number("vg") : 0.0);
  for (std::size_t j = 0; j < phases; ++j) {
    const auto lat = lattice(shift);
    InitialState::Phase phase;
    phase.x = lat.x;
    for (int d = 0; d < phys.dim; ++d)
      for (auto& x : phase.x[d]) x = x >= gas.hi[d] ? x - (gas.hi[d] - gas.lo[d]) : x;
    const std::size_t nd = phase.x[0].size();
    phase.m.assign(nd, rho_d[j] * volume);
    phase.h.assign(nd, initial_h(phys, rho_d[j] * volume, rho_d[j]));
    for (int d = 0; d < phys.dim; ++d) phase.v[d].assign(nd, d == 0 ? v_d[j] : 0.0);
    st.dust_phases.push_back(std::move(phase));
  }
  s.tmax = v.number("tmax");
  refuse_endless_explicit_drag(phys, min_stopping_time(rho_g, rho_d, K), s.tmax);
  std::map<std::string, std::string> exact_params;
  const auto text = v.as_text();
  for (const char* name : {"rhog", "rhod", "vg", "vd"}) exact_params[name] = text.at(name);
  exact_params["K"] = join_numbers(K);
  const double v_g0 = v.number("vg");
  s.set_compare(
      [exact_params, phases, supersonic, rho_g, rho_d, v_d, v_g0, cs, K](const Snapshot& snap) {
        Comparisons c;
        const auto uniform = [](const std::array<std::vector<double>, 3>& x,
                                const std::vector<double>& velocity, double exact) {
          return FieldComparison{x[0], velocity, std::vector<double>(velocity.size(), exact)};
        };
        if (supersonic) {
          // One phase, Kwok's correction: the closed form for the relative velocity around the
          // conserved barycentric velocity.
          const double rho = rho_g + rho_d[0];
          const double V = (rho_g * v_g0 + rho_d[0] * v_d[0]) / rho;
          const double ts = rho_g * rho_d[0] / (K[0] * rho);  // the subsonic mixture t_s (eq. 7)
          const double w = analytic::kwok_relative_velocity(v_d[0] - v_g0, snap.t, ts, cs);
          c["v_g"] = uniform(snap.x, snap.v[0], V - rho_d[0] * w / rho);
          const auto& phase = snap.dust_phases[0];
          c["v_d"] = uniform(phase.x, phase.v[0], V + rho_g * w / rho);
          return c;
        }
        const auto& problem = analytic::find_problem("dustybox");
        const auto values = ParamValues::parse(problem.params, exact_params);
        const auto exact = problem.evaluate(values, snap.t, {0.0});
        c["v_g"] = uniform(snap.x, snap.v[0], exact.column("v_g")[0]);
        for (std::size_t j = 0; j < phases; ++j) {
          const std::string col = phases == 1 ? "v_d" : "v_d" + std::to_string(j + 1);
          const auto& phase = snap.dust_phases[j];
          c[col] = uniform(phase.x, phase.v[0], exact.column(col)[0]);
        }
        return c;
      });
  // The relaxation itself, dv_j(t) = <v_d,j> - <v_g> against the exact one, at --outputs
  // evenly spaced times and at the end (the box has no structure in x: its physics is this
  // curve).
  if (const auto outputs = v.integer("outputs"); outputs > 0)
    s.output_every = s.tmax / double(outputs);
  s.extra_results = [compare = s.compare, phases](const Snapshot& snap) {
    const Comparisons c = compare(snap);
    const auto mean = [](const std::vector<double>& values) {
      double sum = 0.0;
      for (double x : values) sum += x;
      return values.empty() ? 0.0 : sum / double(values.size());
    };
    const FieldComparison& gas_v = c.at("v_g");
    std::vector<double> simulated, exact;
    for (std::size_t j = 0; j < phases; ++j) {
      const FieldComparison& dust = c.at(phases == 1 ? "v_d" : "v_d" + std::to_string(j + 1));
      simulated.push_back(mean(dust.simulated) - mean(gas_v.simulated));
      exact.push_back(dust.exact.at(0) - gas_v.exact.at(0));
    }
    return std::map<std::string, std::vector<double>>{{"dv_mean", simulated}, {"dv_exact", exact}};
  };
  return s;
}

/// The analytic problems' drag parameters, with K > 0: a scene's particles must be coupled (the
/// exact solutions also take K = 0, uncoupled).
std::vector<ParamSpec> coupled_drag_specs(const std::string& default_K) {
  auto specs = analytic::drag_param_specs(default_K);
  for (auto& spec : specs)
    if (spec.name == "K") {
      spec.help = "drag coefficient per species";
      spec.lo_open = true;
    }
  return specs;
}

std::vector<ParamSpec> dustybox_params() {
  std::vector<ParamSpec> p = {
      integer("n", "24", "particles per box side (gas; each dust phase the same)", 4, 100000),
      integer("dim", "3", "dimensions (1 or 3)", 1, 3),
      choice("method", "twofluid", {"twofluid"}, "dust method (the one-fluid box is not built)"),
      positive("rhog", "1", "density", "gas density"),
      list(positive("rhod", "1", "density", "dust density per phase")),
      number("vg", "0", "velocity", "initial gas velocity (x)", -1e30, 1e30),
      list(number("vd", "1", "velocity", "initial dust velocity (x) per phase", -1e30, 1e30)),
      integer("species", "0",
              "number of dust phases (0: from the longest per-phase list; lists of one value "
              "are used for every phase)",
              0, 100),
      positive("cs", "1", "velocity", "isothermal sound speed"),
      choice("drag", "implicit", {"implicit", "explicit"},
             "drag update: stiff-safe (any dt) or explicit (dt < cdrag t_s)"),
      cdrag_spec(),
      integer("offset", "1", "dust lattices offset by half a spacing (1) or on the gas (0)", 0, 1),
      positive("tmax", "1", "time", "end time"),
      integer("outputs", "0",
              "the JSON also gives each phase's mean dv = <v_d> - <v_g> beside the exact one at "
              "this many evenly spaced times (0: at the end only)",
              0, 1000),
  };
  append(p, coupled_drag_specs("0.35"));
  append(p, {
                list(positive("sizes", "", "length",
                              "grain radius per phase: Epstein drag (instead of --K)")),
                positive("graindens", "3", "density", "Epstein drag: intrinsic grain density"),
                integer("supersonic", "1",
                        "Epstein drag: Kwok (1975) supersonic correction on (1) or off (0)", 0, 1),
            });
  append(p, numerics_params("0", "0"));
  return p;
}

/// DUSTYWAVE with two fluids (Laibe & Price 2011; the paper's Fig. 4): a linear sound wave in
/// gas and N dust phases, periodic, every phase starting with rho = rho0 (1 + A sin kx) and
/// v = A c_s sin kx; errors of rho_g, v_g, rho_d,j, v_d,j against the exact exp(A t) of the
/// analytic problem. Each set has equal-mass particles placed by the mass coordinate. 1D: a line
/// of n per wavelength. 3D: a thin periodic slab as Phantom's (close-packed, n per wavelength
/// along x, --ny rows and layers across). The dust lattices start half a spacing along x from
/// the gas (--offset 0: on it, as Phantom).
SceneSetup dustywave(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = dimension_1_or_3(v, "dustywave");
  apply_numerics(v, phys);
  const double cs = v.number("cs"), A = v.number("amp"), L = v.number("L");
  const bool adiabatic = v.choice("eos") == "adiabatic";
  const double gamma = adiabatic ? v.number("gamma") : 1.0;  // --gamma only where it applies
  if (adiabatic)
    phys.gas = Adiabatic{gamma};
  else
    phys.gas = Isothermal{cs};
  const double rho_g = v.number("rhog");
  const std::size_t phases = phase_count(v, {"rhod", "K", "tau"});
  const auto rho_d = species_list(v, "rhod", phases);
  const auto K = analytic::drag_coefficients(v, rho_g, rho_d);
  const bool one_fluid = v.choice("method") == "onefluid";
  if (one_fluid) {
    refuse_other_method_params(v, dustywave_params(), {"reconstruct", "drag", "cdrag", "offset"},
                               "twofluid", "mixture particles have no drag pairs");
    // The same drag law as the two fluids (K_j: t_j = rho/K_j; tau_j; or t_s), so both methods
    // are compared with one exact solution.
    // --dust-energy-flux is the adiabatic gas's (read only there).
    OneFluid dust{given_drag_law(v, K), v.choice("dust-flux-limit") == "on",
                  v.choice("visc-eps-factor") == "on",
                  !adiabatic || v.choice("dust-energy-flux") == "enthalpy"};
    dust.variable = dust_variable_of(v);
    phys.dust = dust;
  } else {
    refuse_other_method_params(
        v, dustywave_params(),
        {"dust-flux-limit", "visc-eps-factor", "dust-energy-flux", "variable"}, "onefluid",
        "mixture particles");
    phys.dust = two_fluid_model(v, given_drag_law(v, K));
  }
  apply_dust_numerics(v, phys);
  int n = int(v.integer("n"));
  if (n == 0) n = phys.dim == 1 ? 100 : 64;
  if (n < 8) throw ParameterError(fmt::format("parameter --n: {} is outside [8, 1e7] (or 0)", n));
  const double dx = L / n, k = 2 * kPi / L;
  if (one_fluid) {
    // The terminal-velocity approximation holds for k c_s tau_j << 1 (tau_j = rho_d,j/K_j, the
    // grain's stopping time): its error grows as (k c_s tau)^2 (measured at 200 per wavelength,
    // rho_d = rho_g: 0.2 % of A at k c_s tau = 0.063, 1 % at 0.21, 7 % at 0.63). Warn beyond 0.2.
    for (std::size_t j = 0; j < phases; ++j)
      if (const double kct = k * cs * rho_d[j] / K[j]; kct > 0.2)
        s.warnings.push_back(fmt::format(
            "species {}: k c_s tau = {:.3g} > 0.2, where the terminal-velocity approximation of "
            "--method onefluid errs by more than ~1 % of the amplitude (~ (k c_s tau)^2; "
            "--method twofluid has no such error)",
            j + 1, kct));
  }
  const auto lattice = wave_lattice(v, phys.dim, n, dx);
  // The unperturbed lattice's SPH density bias by an independent brute-force sum: the density
  // offset the comparison removes is checked against it.
  const double bias =
      lattice_density_bias(phys.kernel, phys.dim, phys.hfact, lattice.x, lattice.lo, lattice.hi);
  double cross_section = 1.0;
  for (int d = 1; d < phys.dim; ++d) cross_section *= lattice.hi[d] - lattice.lo[d];
  // One set of equal-mass particles of background density rho0, perturbed by the mass
  // coordinate M(x) = rho0 (x + A (1 - cos kx)/k) along x, starting `shift` along x.
  auto place = [&](double rho0, double shift, std::array<std::vector<double>, 3>& x,
                   std::array<std::vector<double>, 3>& vel, std::vector<double>& m,
                   std::vector<double>& h) {
    if (phys.dim == 1) {
      x[0].resize(std::size_t(n));
      for (int i = 0; i < n; ++i) x[0][i] = (i + 0.5) * dx + shift;
    } else {
      x = lattice.x;
      for (auto& y : x[0]) {
        y += shift;
        if (y >= L + shift) y -= L;
      }
    }
    const auto mass_to = [&](double y) { return rho0 * (y + A * (1 - std::cos(k * y)) / k); };
    stretch_map(
        x[0], shift, L + shift, [&](double y) { return mass_to(y) - mass_to(shift); },
        [&](double y) { return rho0 * (1 + A * std::sin(k * y)); });
    for (auto& y : x[0]) y = y >= L ? y - L : y;
    const std::size_t np = x[0].size();
    m.assign(np, rho0 * L * cross_section / double(np));
    for (int d = 0; d < phys.dim; ++d) vel[d].assign(np, 0.0);
    h.resize(np);
    for (std::size_t i = 0; i < np; ++i) {
      const double sn = A * std::sin(k * x[0][i]);
      vel[0][i] = cs * sn;
      h[i] = initial_h(phys, m[i], rho0 * (1 + sn));
    }
  };
  InitialState& st = s.state;
  st.dim = phys.dim;
  st.lo = {0, lattice.lo[1], lattice.lo[2]};
  st.hi = {L, lattice.hi[1], lattice.hi[2]};
  st.periodic = {true, true, true};
  if (one_fluid) {
    double rho_mix = rho_g;
    for (double r : rho_d) rho_mix += r;
    // Mixture particles: the gas and every phase start with the same relative perturbation and
    // velocity, so the mixture does too, with uniform eps_j = rho_d,j/rho.
    place(rho_mix, 0.0, st.x, st.v, st.m, st.h);
    for (std::size_t j = 0; j < phases; ++j) st.eps.emplace_back(st.size(), rho_d[j] / rho_mix);
  } else {
    place(rho_g, 0.0, st.x, st.v, st.m, st.h);
  }
  if (adiabatic) {
    // Isentropic start, as the analytic problem: c_s^2 = gamma P/rho_g, du = (gamma - 1) u0 A sin
    // kx.
    // One-fluid: u holds u~ = (1 - eps) u_g (eq. 24).
    const double u0 = cs * cs / (gamma * (gamma - 1.0));
    double gas_fraction = 1.0;
    for (const auto& e : st.eps) gas_fraction -= e.front();
    st.u.resize(st.size());
    for (std::size_t i = 0; i < st.size(); ++i)
      st.u[i] = gas_fraction * u0 * (1 + (gamma - 1) * A * std::sin(k * st.x[0][i]));
  }
  for (std::size_t j = 0; j < phases && !one_fluid; ++j) {
    InitialState::Phase phase;
    place(rho_d[j], v.integer("offset") ? 0.5 * dx : 0.0, phase.x, phase.v, phase.m, phase.h);
    st.dust_phases.push_back(std::move(phase));
  }
  s.tmax = v.number("tmax");
  if (!one_fluid) refuse_endless_explicit_drag(phys, min_stopping_time(rho_g, rho_d, K), s.tmax);
  std::map<std::string, std::string> exact_params;
  const auto text = v.as_text();
  for (const char* name : {"rhog", "rhod", "cs", "amp", "L", "eos", "gamma"})
    exact_params[name] = text.at(name);
  exact_params["K"] = join_numbers(K);
  // Density errors are of the perturbation: the SPH density of a lattice carries a constant
  // bias of its background (0.18 % in 1D at hfact 1.2, far above A), removed as the particle
  // mean of the difference (compare_unbiased); velocities are compared as they are.
  if (one_fluid) {
    // The mixture against the two-fluid exact solution, which the TVA approximates (its error
    // grows with t_s): rho_g = (1 - eps) rho and rho_d,j = eps_j rho, and the mixture velocity
    // against the exact barycentric one (eq. 31).
    s.set_compare([exact_params, phases, bias](const Snapshot& snap) {
      const auto& problem = analytic::find_problem("dustywave");
      const auto values = ParamValues::parse(problem.params, exact_params);
      const auto exact = problem.evaluate(values, snap.t, snap.x[0]);
      const std::size_t np = snap.size();
      std::vector<double> rho_gas(np), momentum(exact.column("v_g")), mass(exact.column("rho_g"));
      for (std::size_t i = 0; i < np; ++i) momentum[i] *= mass[i];
      std::vector<double> gas_fraction(np, 1.0);
      Comparisons c;
      for (std::size_t j = 0; j < phases; ++j) {
        const std::string suffix = phases == 1 ? "" : std::to_string(j + 1);
        const auto exact_rho = exact.column("rho_d" + suffix),
                   exact_v = exact.column("v_d" + suffix);
        std::vector<double> rho_dust(np);
        for (std::size_t i = 0; i < np; ++i) {
          rho_dust[i] = snap.eps[j][i] * snap.rho[i];
          gas_fraction[i] -= snap.eps[j][i];
          momentum[i] += exact_rho[i] * exact_v[i];
          mass[i] += exact_rho[i];
        }
        c["rho_d" + suffix] = compare_unbiased(snap.x[0], rho_dust, exact_rho, bias);
      }
      for (std::size_t i = 0; i < np; ++i) {
        rho_gas[i] = gas_fraction[i] * snap.rho[i];
        momentum[i] /= mass[i];  // the barycentric velocity
      }
      c["rho_g"] = compare_unbiased(snap.x[0], rho_gas, exact.column("rho_g"), bias);
      c["v"] = {snap.x[0], snap.v[0], momentum};
      return c;
    });
    return s;
  }
  s.set_compare([exact_params, phases, bias](const Snapshot& snap) {
    const auto& problem = analytic::find_problem("dustywave");
    const auto values = ParamValues::parse(problem.params, exact_params);
    Comparisons c;
    const auto gas = problem.evaluate(values, snap.t, snap.x[0]);
    c["rho_g"] = compare_unbiased(snap.x[0], snap.rho, gas.column("rho_g"), bias);
    c["v_g"] = {snap.x[0], snap.v[0], gas.column("v_g")};
    for (std::size_t j = 0; j < phases; ++j) {
      const auto& phase = snap.dust_phases[j];
      const auto dust = problem.evaluate(values, snap.t, phase.x[0]);
      const std::string suffix = phases == 1 ? "" : std::to_string(j + 1);
      c["rho_d" + suffix] =
          compare_unbiased(phase.x[0], phase.rho, dust.column("rho_d" + suffix), bias);
      c["v_d" + suffix] = {phase.x[0], phase.v[0], dust.column("v_d" + suffix)};
    }
    return c;
  });
  return s;
}

std::vector<ParamSpec> dustywave_params() {
  std::vector<ParamSpec> p = {
      integer("n", "0",
              "particles per wavelength along x, gas and each dust phase (0: 100 in 1D, 64 in 3D "
              "as Phantom; else at least 8)",
              0, 10000000),
      integer("dim", "1", "dimensions (1, or 3: a thin periodic slab as Phantom's)", 1, 3),
      integer("ny", "12", "3D: particle rows and layers across the slab (Phantom: 12)", 6, 1000),
      choice("lattice", "close", {"close", "cubic"},
             "3D lattice: close-packed (fcc, as Phantom; needs even --ny) or cubic"),
      choice("method", "twofluid", {"twofluid", "onefluid"},
             "dust method: gas and dust particles coupled by drag, or mixture particles with dust "
             "fractions in the terminal-velocity approximation (MULTIGRAIN; errors rho_g, "
             "rho_d..., and v the mixture velocity against the exact barycentric one)"),
      integer("species", "0",
              "number of dust phases (0: from the longest per-phase list; lists of one value "
              "are used for every phase)",
              0, 100),
      positive("rhog", "1", "density", "background gas density"),
      list(positive("rhod", "1", "density", "background dust density per phase")),
      positive("cs", "1", "velocity", "sound speed (adiabatic: sqrt(gamma P/rho_g))"),
      choice("eos", "isothermal", {"isothermal", "adiabatic"},
             "gas equation of state (adiabatic: drag heats the gas, eq. 11)"),
      number("gamma", "1.6666666666666667", "", "adiabatic index", 1.0, 1e3, true, false),
      number("amp", "1e-4", "", "relative density amplitude", 0.0, 0.1, false, true),
      positive("L", "1", "length", "wavelength = box length"),
      choice("reconstruct", "mc", {"off", "linear", "mc"},
             "two-fluid drag velocity reconstruction (Price & Laibe 2020): none, unlimited, "
             "MC-limited"),
      choice("drag", "implicit", {"implicit", "explicit"},
             "two-fluid drag update: stiff-safe (any dt) or explicit (dt < cdrag t_s)"),
      cdrag_spec("two-fluid explicit drag: dt <= cdrag min t_s"),
      integer("offset", "1",
              "two-fluid: dust particles offset by half a spacing (1) or on the gas (0)", 0, 1),
      positive("tmax", "1.4142135623730951", "time",
               "end time (default: one mixture period sqrt(2) L/c_s for rho_d = rho_g)"),
      dust_flux_limit_param("off"),
      visc_eps_factor_param(),
      dust_energy_flux_param(),
      dust_variable_param(),
  };
  append(p, coupled_drag_specs("1000"));
  append(p, numerics_params("0", "0"));
  return p;
}

}  // namespace multigrain::scenes::detail
