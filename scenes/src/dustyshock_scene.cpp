// Dust scene dustyshock (1D), two-fluid or one-fluid, against the perfect-coupling Riemann
// solution.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "multigrain/analytic/problem.hpp"
#include "scene_support.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

/// DUSTYSHOCK with two fluids (Laibe & Price 2012a, MNRAS 420, 2345; the paper's Fig. 5): a
/// Sod-like tube (adiabatic gas, viscosity and conductivity) with dust at a uniform dust-to-gas
/// ratio in both states, one dust phase of drag K, on the periodic pair of tubes of the sod
/// scene; the dust particles sit half a spacing from the gas. Errors over |x| < 0.5 against the
/// perfect-coupling Riemann solution (sound speed c~_s), which the structure approaches at
/// large K (relaxation lengths ~ v t_s).
SceneSetup dustyshock(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  s.tmax = shock_tube_physics(v, phys);
  const double rhoL = v.number("rhoL"), rhoR = v.number("rhoR"), dtg = v.number("dtg"),
               K = v.number("K");
  const bool one_fluid = v.choice("method") == "onefluid";
  InitialState& st = s.state;
  std::map<std::string, std::string> exact_params;
  const auto text = v.as_text();
  for (const char* name : {"gamma", "rhoL", "rhoR", "PL", "PR", "dtg"})
    exact_params[name] = text.at(name);
  if (one_fluid) {
    refuse_other_method_params(v, dustyshock_params(), {"reconstruct", "drag", "cdrag"}, "twofluid",
                               "mixture particles have no drag pairs");
    // Mixture particles (Hutchison et al. 2018, §4.1: the shock with the one-fluid method): the
    // gas tube's particles carrying the dust too, mass and density (1 + dtg) times the gas's (h
    // unchanged), eps = dtg/(1 + dtg) and u~ = (1 - eps) u_g (eq. 24); the drag K of the
    // two-fluid tube, as the constant-K law (t~_s = eps (1 - eps) rho/K, eq. 33); with --species
    // N, N equal sub-species of the same grains (eps_j = eps/N, K_j = K/N: the same tau).
    const auto species = std::size_t(v.integer("species"));
    OneFluid dust{ConstK{std::vector<double>(species, K / double(species))}, false,
                  v.choice("visc-eps-factor") == "on", v.choice("dust-energy-flux") == "enthalpy"};
    dust.variable = dust_variable_of(v);
    phys.dust = dust;
    apply_dust_numerics(v, phys);
    shock_tube_gas(v, phys, st);
    const double eps = dtg / (1 + dtg);
    for (auto& m : st.m) m *= 1 + dtg;
    for (auto& u : st.u) u *= 1 - eps;
    for (std::size_t j = 0; j < species; ++j) st.eps.emplace_back(st.size(), eps / double(species));
    s.set_compare([exact_params](const Snapshot& snap) {
      const auto& problem = analytic::find_problem("dustyshock");
      const auto values = ParamValues::parse(problem.params, exact_params);
      std::vector<double> xs, rho_g, rho_d, vel;
      for (std::size_t i = 0; i < snap.size(); ++i)
        if (std::abs(snap.x[0][i]) < 0.5) {
          xs.push_back(snap.x[0][i]);
          double e = 0.0;
          for (const auto& eps_j : snap.eps) e += eps_j[i];
          rho_g.push_back((1 - e) * snap.rho[i]);
          rho_d.push_back(e * snap.rho[i]);
          vel.push_back(snap.v[0][i]);
        }
      const auto ref = problem.evaluate(values, snap.t, xs);
      Comparisons c;
      c["rho_g"] = {xs, rho_g, ref.column("rho_g")};
      c["rho_d"] = {xs, rho_d, ref.column("rho_d")};
      // Perfect coupling: the gas, the dust and the mixture share one velocity.
      c["v"] = {xs, vel, ref.column("v_g")};
      return c;
    });
    return s;
  }
  refuse_other_method_params(v, dustyshock_params(),
                             {"visc-eps-factor", "species", "dust-energy-flux", "variable"},
                             "onefluid", "mixture particles");
  phys.dust = two_fluid_model(v, {K});
  apply_dust_numerics(v, phys);
  shock_tube_gas(v, phys, st);
  // The dust at the dust-to-gas ratio of each state, half a spacing from the gas.
  InitialState::Phase dust;
  dust.x[0] = shock_tube_positions(int(v.integer("n")), rhoL, rhoR, 0.5);
  dust.m.assign(st.size(), dtg * st.m[0]);
  dust.v[0].assign(st.size(), 0.0);
  dust.h = st.h;
  st.dust_phases.push_back(std::move(dust));
  const double rho_min = std::min(rhoL, rhoR);
  refuse_endless_explicit_drag(phys, mixture_stopping_time(rho_min, dtg * rho_min, K), s.tmax);
  s.set_compare([exact_params](const Snapshot& snap) {
    const auto& problem = analytic::find_problem("dustyshock");
    const auto values = ParamValues::parse(problem.params, exact_params);
    auto measured = [&](const std::vector<double>& x, const std::vector<double>& field,
                        std::vector<double>& xs) {
      std::vector<double> out;
      xs.clear();
      for (std::size_t i = 0; i < x.size(); ++i)
        if (std::abs(x[i]) < 0.5) {
          xs.push_back(x[i]);
          out.push_back(field[i]);
        }
      return out;
    };
    std::vector<double> xs;
    const auto rho = measured(snap.x[0], snap.rho, xs);
    const auto ref = problem.evaluate(values, snap.t, xs);
    Comparisons c;
    c["rho_g"] = {xs, rho, ref.column("rho_g")};
    c["v_g"] = {xs, measured(snap.x[0], snap.v[0], xs), ref.column("v_g")};
    const auto& d = snap.dust_phases[0];
    const auto rho_d = measured(d.x[0], d.rho, xs);
    const auto ref_d = problem.evaluate(values, snap.t, xs);
    c["rho_d"] = {xs, rho_d, ref_d.column("rho_d")};
    c["v_d"] = {xs, measured(d.x[0], d.v[0], xs), ref_d.column("v_d")};
    return c;
  });
  // What the velocity reconstruction's limiter exists to remove (the paper's Fig. 5): the gas
  // and dust velocities' overshoot above the exact post-shock plateau, and their total variation
  // beyond the exact profile's, both over |x| < 0.5 in units of the plateau velocity. A
  // monotone profile has neither; oscillations behind the shock show in both.
  s.extra_results = [compare = s.compare](const Snapshot& snap) {
    return velocity_oscillations(compare(snap), {"v_g", "v_d"});
  };
  return s;
}

std::vector<ParamSpec> dustyshock_params() {
  std::vector<ParamSpec> p = {
      integer("n", "400", "gas particles per unit length in the left (dense) state", 16, 10000000),
      choice("method", "twofluid", {"twofluid", "onefluid"},
             "dust method: gas and dust particles coupled by drag, or mixture particles with a "
             "dust fraction in the terminal-velocity approximation (errors rho_g, rho_d and v, "
             "the mixture velocity)"),
      number("gamma", "1.6666666666666667", "", "adiabatic index", 1.0, 1e3, true, false),
      positive("rhoL", "1", "density", "left gas density"),
      positive("rhoR", "0.125", "density", "right gas density"),
      positive("PL", "1", "pressure", "left pressure"),
      positive("PR", "0.1", "pressure", "right pressure"),
      positive("dtg", "1", "", "dust-to-gas ratio in both states"),
      integer("species", "1",
              "one-fluid: equal dust sub-species of the same grains sharing dtg (K_j = K/N)", 1,
              100),
      positive("K", "1000", "density/time", "drag coefficient"),
      choice("reconstruct", "mc", {"off", "linear", "mc"},
             "drag velocity reconstruction: none, unlimited, MC-limited"),
      choice("drag", "implicit", {"implicit", "explicit"},
             "drag update: stiff-safe (any dt) or explicit (dt < cdrag t_s)"),
      cdrag_spec(),
      number("alphau", "1", "", "artificial conductivity alpha_u (0 = off)", 0.0, 10.0),
      positive("tmax", "0.2", "time", "end time (<= 0.28)"),
      visc_eps_factor_param(),
      dust_energy_flux_param(),
      dust_variable_param(),
  };
  append(p, numerics_params("1", "2"));
  return p;
}

}  // namespace multigrain::scenes::detail
