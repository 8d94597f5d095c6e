// Two-fluid dust scene dustyshock (1D) against the perfect-coupling Riemann solution.
#include <fmt/format.h>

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
  phys.dim = 1;
  apply_numerics(v, phys);
  const double gamma = v.number("gamma");
  phys.gas = Adiabatic{gamma};
  if (v.number("alphau") > 0) phys.conductivity = Conductivity{v.number("alphau")};
  phys.drag_factor = v.number("cdrag");
  const double rhoL = v.number("rhoL"), rhoR = v.number("rhoR"), PL = v.number("PL"),
               PR = v.number("PR"), dtg = v.number("dtg"), K = v.number("K");
  const TwoFluid model = two_fluid_model(v, {K});
  phys.dust = model;
  const int n = int(v.integer("n"));
  const double dxL = 1.0 / n, m = rhoL * dxL, dxR = m / rhoR;
  const int nR = int(std::lround(1.0 / dxR));
  if (std::abs(nR * dxR - 1.0) > 1e-9)
    throw ParameterError(fmt::format(
        "parameter --n: {} gives a non-integer number of right-state particles ({}); choose n "
        "a multiple of rhoL/rhoR = {}",
        n, 1.0 / dxR, rhoL / rhoR));
  InitialState& st = s.state;
  st.dim = 1;
  st.lo = {-1, 0, 0};
  st.hi = {1, 0, 0};
  st.periodic = {true, false, false};
  InitialState::Phase dust;
  for (int i = 0; i < n; ++i) {
    st.x[0].push_back(-1.0 + (i + 0.5) * dxL);
    dust.x[0].push_back(-1.0 + (i + 1.0) * dxL - (i + 1 == n ? 0.5 * dxL : 0.0));
  }
  for (int i = 0; i < nR; ++i) {
    st.x[0].push_back((i + 0.5) * dxR);
    dust.x[0].push_back((i + 1.0) * dxR - (i + 1 == nR ? 0.5 * dxR : 0.0));
  }
  const std::size_t np = st.x[0].size();
  st.m.assign(np, m);
  st.v[0].assign(np, 0.0);
  st.h.resize(np);
  st.u.resize(np);
  dust.m.assign(np, dtg * m);
  dust.v[0].assign(np, 0.0);
  dust.h.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    const bool left = st.x[0][i] < 0;
    const double rho = left ? rhoL : rhoR, P = left ? PL : PR;
    st.h[i] = initial_h(phys, m, rho);
    st.u[i] = P / ((gamma - 1) * rho);
    dust.h[i] = st.h[i];
  }
  st.dust_phases.push_back(std::move(dust));
  s.tmax = v.number("tmax");
  if (s.tmax > 0.28 * std::sqrt(1.4 / gamma))
    throw ParameterError(
        "parameter --tmax: must be <= 0.28 (waves from the periodic image reach the measured "
        "region later)");
  if (model.integration == DragIntegration::kExplicit) {
    const double ts = std::min(rhoR, rhoL) * dtg / (K * (1 + dtg));
    const double steps = s.tmax / (phys.drag_factor * ts);
    if (steps > 1e6)
      throw ParameterError(fmt::format(
          "parameter --drag: explicit drag needs dt <= {} t_s = {:.3g}, about {:.2g} steps; use "
          "--drag implicit",
          phys.drag_factor, phys.drag_factor * ts, steps));
  }
  std::map<std::string, std::string> exact_params;
  const auto text = v.as_text();
  for (const char* name : {"gamma", "rhoL", "rhoR", "PL", "PR", "dtg"})
    exact_params[name] = text.at(name);
  s.errors = [exact_params](const Snapshot& snap) {
    const auto& problem = analytic::find_problem("dustyshock");
    const auto values = ParamValues::parse(problem.params, exact_params);
    std::map<std::string, Norms> e;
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
    e["rho_g"] = error_norms(rho, ref.column("rho_g"));
    e["v_g"] = error_norms(measured(snap.x[0], snap.v[0], xs), ref.column("v_g"));
    const auto& d = snap.dust_phases[0];
    const auto rho_d = measured(d.x[0], d.rho, xs);
    const auto ref_d = problem.evaluate(values, snap.t, xs);
    e["rho_d"] = error_norms(rho_d, ref_d.column("rho_d"));
    e["v_d"] = error_norms(measured(d.x[0], d.v[0], xs), ref_d.column("v_d"));
    return e;
  };
  return s;
}

std::vector<ParamSpec> dustyshock_params() {
  std::vector<ParamSpec> p = {
      integer("n", "400", "gas particles per unit length in the left (dense) state", 16, 10000000),
      choice("method", "twofluid", {"twofluid"},
             "dust method (the one-fluid shock comes with the MULTIGRAIN scenes)"),
      number("gamma", "1.6666666666666667", "", "adiabatic index", 1.0, 1e3, true, false),
      positive("rhoL", "1", "density", "left gas density"),
      positive("rhoR", "0.125", "density", "right gas density"),
      positive("PL", "1", "pressure", "left pressure"),
      positive("PR", "0.1", "pressure", "right pressure"),
      positive("dtg", "1", "", "dust-to-gas ratio in both states"),
      positive("K", "1000", "density/time", "drag coefficient"),
      choice("reconstruct", "mc", {"off", "linear", "mc"},
             "drag velocity reconstruction: none, unlimited, MC-limited"),
      choice("drag", "implicit", {"implicit", "explicit"},
             "drag update: stiff-safe (any dt) or explicit (dt < cdrag t_s)"),
      number("cdrag", "0.9", "", "explicit drag: dt <= cdrag min t_s", 0.0, 1.0, true, false),
      number("alphau", "1", "", "artificial conductivity alpha_u (0 = off)", 0.0, 10.0),
      positive("tmax", "0.2", "time", "end time (<= 0.28)"),
  };
  append(p, numerics_params("1", "2"));
  return p;
}

}  // namespace multigrain::scenes::detail
