// Dust scene dustyshock-steady (1D, two-fluid): the steady finite-drag J-shock of Benitez-Llambay
// et al. (2019, ApJS 241, 25, §4.3) grown from two colliding streams, against the analytic
// library's dustyshock-drag.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "multigrain/analytic/dustyshock_drag.hpp"
#include "multigrain/analytic/problem.hpp"
#include "scene_support.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

namespace {

/// The shock-frame distance behind the gas jump at which every dust species has relaxed to
/// within `fraction` of the velocity jump v0 - v_f: the extent of the drag's relaxation zone.
double relaxation_length(const analytic::DustyShockDrag& shock, double fraction) {
  const double jump = shock.v0() - shock.v_final();
  // The longest scale J_d,j/K_j, times a generous multiple, bounds the search.
  double scale = 0.0;
  for (std::size_t j = 0; j < shock.species(); ++j)
    scale = std::max(scale, shock.dust_flux(j) / shock.setup().K[j]);
  std::vector<double> xi(2001);
  for (std::size_t i = 0; i < xi.size(); ++i) xi[i] = 40.0 * scale * double(i) / 2000.0;
  const auto v = shock.shock_frame_velocities(xi);
  for (std::size_t i = 0; i < xi.size(); ++i) {
    bool relaxed = true;
    for (std::size_t k = 0; k < v[i].size(); ++k)
      relaxed = relaxed && std::abs(v[i][k] - shock.v_final()) <= fraction * jump;
    if (relaxed) return xi[i];
  }
  return xi.back();
}

}  // namespace

/// The steady dusty shock: two uniform streams of gas and N dust phases (all at one velocity,
/// dust-to-gas ratios rhod_j/rhog) meet head on in a periodic box [-L, L), left half moving +u,
/// right half -u. Symmetry makes x = 0 a wall: the gas shocks at once, each dust
/// phase decelerates over its stopping length, and the structure relaxes to the steady J-shock
/// of the analytic dustyshock-drag, moving away from the wall at the far-downstream speed v_f
/// with the post-shock state at rest (its frame "downstream"). u = v0 - v_f for the shock-frame
/// Mach number --mach. The jump's position is measured (the gas velocity's crossing of the
/// jump's midpoint, ahead of the left wall) since the start-up shifts it by an amount no steady
/// solution predicts; the profile is then compared, per species, over a window from a quarter
/// of the relaxation zone upstream to its end (every dust velocity within 1 % of the jump).
SceneSetup dustyshock_steady(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = 1;
  apply_numerics(v, phys);
  const double cs = v.number("cs");
  phys.gas = Isothermal{cs};
  const double rho_g = v.number("rhog");
  const std::size_t phases = phase_count(v, {"rhod", "K"});
  const auto rho_d = species_list(v, "rhod", phases);
  const auto K = species_list(v, "K", phases);
  phys.dust = two_fluid_model(v, K);
  apply_dust_numerics(v, phys);

  analytic::DustyShockDragSetup exact;
  exact.cs = cs;
  exact.mach = v.number("mach");
  exact.rho_g = rho_g;
  exact.rho_d = rho_d;
  exact.K = K;
  exact.frame = analytic::ShockFrame::kDownstream;
  const analytic::DustyShockDrag shock(exact);
  const double inflow = shock.v0() - shock.v_final();
  const double vf = shock.v_final();
  const double zone = relaxation_length(shock, 0.01), upstream = 0.25 * zone;

  const double L = v.number("L");
  s.tmax = v.number("tmax");
  // The window must sit behind a shock that has moved 3.5 zones from its wall: the start-up
  // leaves its own state there, and the dust that crossed the shock while it formed takes that
  // long to leave the window (at 2 zones the window's far end is still 0.5 % off at any n), and
  // ahead of it the inflow must remain: at x = +-L the streams move apart, and the rarefaction
  // between them eats into each at u + c_s.
  const double distance = vf * s.tmax;
  if (distance < 3.5 * zone)
    throw ParameterError(fmt::format(
        "parameter --tmax: {} lets the shock move {:.3g} from the wall, less than 3.5 relaxation "
        "zones ({:.3g}): the compared profile would hold the start-up; use --tmax >= {:.3g}",
        s.tmax, distance, 3.5 * zone, 3.5 * zone / vf));
  const double eaten = (inflow + cs) * s.tmax, inflow_left = L - eaten - distance;
  if (inflow_left < 2 * upstream)
    throw ParameterError(fmt::format(
        "parameter --L: {} leaves {:.3g} of undisturbed inflow ahead of the shock at t = {} (the "
        "rarefaction from the far end takes {:.3g}), less than {:.3g}; use --L >= {:.3g}",
        L, inflow_left, s.tmax, eaten, 2 * upstream, eaten + distance + 2 * upstream));

  const int n = int(v.integer("n"));
  const double dx = 1.0 / n;
  const auto per_half = long(std::lround(L * n));
  if (std::abs(double(per_half) * dx - L) > 1e-9 * L)
    throw ParameterError(fmt::format(
        "parameter --L: {} is not a whole number of spacings 1/n = {} (choose L n an integer)", L,
        dx));
  InitialState& st = s.state;
  st.dim = 1;
  st.lo = {-L, 0, 0};
  st.hi = {L, 0, 0};
  st.periodic = {true, false, false};
  std::vector<double> x, vel;
  for (long i = per_half - 1; i >= 0; --i) {
    x.push_back(-(double(i) + 0.5) * dx);
    vel.push_back(inflow);
  }
  for (long i = 0; i < per_half; ++i) {
    x.push_back((double(i) + 0.5) * dx);
    vel.push_back(-inflow);
  }
  st.x[0] = x;
  st.v[0] = vel;
  st.m.assign(x.size(), rho_g * dx);
  st.h.assign(x.size(), initial_h(phys, rho_g * dx, rho_g));
  for (std::size_t j = 0; j < phases; ++j) {
    // Each dust phase on the gas lattice: the streams' arrangement is lost behind the shock.
    InitialState::Phase dust;
    dust.x[0] = x;
    dust.v[0] = vel;
    dust.m.assign(x.size(), rho_d[j] * dx);
    dust.h.assign(x.size(), initial_h(phys, rho_d[j] * dx, rho_d[j]));
    st.dust_phases.push_back(std::move(dust));
  }
  refuse_endless_explicit_drag(phys, min_stopping_time(rho_g, rho_d, K), s.tmax);

  // The gas jump ahead of the left wall: scanning from the middle of the inflow towards the
  // wall, where v_g first falls below the midpoint of its jump (linear between particles).
  auto jump_position = [L, shock](const Snapshot& snap) {
    const double mid = 0.5 * (shock.v0() + shock.v1()) - shock.v_final();
    std::vector<std::size_t> order(snap.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return snap.x[0][a] < snap.x[0][b]; });
    for (std::size_t k = 1; k < order.size(); ++k) {
      const double xa = snap.x[0][order[k - 1]], xb = snap.x[0][order[k]];
      if (xa < -0.5 * L || xb >= 0) continue;
      const double va = snap.v[0][order[k - 1]], vb = snap.v[0][order[k]];
      if (va >= mid && vb < mid) return xa + (va - mid) / (va - vb) * (xb - xa);
    }
    return double(NAN);
  };
  s.set_compare([shock, exact, jump_position, zone, upstream](const Snapshot& snap) {
    const double xs = jump_position(snap);
    Comparisons c;
    if (!std::isfinite(xs)) return c;  // no jump yet (t = 0): nothing compared, no pass
    analytic::DustyShockDragSetup placed = exact;
    placed.x0 = xs + shock.frame_velocity() * snap.t;  // the jump where it was measured
    const analytic::DustyShockDrag at(placed);
    const std::size_t species = shock.species();
    auto inside = [&](const std::vector<double>& px, const std::vector<double>& field,
                      std::vector<double>& xs_out) {
      std::vector<double> out;
      xs_out.clear();
      for (std::size_t i = 0; i < px.size(); ++i)
        if (px[i] >= xs - upstream && px[i] <= xs + zone) {
          xs_out.push_back(px[i]);
          out.push_back(field[i]);
        }
      return out;
    };
    std::vector<double> where;
    const auto rho = inside(snap.x[0], snap.rho, where);
    const auto vg = inside(snap.x[0], snap.v[0], where);
    const auto ref = at.evaluate(snap.t, where);
    c["rho_g"] = {where, rho, ref.column("rho_g")};
    c["v_g"] = {where, vg, ref.column("v_g")};
    for (std::size_t j = 0; j < species; ++j) {
      const auto& d = snap.dust_phases[j];
      const auto rd = inside(d.x[0], d.rho, where);
      const auto vd = inside(d.x[0], d.v[0], where);
      const auto ref_d = at.evaluate(snap.t, where);
      const auto rho_name = analytic::species_column("rho_d", j, species),
                 v_name = analytic::species_column("v_d", j, species);
      c[rho_name] = {where, rd, ref_d.column(rho_name)};
      c[v_name] = {where, vd, ref_d.column(v_name)};
    }
    return c;
  });
  // Where the jump stands against the steady solution started at the wall at t = 0: the
  // start-up's shift (the gas shocks before the dust has slowed), reported, not judged.
  s.extra_results = [jump_position, shock, zone](const Snapshot& snap) {
    std::map<std::string, std::vector<double>> out;
    out["shock_offset"] = {jump_position(snap) - shock.shock_position(snap.t)};
    out["relaxation_zone"] = {zone};
    return out;
  };
  return s;
}

std::vector<ParamSpec> dustyshock_steady_params() {
  std::vector<ParamSpec> p = {
      integer("n", "48", "particles per unit length in the inflow (gas; each dust phase the same)",
              8, 10000000),
      positive("cs", "1", "velocity", "isothermal sound speed"),
      number("mach", "1.5", "", "shock-frame upstream Mach number v0/cs (> 1)", 1.0, 1e3, true,
             false),
      positive("rhog", "1", "density", "inflow gas density"),
      list(positive("rhod", "0.125,0.125", "density", "inflow dust density per phase")),
      list(positive("K", "2.5,5", "density/time", "drag coefficient per phase (constant K)")),
      integer("species", "0",
              "number of dust phases (0: from the longest per-phase list; lists of one value "
              "are used for every phase)",
              0, 100),
      positive("L", "8", "length", "half-length of the periodic box: each stream's length"),
      positive("tmax", "2.8", "time",
               "end time (the shock must have moved 3.5 relaxation zones from its wall)"),
      choice("reconstruct", "mc", {"off", "linear", "mc"},
             "drag velocity reconstruction: none, unlimited, MC-limited"),
      choice("drag", "implicit", {"implicit", "explicit"},
             "drag update: stiff-safe (any dt) or explicit (dt < cdrag t_s)"),
      cdrag_spec(),
  };
  append(p, numerics_params("1", "2"));
  return p;
}

}  // namespace multigrain::scenes::detail
