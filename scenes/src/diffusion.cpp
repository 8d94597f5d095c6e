// One-fluid dust diffusion with fixed particles, against the Barenblatt solution.
#include "scene_support.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "multigrain/analytic/diffusion.hpp"
#include "multigrain/solver/lattice.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

/// Dust diffusion with one-fluid dust (Price & Laibe 2015, MNRAS 451, 813, §4.2; Phantom's
/// test): particles held fixed on a cubic lattice of uniform density, isothermal gas, constant
/// t_s, eps(r, 0) = eps0 (1 - r^2/r_c^2)_+ about the box centre; the exact solution is the
/// Barenblatt profile of the analytic problem of the same name. With --species N the dust is
/// split into N equal sub-species with the same t~_s each (physics.md §4: the sum must then
/// equal the one-species result).
SceneSetup diffusion(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = int(v.integer("dim"));
  apply_numerics(v, phys);
  analytic::DiffusionSetup exact_setup;
  exact_setup.dim = phys.dim;
  exact_setup.eps0 = v.number("eps");
  exact_setup.rc = v.number("rc");
  exact_setup.ts = v.number("ts");
  exact_setup.cs = v.number("cs");
  const analytic::DustDiffusion exact(exact_setup);
  phys.gas = Isothermal{exact_setup.cs};
  phys.viscosity.reset();  // nothing moves
  phys.fixed_particles = true;
  const auto species = std::size_t(v.integer("species"));
  OneFluid dust{ConstTs{std::vector<double>(species, exact_setup.ts)},
                v.choice("dust-flux-limit") == "on"};
  dust.normalise_moment = v.choice("dust-moment") == "normalised";
  dust.variable = dust_variable_of(v);
  phys.dust = dust;
  apply_dust_numerics(v, phys);
  const double L = v.number("L");
  s.tmax = v.number("tmax");
  if (exact.front(s.tmax) >= 0.5 * L)
    throw ParameterError(fmt::format(
        "parameter --tmax: the dusty region reaches the box edge (radius {:.3g} >= L/2 = {:.3g}) "
        "before t = {}; use a larger --L or a smaller --tmax",
        exact.front(s.tmax), 0.5 * L, s.tmax));
  const int n = int(v.integer("n"));
  const double dx = L / n;
  const auto lattice =
      make_lattice(phys.dim, LatticeKind::kCubic, {n, n, n}, dx, {-0.5 * L, -0.5 * L, -0.5 * L});
  InitialState& st = s.state;
  st.dim = phys.dim;
  st.lo = lattice.lo;
  st.hi = lattice.hi;
  st.periodic = {true, true, true};
  st.x = lattice.x;
  const std::size_t np = st.x[0].size();
  const double rho0 = 1.0;
  st.m.assign(np, rho0 * std::pow(dx, phys.dim));
  st.h.assign(np, initial_h(phys, st.m[0], rho0));
  for (int d = 0; d < phys.dim; ++d) st.v[d].assign(np, 0.0);
  st.eps.assign(species, std::vector<double>(np));
  for (std::size_t i = 0; i < np; ++i) {
    double r2 = 0.0;
    for (int d = 0; d < phys.dim; ++d) r2 += st.x[d][i] * st.x[d][i];
    const double eps = exact.eps(0.0, std::sqrt(r2));
    for (std::size_t j = 0; j < species; ++j) st.eps[j][i] = eps / double(species);
  }
  s.coordinate = "r";
  s.set_compare([exact, species](const Snapshot& snap) {
    std::vector<double> radius(snap.size()), total(snap.size(), 0.0), reference(snap.size());
    for (std::size_t i = 0; i < snap.size(); ++i) {
      double r2 = 0.0;
      for (int d = 0; d < snap.dim; ++d) r2 += snap.x[d][i] * snap.x[d][i];
      radius[i] = std::sqrt(r2);
      reference[i] = exact.eps(snap.t, radius[i]);
      for (std::size_t j = 0; j < species; ++j) total[i] += snap.eps[j][i];
    }
    Comparisons c;
    c["eps"] = {radius, total, reference};
    // Phantom's norm for this test (its dustydiffuse check): the error over the particles where
    // the exact eps > 0 only; its L2 is the rms Phantom prints (docs/peers.md).
    FieldComparison& support = c["eps_support"];
    for (std::size_t i = 0; i < snap.size(); ++i)
      if (reference[i] > 0.0) {
        support.coordinate.push_back(radius[i]);
        support.simulated.push_back(total[i]);
        support.exact.push_back(reference[i]);
      }
    if (species > 1) {
      std::vector<double> share(reference);
      for (double& x : share) x /= double(species);
      for (std::size_t j = 0; j < species; ++j)
        c["eps" + std::to_string(j + 1)] = {radius, snap.eps[j], share};
    }
    return c;
  });
  return s;
}

std::vector<ParamSpec> diffusion_params() {
  std::vector<ParamSpec> p = {
      integer("n", "40", "particles per box side", 8, 100000),
      integer("dim", "3", "dimensions", 1, 3),
      positive("L", "1.25", "length", "box side (the box is centred on the dusty region)"),
      number("eps", "0.1", "", "central dust fraction eps0 at t = 0", 0.0, 1.0, true, true),
      positive("rc", "0.25", "length", "initial radius of the dusty region"),
      positive("ts", "0.1", "time", "stopping time t_s (constant)"),
      positive("cs", "1", "velocity", "sound speed"),
      integer("species", "1", "number of equal dust sub-species sharing eps", 1, 100),
      positive("tmax", "10", "time", "end time"),
      dust_flux_limit_param("off"),
      dust_moment_param(),
      dust_variable_param(),
  };
  append(p, numerics_params("0", "0"));
  return p;
}

}  // namespace multigrain::scenes::detail
