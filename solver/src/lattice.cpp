// Lattices and stretch mapping (see lattice.hpp).
#include "multigrain/solver/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "multigrain/common/memory_budget.hpp"
#include "multigrain/common/params.hpp"

namespace multigrain::solver {

LatticePoints make_lattice(int dim, LatticeKind kind, std::array<int, 3> n, double spacing,
                           std::array<double, 3> lo) {
  LatticePoints out;
  out.spacing = spacing;
  std::array<double, 3> step{spacing, spacing, spacing};
  if (kind == LatticeKind::kClosePacked && dim >= 2) {
    step[1] = spacing * std::sqrt(3.0) / 2.0;
    step[2] = spacing * std::sqrt(6.0) / 3.0;
    // Rows alternate (even count in y) and layers stack ABC (count in z a multiple of 3), so
    // the periodic tiling is exact. ABC (face-centred cubic) rather than ABAB (hcp): every
    // fcc site is a centre of inversion, so SPH forces on the unperturbed lattice cancel.
    if (n[1] % 2 != 0 || (dim == 3 && n[2] % 3 != 0))
      throw ParameterError(
          "close-packed lattice needs an even particle count in y and a multiple of 3 in z");
  }
  double count = 1.0;
  for (int d = 0; d < dim; ++d) count *= double(n[d]);
  check_particle_budget(count, dim,
                        fmt::format("a {}D lattice of {} x {} x {}", dim, n[0], dim > 1 ? n[1] : 1,
                                    dim > 2 ? n[2] : 1));
  for (int d = 0; d < 3; ++d) {
    if (d >= dim) n[d] = 1;
    out.lo[d] = lo[d];
    out.hi[d] = lo[d] + n[d] * step[d];
  }
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        double x = lo[0] + (i + 0.5) * step[0];
        double y = lo[1] + (j + 0.5) * step[1];
        double z = lo[2] + (k + 0.5) * step[2];
        if (kind == LatticeKind::kClosePacked) {
          if (j % 2 == 1) x += 0.5 * spacing;
          const int layer = k % 3;  // A, B, C
          x += 0.5 * spacing * layer;
          y += spacing / (2.0 * std::sqrt(3.0)) * layer;
          while (x >= out.hi[0]) x -= n[0] * step[0];
          if (y >= out.hi[1]) y -= n[1] * step[1];
        }
        out.x[0].push_back(x);
        if (dim >= 2) out.x[1].push_back(y);
        if (dim >= 3) out.x[2].push_back(z);
      }
  return out;
}

void stretch_map(std::vector<double>& x, double a, double b,
                 const std::function<double(double)>& cumulative,
                 const std::function<double(double)>& density) {
  const double total = cumulative(b);
  for (double& xi : x) {
    const double target = total * (xi - a) / (b - a);
    double lo = a, hi = b, z = xi;
    for (int it = 0; it < 200; ++it) {
      const double f = cumulative(z) - target;
      if (f > 0)
        hi = z;
      else
        lo = z;
      double z_new = z - f / density(z);
      if (!(z_new > lo && z_new < hi)) z_new = 0.5 * (lo + hi);  // safeguarded Newton
      if (std::abs(z_new - z) <= 1e-15 * (std::abs(z) + (b - a))) {
        z = z_new;
        break;
      }
      z = z_new;
    }
    xi = z;
  }
}

StratifiedColumn make_stratified_column(double Lxy, int n_midplane, double zmax,
                                        const std::function<double(double)>& half_mass,
                                        const std::function<double(double)>& density) {
  const double area = Lxy * Lxy, total = half_mass(zmax);
  const double m_guess = density(0.0) * std::pow(Lxy / n_midplane, 3);
  // 1. In-plane counts of the layers of the upper half, from the density at each slab's base.
  std::vector<int> counts;
  for (double z = 0.0, mass = 0.0; mass < total * (1.0 - 1e-12);) {
    const double spacing = std::cbrt(m_guess / density(z));
    const int k = std::clamp(int(std::lround(Lxy / spacing)), 1, n_midplane);
    counts.push_back(k);
    mass += k * k * m_guess / area;
    // Base of the next slab: invert half_mass by bisection.
    double lo = z, hi = zmax;
    const double target = std::min(mass, total);
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (half_mass(mid) < target ? lo : hi) = mid;
    }
    z = hi;
    if (counts.size() > 100000)
      throw ParameterError(fmt::format(
          "a stratified column of {} across to z = {}: more than 100000 layers in its upper half",
          n_midplane, zmax));
  }
  // 2. Equal masses that fill the column exactly; each layer at its slab's mass midpoint.
  double particles = 0.0;
  for (int k : counts) particles += double(k) * k;
  // Both halves, before a single position is stored.
  check_particle_budget(
      2.0 * particles, 3,
      fmt::format("a stratified column of {} across to z = {}", n_midplane, zmax));
  StratifiedColumn out;
  out.mass = total * area / particles;
  out.points.lo = {0.0, 0.0, -zmax};
  out.points.hi = {Lxy, Lxy, zmax};
  out.points.spacing = Lxy / n_midplane;
  double below = 0.0;
  for (std::size_t j = 0; j < counts.size(); ++j) {
    const int k = counts[j];
    const double layer = double(k) * k * out.mass / area;
    const double target = below + 0.5 * layer;
    below += layer;
    double lo = 0.0, hi = zmax;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (half_mass(mid) < target ? lo : hi) = mid;
    }
    const double z = 0.5 * (lo + hi), step = Lxy / k, offset = double(j % 2) * 0.5 * step;
    for (double sign : {1.0, -1.0})
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
          out.points.x[0].push_back(std::fmod((a + 0.5) * step + offset, Lxy));
          out.points.x[1].push_back(std::fmod((b + 0.5) * step + offset, Lxy));
          out.points.x[2].push_back(sign * z);
        }
  }
  return out;
}

namespace {

constexpr int kPhantomLayers = 24;  // Phantom's 2 dz = 4 sqrt(6)/npartx for a box 0.5 wide

/// Rows of Phantom's column up z: an even count (rows alternate), the nearest to 2 zmax over
/// the row spacing sqrt(3)/2 dx.
int phantom_rows(double Lx, int n, double zmax) {
  const double row = Lx / n * std::sqrt(3.0) / 2.0;
  return 2 * std::max(1, int(std::lround(zmax / row)));
}

}  // namespace

std::size_t phantom_column_size(double Lx, int n, double zmax) {
  return std::size_t(n) * std::size_t(phantom_rows(Lx, n, zmax)) * kPhantomLayers;
}

StratifiedColumn make_phantom_column(double Lx, int n, double zmax,
                                     const std::function<double(double)>& cumulative,
                                     const std::function<double(double)>& density) {
  const double dx = Lx / n;
  const int rows = phantom_rows(Lx, n, zmax);
  const LatticePoints lattice =
      make_lattice(3, LatticeKind::kClosePacked, {n, rows, kPhantomLayers}, dx, {0.0, 0.0, 0.0});
  StratifiedColumn out;
  out.points.spacing = dx;
  out.points.lo = {0.0, 0.0, -zmax};
  out.points.hi = {lattice.hi[0], lattice.hi[2], zmax};
  out.points.x[0] = lattice.x[0];
  out.points.x[1] = lattice.x[2];  // the layers across y
  // Up z, the rows unwrapped: make_lattice wraps a layer's shifted top row to the bottom (right
  // for a periodic y, not for a column). Row j of layer k (ABC) sits at (j + 1/2) step + (k mod
  // 3) step/3; less the mean shift step/3 that is symmetric about the middle, and at uniform
  // mass fractions (3 j + k mod 3 + 1/2)/(3 rows) of the column once stretched.
  auto& z = out.points.x[2];
  z.resize(lattice.x[1].size());
  for (std::size_t p = 0; p < z.size(); ++p) {
    const std::size_t j = (p / std::size_t(n)) % std::size_t(rows);
    const std::size_t k = p / (std::size_t(n) * std::size_t(rows));
    const double fraction = (3.0 * double(j) + double(k % 3) + 0.5) / (3.0 * rows);
    z[p] = -zmax + 2.0 * zmax * fraction;
  }
  stretch_map(z, -zmax, zmax, cumulative, density);
  const double area = out.points.hi[0] * out.points.hi[1];
  out.mass = cumulative(zmax) * area / double(out.points.x[0].size());
  return out;
}

}  // namespace multigrain::solver
