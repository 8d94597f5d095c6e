// One-fluid (MULTIGRAIN) dust settling in a protoplanetary disc column (the paper's Figs. 2-3),
// against the analytic library's multi-species TVA PDE and single-grain front ODE.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <utility>

#include "multigrain/analytic/settling.hpp"
#include "scene_support.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

/// Dust settling (Price & Laibe 2015, MNRAS 451, 813, §4.5; Hutchison, Price & Laibe 2018,
/// MNRAS 476, 2186, §4.2): an isothermal gas column rho_g = rho_g0 exp(-z^2/2H^2) in vertical
/// gravity g = -Omega^2 z, with N grain sizes (log-spaced 0.1 µm to 1 mm by default, total
/// dust-to-gas ratio 0.01 split by MRN) carried as one-fluid dust fractions eps_j = dtg_j/(1 +
/// sum dtg), Epstein drag tau_j = rho_grain s_j/(rho v_th) with the TOTAL density rho (as the
/// analytic reference and Phantom). Code units: length H, time 1/Omega, density rho_g0 (so c_s
/// = 1); grain radii s_j/H and grain density rho_grain/rho_g0 carry the physical scales of the
/// disc (--R, --HR, --mstar, --rhog0). The mixture is placed as the gas column times (1 + sum
/// dtg) (the reference keeps the gas at scale height H; the mixture is 1 % heavier and settles
/// by that much, damped by viscosity). Errors: eps_j against the PDE reference at every particle
/// (|z| <= zmax H), and per species the settling front against the single-grain ODE.
SceneSetup settling(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = dimension_1_or_3(v, "settling");
  apply_numerics(v, phys);
  const analytic::SettlingDisc disc = analytic::settling_disc_from(v);
  disc.validate();
  const double H = disc.scale_height(), omega = disc.omega();
  phys.gas = Isothermal{1.0};
  phys.gravity = VerticalGravity{1.0};
  std::vector<double> sizes;
  for (double s_cm : disc.sizes_cm) sizes.push_back(s_cm / H);
  phys.dust = OneFluid{Epstein{sizes, disc.rho_grain / disc.rho_g0, false}};
  double dtg_total = 0.0;
  for (double d : disc.dtg) dtg_total += d;
  const double rho0 = 1.0 + dtg_total;  // midplane mixture density, code units
  const double zmax = disc.zmax;
  InitialState& st = s.state;
  const int zaxis =
      gaussian_column(phys, int(v.integer("n")), rho0, 1.0, zmax, v.number("Lxy"), st);
  const std::size_t np = st.size();
  for (double d : disc.dtg) st.eps.emplace_back(np, d / (1.0 + dtg_total));
  s.tmax = v.number("orbits") * 2 * kPi;
  s.coordinate = "z";
  for (std::size_t j = 0; j < disc.species(); ++j) {
    const double stokes_mid = disc.stopping_time(j, disc.rho_g0 * rho0) * omega;
    const double valid = stokes_mid >= 1.0 ? 0.0 : std::sqrt(2.0 * std::log(1.0 / stokes_mid));
    if (valid < zmax)
      s.warnings.push_back(fmt::format(
          "species {} ({:.3g} um): the terminal-velocity approximation fails above |z| = {:.2f} H "
          "(Stokes number tau Omega > 1 there; {:.2g} at the midplane)",
          j + 1, disc.sizes_cm[j] / 1e-4, valid, stokes_mid));
  }
  const std::size_t species = disc.species();
  // The reference column, integrated once per snapshot time it is asked for (15 orbits of the
  // default disc: ~0.5 s on 400 cells).
  s.set_compare([disc, H, omega, zaxis, species](const Snapshot& snap) {
    analytic::SettlingColumnSetup column_setup;
    column_setup.disc = disc;
    analytic::SettlingColumn column(column_setup);
    column.advance(snap.t / omega);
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
    return c;
  });
  // The settling front of each species: where eps_j, coming down from the depleted top, first
  // reaches half its initial value (linear between the two particles that bracket it, on each
  // side of the midplane, averaged), against the grain that started at the top (the single-grain
  // ODE), relative to the distance that grain has fallen. A species whose topmost particle is
  // still dusty has not yet left a particle spacing: its front is unresolved (0 in
  // front_resolved, the height that of the top particle).
  s.extra_results = [disc, H, omega, zaxis, species, dtg_total](const Snapshot& snap) {
    const analytic::SettlingFront front(disc);
    std::vector<double> relative(species), height(species), exact(species), resolved(species);
    for (std::size_t j = 0; j < species; ++j) {
      const double half = 0.5 * disc.dtg[j] / (1.0 + dtg_total);
      double sum = 0.0;
      bool all_resolved = true;
      for (const double side : {1.0, -1.0}) {
        std::vector<std::pair<double, double>> column;  // (height on this side, eps_j), top first
        for (std::size_t i = 0; i < snap.size(); ++i)
          if (side * snap.x[zaxis][i] >= 0)
            column.push_back({side * snap.x[zaxis][i], snap.eps[j][i]});
        std::sort(column.begin(), column.end(), std::greater<>());
        std::size_t k = 0;
        while (k < column.size() && column[k].second < half) ++k;
        if (k == 0 || k == column.size()) {
          all_resolved = all_resolved && k != 0;
          sum += column.empty() ? 0.0 : column[std::min(k, column.size() - 1)].first;
          continue;
        }
        const auto [z_in, eps_in] = column[k];        // still dusty
        const auto [z_out, eps_out] = column[k - 1];  // depleted, above it
        sum += z_in + (half - eps_in) * (z_out - z_in) / (eps_out - eps_in);
      }
      const double z_exact = front.front_height(j, snap.t / omega) / H;
      height[j] = 0.5 * sum;
      exact[j] = z_exact;
      resolved[j] = all_resolved ? 1.0 : 0.0;
      relative[j] = (height[j] - z_exact) / std::max(disc.zmax - z_exact, 1e-300);
    }
    // Where the terminal-velocity approximation holds: the Stokes number tau_j Omega of the
    // initial column below 1 (tau_j grows as 1/rho towards the top). Above that height the
    // one-fluid result, and the PDE reference that shares its approximation, are not physics.
    std::vector<double> valid_below(species);
    for (std::size_t j = 0; j < species; ++j) {
      const double stokes_mid = disc.stopping_time(j, disc.rho_g0 * (1.0 + dtg_total)) * omega;
      valid_below[j] = stokes_mid >= 1.0
                           ? 0.0
                           : std::min(disc.zmax, std::sqrt(2.0 * std::log(1.0 / stokes_mid)));
    }
    return std::map<std::string, std::vector<double>>{{"front_rel_error", relative},
                                                      {"front_height", height},
                                                      {"front_height_exact", exact},
                                                      {"front_resolved", resolved},
                                                      {"tva_valid_below", valid_below}};
  };
  return s;
}

std::vector<ParamSpec> settling_params() {
  std::vector<ParamSpec> p = analytic::settling_disc_param_specs();
  append(p, {
                integer("n", "200",
                        "1D: particles in the column; 3D: particles across x and y at the midplane",
                        8, 10000000),
                integer("dim", "1", "dimensions (1 or 3)", 1, 3),
                choice("method", "onefluid", {"onefluid"},
                       "dust method (MULTIGRAIN mixture particles)"),
                positive("Lxy", "0.5", "H", "3D: box width in x and y, in scale heights"),
                positive("orbits", "15", "2 pi/Omega", "end time in orbits at R"),
            });
  append(p, numerics_params("1", "2"));
  return p;
}

}  // namespace multigrain::scenes::detail
