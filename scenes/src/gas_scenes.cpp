// Gas scenes: soundwave (1D/3D), sod (1D), settling-gas hydrostatic column (1D/3D).
#include "scene_support.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "multigrain/analytic/problem.hpp"
#include "multigrain/analytic/soundwave.hpp"
#include "multigrain/solver/lattice.hpp"

namespace multigrain::scenes::detail {

using namespace multigrain::solver;

// ---- soundwave ------------------------------------------------------------------------------

SceneSetup soundwave(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = dimension_1_or_3(v, "soundwave");
  apply_numerics(v, phys);
  analytic::SoundWaveSetup wave;
  wave.rho = v.number("rhog");
  wave.cs = v.number("cs");
  wave.adiabatic = v.choice("eos") == "adiabatic";
  if (wave.adiabatic) wave.gamma = v.number("gamma");
  wave.L = v.number("L");
  wave.amp = v.number("amp");
  if (wave.adiabatic)
    phys.gas = Adiabatic{wave.gamma};
  else
    phys.gas = Isothermal{wave.cs};
  const int n = int(v.integer("n"));
  const double dx = wave.L / n;
  const auto lattice = wave_lattice(v, phys.dim, n, dx);
  const double bias =
      lattice_density_bias(phys.kernel, phys.dim, phys.hfact, lattice.x, lattice.lo, lattice.hi);
  InitialState& st = s.state;
  st.dim = phys.dim;
  st.lo = lattice.lo;
  st.hi = lattice.hi;
  st.periodic = {true, true, true};
  st.x = lattice.x;
  // rho = rho0 (1 + A sin kx): mass coordinate M(x) = rho0 (x + A (1 - cos kx)/k).
  const double k = 2 * kPi / wave.L, A = wave.amp, rho0 = wave.rho;
  stretch_map(
      st.x[0], 0.0, wave.L, [&](double x) { return rho0 * (x + A * (1 - std::cos(k * x)) / k); },
      [&](double x) { return rho0 * (1 + A * std::sin(k * x)); });
  const std::size_t np = st.x[0].size();
  double volume = 1.0;
  for (int d = 0; d < phys.dim; ++d) volume *= lattice.hi[d] - lattice.lo[d];
  const double volume_per_particle = volume / double(np);
  st.m.assign(np, rho0 * volume_per_particle);
  for (int d = 0; d < phys.dim; ++d) st.v[d].assign(np, 0.0);
  st.h.resize(np);
  const double g = wave.gamma, u0 = wave.cs * wave.cs / (g * (g - 1.0));
  if (wave.adiabatic) st.u.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    const double sn = A * std::sin(k * st.x[0][i]);
    st.v[0][i] = wave.cs * sn;
    st.h[i] = initial_h(phys, st.m[i], rho0 * (1 + sn));
    if (wave.adiabatic) st.u[i] = u0 * (1 + (g - 1) * sn);
  }
  s.tmax = v.number("tmax");
  // The density is compared as a perturbation (compare_unbiased): the unperturbed lattice's own
  // SPH density differs from rho0 by far more than the wave's amplitude in 3D (2e-3 for the
  // close-packed lattice), and is reported as the offset.
  s.set_compare([wave, bias](const Snapshot& snap) {
    analytic::SoundWave exact(wave);
    const auto ref = exact.evaluate(snap.t, snap.x[0]);
    Comparisons c;
    c["v_g"] = {snap.x[0], snap.v[0], ref.column("v_g")};
    c["rho_g"] = compare_unbiased(snap.x[0], snap.rho, ref.column("rho_g"), bias);
    return c;
  });
  return s;
}

std::vector<ParamSpec> soundwave_params() {
  std::vector<ParamSpec> p = {
      integer("n", "64", "particles per wavelength (per unit length / L)", 8, 10000000),
      integer("dim", "1", "dimensions (1 or 3)", 1, 3),
      integer("ny", "8", "3D: particles across y and z (rows and layers)", 6, 1000),
      choice("lattice", "cubic", {"cubic", "close"},
             "3D lattice: cubic, or close-packed (fcc; needs even --ny)"),
      positive("rhog", "1", "density", "background gas density"),
      positive("cs", "1", "velocity", "sound speed"),
      choice("eos", "isothermal", {"isothermal", "adiabatic"}, "gas equation of state"),
      number("gamma", "1.6666666666666667", "", "adiabatic index", 1.0, 1e3, true, false),
      positive("L", "1", "length", "wavelength = box length"),
      number("amp", "1e-4", "", "relative density amplitude", 0.0, 0.5, false, false),
      positive("tmax", "1", "time", "end time"),
  };
  // A linear wave has no shocks: viscosity off unless asked for.
  append(p, numerics_params("0", "0"));
  return p;
}

// ---- sod --------------------------------------------------------------------------------------

SceneSetup sod(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  s.tmax = shock_tube_physics(v, phys);
  const double gamma = v.number("gamma");
  const double rhoL = v.number("rhoL"), rhoR = v.number("rhoR");
  const double PL = v.number("PL"), PR = v.number("PR");
  shock_tube_gas(v, phys, s.state);
  std::map<std::string, std::string> exact_params = {{"gamma", fmt::format("{}", gamma)},
                                                     {"rhoL", fmt::format("{}", rhoL)},
                                                     {"rhoR", fmt::format("{}", rhoR)},
                                                     {"PL", fmt::format("{}", PL)},
                                                     {"PR", fmt::format("{}", PR)}};
  s.set_compare([exact_params](const Snapshot& snap) {
    const auto& problem = analytic::find_problem("sod");
    const auto values = ParamValues::parse(problem.params, exact_params);
    std::vector<double> xs, rho, vx, u;
    for (std::size_t i = 0; i < snap.size(); ++i)
      if (std::abs(snap.x[0][i]) < 0.5) {
        xs.push_back(snap.x[0][i]);
        rho.push_back(snap.rho[i]);
        vx.push_back(snap.v[0][i]);
        u.push_back(snap.u[i]);
      }
    const auto ref = problem.evaluate(values, snap.t, xs);
    Comparisons c;
    c["rho_g"] = {xs, rho, ref.column("rho_g")};
    c["v_g"] = {xs, vx, ref.column("v_g")};
    c["u_g"] = {xs, u, ref.column("u_g")};
    return c;
  });
  // The post-shock ringing that the artificial viscosity exists to damp.
  s.extra_results = [compare = s.compare](const Snapshot& snap) {
    return velocity_oscillations(compare(snap), {"v_g"});
  };
  return s;
}

std::vector<ParamSpec> sod_params() {
  std::vector<ParamSpec> p = {
      integer("n", "400", "particles per unit length in the left (dense) state", 16, 10000000),
      number("gamma", "1.4", "", "adiabatic index", 1.0, 1e3, true, false),
      positive("rhoL", "1", "density", "left density"),
      positive("rhoR", "0.125", "density", "right density"),
      positive("PL", "1", "pressure", "left pressure"),
      positive("PR", "0.1", "pressure", "right pressure"),
      positive("tmax", "0.2", "time", "end time (<= 0.28)"),
      number("alphau", "1", "", "artificial conductivity alpha_u (0 = off)", 0.0, 10.0),
  };
  append(p, numerics_params("1", "2"));
  return p;
}

// ---- settling-gas -------------------------------------------------------------------------------

SceneSetup settling_gas(const ParamValues& v) {
  SceneSetup s;
  Physics& phys = s.physics;
  phys.dim = dimension_1_or_3(v, "settling-gas");
  apply_numerics(v, phys);
  const double cs = v.number("cs"), omega = v.number("Omega"), rho0 = v.number("rhog");
  const double H = cs / omega, zmax = v.number("zmax") * H;
  phys.gas = Isothermal{cs};
  phys.gravity = VerticalGravity{omega};
  const int n = int(v.integer("n"));
  InitialState& st = s.state;
  st.dim = phys.dim;
  // Gaussian column rho = rho0 exp(-z^2/2H^2) (the paper's eq. 43) on [-zmax, zmax].
  const int zaxis = gaussian_column(phys, n, rho0, H, zmax, v.number("Lxy") * H, st);
  auto density = [rho0, H](double z) { return rho0 * std::exp(-z * z / (2 * H * H)); };
  s.tmax = v.number("orbits") * 2 * kPi / omega;
  const double zcheck = v.number("zcheck") * H;
  s.coordinate = "z";
  s.set_compare([=](const Snapshot& snap) {
    std::vector<double> zs, rho, rho_exact, vz, zero;
    for (std::size_t i = 0; i < snap.size(); ++i) {
      const double z = snap.x[zaxis][i];
      if (std::abs(z) > zcheck) continue;
      zs.push_back(z);
      rho.push_back(snap.rho[i] / rho0);
      rho_exact.push_back(density(z) / rho0);
      vz.push_back(snap.v[zaxis][i] / cs);
      zero.push_back(0.0);
    }
    Comparisons c;
    c["rho_g"] = {zs, rho, rho_exact};  // relative to rho0
    c["v_g"] = {zs, vz, zero};          // in units of cs
    return c;
  });
  return s;
}

std::vector<ParamSpec> settling_gas_params() {
  std::vector<ParamSpec> p = {
      integer("n", "8", "3D: particles across x and y at the midplane; 1D: particles in the column",
              1, 10000000),
      integer("dim", "3", "dimensions (1 or 3)", 1, 3),
      positive("cs", "1", "velocity", "isothermal sound speed"),
      positive("Omega", "1", "1/time", "vertical oscillation frequency (g = -Omega^2 z)"),
      positive("rhog", "1", "density", "midplane gas density"),
      number("zmax", "4", "H", "column half-height in scale heights H = cs/Omega", 0.5, 10.0),
      positive("Lxy", "0.5", "H", "3D: box width in x and y, in scale heights"),
      positive("orbits", "10", "2 pi/Omega", "end time in orbits"),
      number("zcheck", "1.5", "H", "errors are measured for |z| < zcheck", 0.0, 10.0, true),
  };
  append(p, numerics_params("1", "2"));
  return p;
}

}  // namespace multigrain::scenes::detail
