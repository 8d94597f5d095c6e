// Where particles start: wave lattices, shock tubes and settling columns, and their h.
#include "scene_support.hpp"

#include "multigrain/solver/dust_variables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace multigrain::scenes {

using namespace multigrain::solver;

namespace detail {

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

double shock_tube_physics(const ParamValues& v, Physics& phys) {
  phys.dim = 1;
  apply_numerics(v, phys);
  const double gamma = v.number("gamma");
  phys.gas = Adiabatic{gamma};
  if (v.number("alphau") > 0) phys.conductivity = Conductivity{v.number("alphau")};
  const double tmax = v.number("tmax");
  check_shock_tube_tmax(tmax, gamma);
  return tmax;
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

}  // namespace detail
}  // namespace multigrain::scenes
