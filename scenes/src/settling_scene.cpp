// One-fluid (MULTIGRAIN) dust settling in a protoplanetary disc column (the paper's Figs. 2-3),
// against the analytic library's multi-species TVA PDE and single-grain front ODE.
// Over 400 lines: one scene's set-up in the order it happens (the column, its relaxation, the
// dust placed to the mass, the TVA heights, the comparison, the diagnostics' wiring), each step
// with the measurement that chose it; the diagnostics themselves are settling_diagnostics.cpp,
// the reference settling_reference.hpp.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <utility>

#include "multigrain/analytic/settling.hpp"
#include "multigrain/scenes/settling_diagnostics.hpp"
#include "multigrain/solver/run.hpp"
#include "scene_support.hpp"
#include "settling_reference.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

namespace {

/// Quenched relaxation of the column with its dust frozen in place: the scene's physics run for
/// `duration` in segments of a twentieth of an orbit, every velocity set to zero after each, so
/// that the particles come to rest in the SPH column's own hydrostatic balance instead of
/// jostling out of the lattice they were placed on.
void relax_column(const Physics& phys, double duration, InitialState& st) {
  // The dust stays where it is (stopping times of 1e-30 / Omega: no drift) but weighs on the
  // gas: the column relaxes into the mixture's balance, P = cs^2 (1 - eps) rho.
  Physics gas = phys;
  auto frozen = std::get<OneFluid>(phys.dust);
  frozen.law = ConstTau{std::vector<double>(frozen.species(), 1e-30)};
  frozen.limit_flux = false;
  frozen.stopping_time_cap = std::numeric_limits<double>::infinity();
  gas.dust = frozen;
  const double segment = 2 * kPi / 20;
  for (double t = 0.0; t < duration * (1 - 1e-12); t += segment) {
    RunOptions opt;
    opt.tmax = std::min(segment, duration - t);
    const RunResult r = run(gas, st, opt);
    st.x = r.final.x;
    st.h = r.final.h;
    for (auto& v : st.v) std::fill(v.begin(), v.end(), 0.0);
  }
}

}  // namespace

/// Dust settling (Price & Laibe 2015, MNRAS 451, 813, §4.5; Hutchison, Price & Laibe 2018,
/// MNRAS 476, 2186, §4.2): an isothermal gas column rho_g = rho_g0 exp(-z^2/2H^2) in vertical
/// gravity g = -Omega^2 z, with N grain sizes (log-spaced 0.1 µm to 1 mm by default, total
/// dust-to-gas ratio 0.01 split by MRN) carried as one-fluid dust fractions eps_j = dtg_j/(1 +
/// sum dtg), Epstein drag tau_j = rho_grain s_j/(rho v_th) with the TOTAL density rho (as the
/// analytic reference and Phantom). Code units: length H, time 1/Omega, density rho_g0 (so c_s
/// = 1); grain radii s_j/H and grain density rho_grain/rho_g0 carry the physical scales of the
/// disc (--R, --HR, --mstar, --rhog0). The mixture starts in its own hydrostatic balance, as
/// the reference (analytic::SettlingMixtureColumn, the TVA PDE with the column's balance kept
/// as the dust moves). Errors: eps_j against that reference at every particle (|z| <= zmax H),
/// and per species the settling front against the reference's front.
SceneSetup settling(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = dimension_1_or_3(v, "settling");
  static_cast<void>(v.choice("method"));  // its one choice, one-fluid: a --method given applies
  apply_numerics(v, phys);
  const analytic::SettlingDisc disc = analytic::settling_disc_from(v);
  disc.validate();
  const double H = disc.scale_height(), omega = disc.omega();
  phys.gas = Isothermal{1.0};
  phys.gravity = VerticalGravity{1.0};
  std::vector<double> sizes;
  for (double s_cm : disc.sizes_cm) sizes.push_back(s_cm / H);
  // auto: the TVA cap in 1D, where it costs no steps over the flux limiter and leaves the
  // largest grains' front to the reference at any resolution; the flux limiter in 3D, where the
  // TVA cap lets the dust step fall at the thin top (1.6x the steps).
  const std::string& given_limit = v.choice("dust-flux-limit");
  const std::string limit = given_limit != "auto" ? given_limit : phys.dim == 1 ? "tva" : "on";
  OneFluid dust{Epstein{sizes, disc.rho_grain / disc.rho_g0, false}, limit == "on"};
  // tva: tau_j capped at 1/Omega (1 in code units), where the TVA stops holding.
  if (limit == "tva") dust.stopping_time_cap = 1.0;
  dust.normalise_moment = v.choice("dust-moment") == "normalised";
  dust.variable = dust_variable_of(v);
  // The scene's default flux is the eps variable's; the other variables have eq. 41's own,
  // unless --dust-flux is given with them (then the solver refuses it, naming the parameter).
  const std::string& flux = dust.variable == DustVariable::kEps || v.was_given("dust-flux")
                                ? v.choice("dust-flux")
                                : "mean";
  dust.dust_flux = flux == "donor"     ? DustFlux::kDonor
                   : flux == "limited" ? DustFlux::kLimited
                                       : DustFlux::kMean;
  phys.dust = dust;
  apply_dust_numerics(v, phys);
  double dtg_total = 0.0;
  for (double d : disc.dtg) dtg_total += d;
  const double zmax = disc.zmax;
  // The column starts in the mixture's hydrostatic balance, the reference's initial state
  // (analytic::SettlingMixtureColumn): the gas of the Gaussian rho_g0 exp(-z^2/2H^2) with the
  // dust-to-gas ratios dtg_j in the gas that lies below zmax H, the dust's weight borne by the
  // gas. Below the dust top this is a Gaussian of scale height H/sqrt(1 + dtg) (the top sits at
  // 2.988 H for the default 0.01), above it the gas tail. Placed as the gas Gaussian times (1 +
  // dtg), the column was out of balance by the dust's weight and contracted by that much
  // (-0.01 H at 2 H), settling the dust with it.
  const auto reference_at =
      std::make_shared<ReferenceAt>(disc, std::size_t(v.integer("reference-cells")));
  const analytic::SettlingMixtureColumn& initial = reference_at->initial();
  const double dust_top = initial.faces().back() / H;  // code units
  // The gas column reaches above the dust (--zgas): with vacuum right above the dust top it
  // would not be the reference's hydrostatic column, whose isothermal tail extends to infinity.
  // Truncated at the dust top it lacks 0.27 % of the column's mass and expands until it is a
  // lighter Gaussian again, every layer rising (+0.027 H at 2 H, +0.015 H at 1.7 H by mass
  // conservation; 3D, 8 across, measured +0.016 H at 1.6-1.8 H and +0.042 H at 2.0-2.2 H over
  // 15 orbits), and the dust rises with it: the 3D fronts sat +3 % (46 um) to +1.4 % (1 mm)
  // above the reference. One scale height more of gas (6e-5 of the mass missing) leaves a rise
  // of ~5e-4 H.
  double zgas = v.number("zgas");
  if (zgas == -1.0) zgas = zmax + 1.0;
  if (!(zgas >= zmax && zgas <= 10.0))
    throw ParameterError(fmt::format(
        "parameter --zgas: {} is neither -1 (the default: --zmax + 1) nor in [--zmax, 10] = [{}, "
        "10] (the gas column cannot end below the dust)",
        zgas, zmax));
  // -1: the dimension's default. 200 across a 3D column would be 8e6 particles.
  long resolution = v.integer("n");
  if (resolution != -1 && resolution < 8)
    throw ParameterError(fmt::format(
        "parameter --n: {} is neither -1 (the default) nor in [8, 10000000]", resolution));
  if (resolution == -1) resolution = phys.dim == 3 ? 8 : 200;
  InitialState& st = s.state;
  const double mass_unit = disc.rho_g0 * H;  // column mass in code units
  const int zaxis = stratified_column(
      phys, int(resolution),
      [&initial, H, mass_unit](double z) { return initial.mixture_mass_below(z * H) / mass_unit; },
      [&initial, H, &disc](double z) { return initial.mixture_density(z * H) / disc.rho_g0; }, zgas,
      phys.dim == 3 ? v.number("Lxy") : 0.0, st,  // --Lxy is the 3D box's
      phys.dim == 3 && v.choice("column") == "phantom");
  // Dust in |z| <= the dust top only, the gas above carrying none (for the relaxation; then
  // placed to the mass, below).
  const std::size_t np = st.size();
  for (double d : disc.dtg) {
    auto& eps = st.eps.emplace_back(np, d / (1.0 + dtg_total));
    for (std::size_t i = 0; i < np; ++i)
      if (std::abs(st.x[std::size_t(zaxis)][i]) > dust_top) eps[i] = 0.0;
  }
  // -1: the dimension's default. The 3D column's layers are not in the SPH column's own balance
  // and jostle (rms 0.03-0.07 H over 15 orbits at 1.6-2.7 H, 8 across), which carries the fronts
  // up and rebuilds the neighbour list twice as often. One orbit of relaxation (8 across, 15
  // orbits): 46 um front +3.5 -> +2.8 %, 1 mm +1.6 -> +1.1 %, 546 -> 281 list builds; Phantom's
  // case (16 across, half an orbit) eps L1 of the 562 um grains 7.6e-5 -> 5.9e-5, the two larger
  // equal, 2.4x fewer seconds per step. Longer relaxation lets the open top expand further
  // (5 orbits: 3 -> 3.5 H), and the largest grains' L1 at half an orbit doubles. The 1D column is
  // placed exactly (relaxing it moved its fronts by +0.2-0.5 %).
  double relax = v.number("relax");
  if (relax < 0 && relax != -1.0)
    throw ParameterError(
        fmt::format("parameter --relax: {} is neither -1 (the default) nor in [0, 100]", relax));
  if (relax < 0) relax = phys.dim == 3 ? 1.0 : 0.0;
  if (relax > 0) relax_column(phys, relax * 2 * kPi, st);
  // The dust top placed to the mass, on the column as it will start: the particles in order of
  // |z| (the two mirrored ones of a 1D height, or a 3D layer before any relaxation, together),
  // each holding its own mass of the column, and the dust in the reference's mixture mass below
  // its dust top exactly, the particles the top cuts carrying the dust of their share below
  // it. With the dust on the particles whose centres lie below the top it sat up to half a
  // particle's slab off (1D, 3200 particles: 0.017 H at the top, as much as the smallest
  // grains' fronts fall), and a relaxed 3D column carries its layers away from the heights it
  // was placed at.
  double above_dust = 0.0, above_full = 0.0;  // heights that part the top's particles (see
                                              // extra_results)
  {
    std::vector<std::size_t> order(np);
    std::iota(order.begin(), order.end(), std::size_t(0));
    const auto& zs = st.x[std::size_t(zaxis)];
    std::stable_sort(order.begin(), order.end(), [&zs](std::size_t a, std::size_t b) {
      return std::abs(zs[a]) < std::abs(zs[b]);
    });
    const double area = phys.dim == 3 ? (st.hi[0] - st.lo[0]) * (st.hi[1] - st.lo[1]) : 1.0;
    const double top_mass = 2.0 * initial.mixture_mass_below(dust_top * H) / mass_unit * area;
    double below = 0.0;
    std::size_t first_cut = np, last_dusty = 0;
    for (std::size_t g = 0; g < np;) {
      std::size_t end = g + 1;  // a group of equal |z| (to round-off)
      double group = st.m[order[g]];
      while (end < np && std::abs(zs[order[end]]) - std::abs(zs[order[g]]) <= 1e-12) {
        group += st.m[order[end]];
        ++end;
      }
      const double share = std::clamp((top_mass - below) / group, 0.0, 1.0);
      for (std::size_t k = g; k < end; ++k)
        for (std::size_t j = 0; j < st.eps.size(); ++j)
          st.eps[j][order[k]] = share * disc.dtg[j] / (1.0 + dtg_total);
      if (share < 1.0 && first_cut == np) first_cut = g;
      if (share > 0.0) last_dusty = end - 1;
      below += group;
      g = end;
    }
    // Halfway between a group and the next particle up (none: no height parts them).
    const auto halfway_up = [&](std::size_t k) {
      return k + 1 < np ? 0.5 * (std::abs(zs[order[k]]) + std::abs(zs[order[k + 1]]))
                        : std::numeric_limits<double>::infinity();
    };
    above_dust = halfway_up(last_dusty);
    above_full = first_cut == 0 ? 0.0 : halfway_up(first_cut - 1);
  }
  s.tmax = v.number("orbits") * 2 * kPi;
  if (const auto outputs = v.integer("outputs"); outputs > 0)
    s.output_every = s.tmax / double(outputs);
  reference_at->stop_every(s.output_every, omega);
  s.coordinate = "z";
  // Where each species' terminal-velocity approximation holds: below the height at which its
  // Stokes number tau_j Omega, with tau_j of the initial column's mixture density (a Gaussian of
  // scale height H/sqrt(1 + dtg) below the dust top), reaches 1. Above it the one-fluid result,
  // and the reference that shares the approximation, are not physics.
  std::vector<double> tva_valid(disc.species()), stokes_midplane(disc.species());
  for (std::size_t j = 0; j < disc.species(); ++j) {
    const auto stokes = [&](double z) {
      return disc.stopping_time(j, initial.mixture_density(z * H)) * omega;
    };
    stokes_midplane[j] = stokes(0.0);
    const double valid = tva_valid[j] = tva_valid_below(stokes, dust_top, zmax);
    if (valid < zmax)
      s.warnings.push_back(fmt::format(
          "species {} ({:.3g} um): the terminal-velocity approximation fails above |z| = {:.2f} H "
          "(Stokes number tau Omega > 1 there; {:.2g} at the midplane)",
          j + 1, disc.sizes_cm[j] / 1e-4, valid, stokes(0.0)));
  }
  const std::size_t species = disc.species();
  s.set_compare([disc, H, omega, zaxis, species, reference_at](const Snapshot& snap) {
    const auto reference = reference_at->at(snap.t / omega);
    const analytic::SettlingMixtureColumn& column = *reference;
    Comparisons c;
    for (std::size_t j = 0; j < species; ++j) {
      FieldComparison& f = c["eps" + std::to_string(j + 1)];
      for (std::size_t i = 0; i < snap.size(); ++i) {
        const double z = snap.x[zaxis][i];
        if (std::abs(z) > disc.zmax) continue;
        f.coordinate.push_back(z);
        f.simulated.push_back(snap.eps[j][i]);
        f.exact.push_back(column.eps(j, std::abs(z) * H));
      }
    }
    // The dust densities rho_d,j = eps_j rho (the paper's Fig. 3), in units of the midplane gas
    // density, against the reference's eps_j times its mixture density; only where the snapshot
    // holds densities (a CSV may not: its rho is 0).
    const bool densities =
        snap.rho.size() == snap.size() &&
        std::all_of(snap.rho.begin(), snap.rho.end(), [](double r) { return r > 0; });
    if (!densities) return c;
    FieldComparison& rho = c["rho"];
    for (std::size_t i = 0; i < snap.size(); ++i) {
      const double z = snap.x[zaxis][i];
      if (std::abs(z) > disc.zmax) continue;
      rho.coordinate.push_back(z);
      rho.simulated.push_back(snap.rho[i]);
      rho.exact.push_back(column.mixture_density(std::abs(z) * H) / disc.rho_g0);
    }
    for (std::size_t j = 0; j < species; ++j) {
      const FieldComparison& eps = c.at("eps" + std::to_string(j + 1));
      FieldComparison& f = c["rho_d" + std::to_string(j + 1)];
      f.coordinate = rho.coordinate;
      for (std::size_t k = 0; k < rho.coordinate.size(); ++k) {
        f.simulated.push_back(eps.simulated[k] * rho.simulated[k]);
        f.exact.push_back(eps.exact[k] * rho.exact[k]);
      }
    }
    return c;
  });
  // The settling front of each species: where eps_j, coming down from the depleted top, first
  // reaches half the height of the reference's jump there (its eps_j 0.05 H below its front: the
  // dust behind an Epstein front is concentrated above its initial value, up to twice, and a
  // threshold of half the initial value would sit low on a smoothed step, biasing the front
  // upwards by a fraction of the smoothing width), against the reference's own front (the same
  // crossing on the mixture column), relative to the distance that front has fallen from the
  // dust top. front_height_ode and front_rel_error_ode give the single-grain ODE's front (test
  // particles from zmax H in the gas Gaussian, no backreaction) and the error against it. In 1D,
  // linear between the two particles that bracket it, on each side of the midplane, averaged; a
  // species whose topmost particle is still dusty has not yet left a particle spacing: its front
  // is unresolved (0 in front_resolved, the height that of the top particle). In 3D the particles
  // of one height scatter in eps_j (a dusty particle whose neighbours have lost their dust keeps
  // it: the pair flux of eq. 41 is proportional to sin theta_a sin theta_b), so the front is
  // taken on the laterally averaged profile (lateral_dust_profile), and dust_above_front gives
  // the share of each species' dust above the reference front (zero in the exact solution; in
  // SPH the front's width and any stranded dust). front_spacing is the local particle spacing
  // (m/rho)^(1/dim) at the reference front, in H, and front_error_spacings and
  // front_fallen_spacings the front's error and the reference's fall in units of it: a front
  // is read to a fraction of a spacing, so its error relative to the fall can only be small once
  // the fall spans many spacings (the smallest grains that leave the top have fallen a few).
  const double layer_area = phys.dim == 3 ? (st.hi[0] - st.lo[0]) * (st.hi[1] - st.lo[1]) : 0.0;
  s.extra_results = [disc, H, omega, zaxis, species, dust_top, above_dust, above_full, layer_area,
                     reference_at, tva_valid, stokes_midplane](const Snapshot& snap) {
    const analytic::SettlingFront ode(disc);
    std::vector<double> relative(species), height(species), exact(species), resolved(species),
        above(species), ode_height(species), ode_relative(species), spacing(species),
        error_spacings(species), fallen_spacings(species);
    const LateralProfile profile =
        snap.dim == 3 ? lateral_dust_profile(snap, zaxis) : LateralProfile{};
    const auto reference = reference_at->at(snap.t / omega);
    for (std::size_t j = 0; j < species; ++j) {
      const double z_ode = ode.front_height(j, snap.t / omega) / H;
      const double z_exact = reference->front(j, z_ode * H, 0.05 * H) / H;
      const double half = 0.5 * reference->eps(j, std::max(z_exact - 0.05, 0.0) * H);
      above[j] = dust_share_above(snap, zaxis, j, z_exact);  // none in the exact solution
      exact[j] = z_exact;
      ode_height[j] = z_ode;
      const ColumnFront front = snap.dim == 3
                                    ? column_front_3d(profile, snap, zaxis, j, half, above_full)
                                    : column_front_1d(snap, zaxis, j, half, above_dust, above_full);
      height[j] = front.height;
      resolved[j] = front.resolved ? 1.0 : 0.0;
      // Relative to the fall; a front that has fallen less than 1e-6 H (the reference's, or the
      // test grain's, still at its top: a dust-laden column, whose t~_s -> 0, or a very early
      // output) has no measurable relative error: 0, and unresolved.
      constexpr double kNoFall = 1e-6;
      const double fall = dust_top - z_exact, ode_fall = disc.zmax - z_ode;
      if (fall < kNoFall) resolved[j] = 0.0;
      relative[j] = fall < kNoFall ? 0.0 : (height[j] - z_exact) / fall;
      ode_relative[j] = ode_fall < kNoFall ? 0.0 : (height[j] - z_ode) / ode_fall;
      spacing[j] = spacing_at(snap, zaxis, z_exact, layer_area);
      error_spacings[j] = (height[j] - z_exact) / spacing[j];
      fallen_spacings[j] = std::max(fall, 0.0) / spacing[j];
    }
    // The share of each species' dust that sits where its TVA does not hold (above
    // tva_valid_below): what of the comparison is the approximation's and not physics.
    std::vector<double> invalid_share(species, 0.0);
    for (std::size_t j = 0; j < species; ++j)
      if (tva_valid[j] < disc.zmax)
        invalid_share[j] = dust_share_above(snap, zaxis, j, tva_valid[j]);
    auto results =
        std::map<std::string, std::vector<double>>{{"front_rel_error", relative},
                                                   {"front_height", height},
                                                   {"front_height_exact", exact},
                                                   {"front_resolved", resolved},
                                                   {"dust_above_front", above},
                                                   {"tva_valid_below", tva_valid},
                                                   {"tva_invalid_dust_share", invalid_share},
                                                   {"stokes_midplane", stokes_midplane},
                                                   {"front_height_ode", ode_height},
                                                   {"front_rel_error_ode", ode_relative},
                                                   {"front_spacing", spacing},
                                                   {"front_error_spacings", error_spacings},
                                                   {"front_fallen_spacings", fallen_spacings}};
    return results;
  };
  // Each species' profile error against the reference in units of the reference's own peak
  // eps_j (L1 over the compared particles / max eps_j): what the figure shows, per species.
  // In 3D also eps_scatter, the rms scatter of eps_j about its laterally averaged profile in the
  // same unit: how unevenly the particles of one height carry their dust, which a laterally
  // averaged front hides. That average is over one height only (a kernel of h/4, support h/2,
  // narrower than the spacing between layers), so that a profile's own vertical change is not
  // counted as scatter.
  s.extra_results = [fronts = s.extra_results, compare = s.compare, zaxis](const Snapshot& snap) {
    auto out = fronts(snap);
    const Comparisons c = compare(snap);
    const LateralProfile one_height =
        snap.dim == 3 ? lateral_dust_profile(snap, zaxis, 0.25) : LateralProfile{};
    for (std::size_t j = 0;; ++j) {
      const auto it = c.find("eps" + std::to_string(j + 1));
      if (it == c.end()) break;
      const FieldComparison& f = it->second;
      const Norms n = error_norms(f.simulated, f.exact);
      double peak = 0.0;
      for (double e : f.exact) peak = std::max(peak, e);
      out["eps_error_of_peak"].push_back(n.count > 0 && peak > 0 ? n.L1 / peak : NAN);
      if (const auto rho_d = c.find("rho_d" + std::to_string(j + 1)); rho_d != c.end()) {
        // The same for rho_d,j = eps_j rho (Fig. 3's quantity).
        const Norms nd = error_norms(rho_d->second.simulated, rho_d->second.exact);
        double peak_d = 0.0;
        for (double e : rho_d->second.exact) peak_d = std::max(peak_d, e);
        out["rho_d_error_of_peak"].push_back(nd.count > 0 && peak_d > 0 ? nd.L1 / peak_d : NAN);
      }
      if (snap.dim != 3) continue;
      double sum = 0.0;
      for (std::size_t i = 0; i < f.simulated.size(); ++i) {
        const double d = f.simulated[i] - one_height.at(j, std::abs(f.coordinate[i]));
        sum += d * d;
      }
      const std::size_t count = f.simulated.size();
      out["eps_scatter"].push_back(count > 0 && peak > 0 ? std::sqrt(sum / double(count)) / peak
                                                         : NAN);
    }
    return out;
  };
  return s;
}

std::vector<ParamSpec> settling_params() {
  std::vector<ParamSpec> p = analytic::settling_disc_param_specs();
  append(
      p,
      {
          integer("n", "-1",
                  "1D: particles in the column (-1: 200); 3D: particles across x and y at the "
                  "midplane (-1: 8, the quick study's column, 2 554 particles)",
                  -1, 10000000),
          integer("dim", "1", "dimensions (1 or 3)", 1, 3),
          choice("method", "onefluid", {"onefluid"}, "dust method (MULTIGRAIN mixture particles)"),
          positive("Lxy", "0.5", "H", "3D: box width in x and y, in scale heights"),
          choice("column", "layers", {"layers", "phantom"},
                 "3D: the column's lattice: layers whose in-plane count follows the local "
                 "spacing (nearly isotropic), or Phantom's dustsettle column, one close-packed "
                 "lattice n across --Lxy in x, 24 layers deep in y, stretched in z (for a like-"
                 "for-like comparison: with --Lxy 2 --zgas 3 --kernel quintic --hfact 1 "
                 "--relax 0 and n = Phantom's npartx it is Phantom's set-up)"),
          number("zgas", "-1", "H",
                 "top of the gas column, in scale heights: the dust fills the gas that the "
                 "gas Gaussian holds below --zmax, the gas above it holds the column in the "
                 "hydrostatic balance of the reference (with none, the column expands and "
                 "lifts the dust fronts by ~0.03 H); -1 = --zmax + 1",
                 -1.0, 10.0),
          integer("reference-cells", "400",
                  "finite-volume cells of the reference column (analytic settling --nz) on [0, "
                  "--zmax]",
                  4, 1000000),
          positive("orbits", "15", "2 pi/Omega", "end time in orbits at R"),
          integer("outputs", "5",
                  "equally spaced times up to --orbits at which the JSON's \"outputs\" give "
                  "the errors and fronts (0: the end only)",
                  0, 1000),
          number("relax", "-1", "2 pi/Omega",
                 "quenched relaxation of the column with its dust frozen in place (velocities "
                 "zeroed every 1/20 orbit), in orbits; 0 = none, -1 = 1 in 3D and none in 1D",
                 -1.0, 100.0),
          dust_flux_limit_param("auto", true),
          // Normalised by default here: the plain operator's 2 % faster 1D drift put the
          // fronts of 46 um / 130 um / 360 um at -1.23 / -0.52 / -0.34 % (1D, 400, 15
          // orbits), normalised -0.16 / +0.13 / +0.14 %; 3D, 8 across, +1.24 / +0.61 /
          // -0.09 % against +1.15 / +0.62 / +0.04 %.
          dust_moment_param("normalised"),
          // eps with the limited donor cell by default here: the only flux whose 3D fronts
          // converge (46 / 130 / 360 um at 16 across +0.17 / +0.05 / +0.18 %; theta +1.33 /
          // +1.61 / +1.64 %, its particles of one height scattering in eps), at 8.7-10.5x Phantom's
          // speed per particle-step (benchmarks/README.md).
          dust_variable_param("eps"),
          choice("dust-flux", "limited", {"mean", "donor", "limited"},
                 "--variable eps: the pair flux, the capped arithmetic mean of eps t~_s (second "
                 "order), the donor cell's 2 eps t~_s of the particle the dust leaves (upwind, "
                 "first order: particle noise in eps decays) or the donor cell reconstructed to "
                 "the pair's midpoint with the donor's gradient, minmod-limited (second order "
                 "where smooth; the other variables take eq. 41's flux)"),
      });
  append(p, numerics_params("1", "2"));
  return p;
}

}  // namespace multigrain::scenes::detail
