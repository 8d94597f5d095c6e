// Fixtures shared by the one-fluid dust tests (test_dust*.cpp): the lattice moment of the SPH
// Laplacian by direct kernel sums, a periodic unit line of fixed particles, a dusty lattice and
// a random cube.
#pragma once

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <random>

#include "multigrain/scenes/scenes.hpp"
#include "multigrain/solver/solver.hpp"
#include "solver/scene_support.hpp"
#include "test_support.hpp"

namespace multigrain::dust_test {

using namespace multigrain::solver;

using test_support::run_scene;

/// Second moment of the SPH Laplacian (Brookshaw 1985) on a 1D lattice of spacing dx, at the
/// h and density the h-rho iteration gave: sum_b (m/rho) |F_ab(h)| |x_ab| (1 in the continuum),
/// by direct kernel sums. At h ~ 1.2 dx it is 1.022, so the 1D lattice scheme diffuses with
/// eta M instead of eta (in 3D the lattice moment is much closer to 1).
inline double lattice_moment_1d(double dx, double m, double h, double rho) {
  double sum = 0.0;
  for (int b = 1; b * dx < Kernel<CubicSpline, 1>::radius * h; ++b)
    sum += 2.0 * (m / rho) * std::abs(Kernel<CubicSpline, 1>::F(b * dx, h)) * (b * dx);
  return sum;
}

/// The periodic unit interval, and the physics of fixed particles on it carrying `dust`.
inline Box<1> unit_ring() {
  Box<1> box;
  box.lo = {0};
  box.hi = {1};
  box.periodic = {true};
  return box;
}
inline Physics fixed_line(OneFluid dust) {
  Physics phys;
  phys.dim = 1;
  phys.fixed_particles = true;
  phys.h_tolerance = 1e-12;
  phys.dust = std::move(dust);
  return phys;
}

/// Particles of a 1D periodic lattice carrying eps(x) in `species` equal parts.
inline Solver<1, CubicSpline> lattice_with_dust(int n, const std::function<double(double)>& eps,
                                                OneFluid dust) {
  const double dx = 1.0 / n;
  const Box<1> box = unit_ring();
  const std::size_t ns = dust.species();
  const Physics phys = fixed_line(std::move(dust));
  ParticleSet<1> p;
  register_fields(phys, p);
  p.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    p.x[0][i] = (i + 0.5) * dx;
    p.m[i] = dx;
    p.h[i] = 1.2 * dx;
    for (std::size_t j = 0; j < ns; ++j)
      p.field(kDustTheta).of(std::size_t(i))[j] = std::asin(std::sqrt(eps(p.x[0][i]) / double(ns)));
  }
  return Solver<1, CubicSpline>(phys, box, std::move(p));
}

/// Fixed particles at random in the periodic unit cube, masses 0.5-1.5 of the mean, h at 1.2
/// spacings, with the one-fluid dust field `field` of every particle and species from fill(u).
inline Solver<3, CubicSpline> random_cube(const Physics& phys, std::size_t n,
                                          std::string_view field, std::mt19937_64& rng,
                                          const std::function<double(std::mt19937_64&)>& fill) {
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleSet<3> p;
  register_fields(phys, p);
  p.resize(n);
  const std::size_t ns = phys.one_fluid()->species();
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) p.x[d][i] = u(rng);
    p.m[i] = (0.5 + u(rng)) / double(n);
    p.h[i] = 1.2 * std::cbrt(1.0 / double(n));
    for (std::size_t j = 0; j < ns; ++j) p.field(field).of(i)[j] = fill(rng);
  }
  return Solver<3, CubicSpline>(phys, box, std::move(p));
}

}  // namespace multigrain::dust_test
