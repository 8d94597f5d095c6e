// Solver set-ups shared by the timed benchmarks (bench_solver) and the instruction counts
// (bench_counts): 3D or 1D periodic cubic lattices with the cubic kernel at hfact 1.2 (~58
// neighbours within 2h in 3D) and a smooth velocity field, so that viscosity is active.
#pragma once

#include <omp.h>

#include <cmath>
#include <vector>

#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/solver.hpp"

namespace multigrain::bench {

using namespace multigrain::solver;

template <int Dim>
Solver<Dim, CubicSpline> make_solver(int per_side, int threads, bool gradients = false,
                                     std::size_t dust_species = 0) {
  const double dx = 1.0 / per_side;
  const auto lat =
      make_lattice(Dim, LatticeKind::kCubic, {per_side, per_side, per_side}, dx, {0, 0, 0});
  Box<Dim> box;
  Physics phys;
  phys.dim = Dim;
  phys.threads = threads;
  phys.velocity_gradients = gradients;
  if (dust_species > 0) {
    std::vector<double> tau(dust_species);
    for (std::size_t j = 0; j < dust_species; ++j)
      tau[j] =
          1e-4 * std::pow(10.0, double(j) / double(std::max<std::size_t>(dust_species - 1, 1)));
    phys.dust = OneFluid{ConstTau{tau}};
  }
  ParticleSet<Dim> p;
  register_fields(phys, p);
  p.resize(lat.x[0].size());
  // One-fluid dust: eps = 0.1 shared by the species, with stopping times spread over a decade.
  if (Field* theta = p.find(kDustTheta))
    for (auto& value : theta->value) value = std::asin(std::sqrt(0.1 / double(dust_species)));
  for (int d = 0; d < Dim; ++d) {
    box.lo[d] = lat.lo[d];
    box.hi[d] = lat.hi[d];
    box.periodic[d] = true;
    p.x[d] = lat.x[d];
    for (std::size_t i = 0; i < p.size(); ++i)  // a smooth velocity field: viscosity is active
      p.v[d][i] = 0.01 * std::sin(2 * M_PI * p.x[(d + 1) % Dim][i]);
  }
  const double m = std::pow(dx, Dim);
  std::fill(p.m.begin(), p.m.end(), m);
  std::fill(p.h.begin(), p.h.end(), 1.2 * dx);
  omp_set_num_threads(threads);
  Solver<Dim, CubicSpline> sph(phys, box, std::move(p));
  sph.initialise();
  return sph;
}

/// Pairs strictly inside the kernel support max(h_a, h_b) (the "particle-neighbour pairs").
template <int Dim>
double support_pairs(const Solver<Dim, CubicSpline>& sph) {
  const auto& p = sph.particles();
  const auto& l = sph.neighbours();
  const auto period = image_periods(sph.box());
  double count = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (auto k = l.offsets[a]; k < l.offsets[a + 1]; ++k) {
      const auto b = l.indices[k];
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const double dx = p.x[d][a] - p.x[d][b] - NeighbourList::image(l.images[k], d) * period[d];
        r2 += dx * dx;
      }
      const double R = 2.0 * std::max(p.h[a], p.h[b]);
      count += r2 < R * R;
    }
  return count;
}

/// Gas and one dust phase on interleaved 3D lattices (per_side^3 each, K = 1000), drag
/// reconstructed by MC or not, stiff-safe or explicit; initialised.
inline Solver<3, CubicSpline> make_two_fluid_solver(int per_side, int threads, bool reconstruct,
                                                    bool implicit) {
  const double dx = 1.0 / per_side;
  Box<3> box;
  for (int d = 0; d < 3; ++d) {
    box.lo[d] = 0;
    box.hi[d] = 1;
    box.periodic[d] = true;
  }
  auto lattice_set = [&](double shift) {
    const auto lat = make_lattice(3, LatticeKind::kCubic, {per_side, per_side, per_side}, dx,
                                  {shift, shift, shift});
    ParticleSet<3> p;
    p.resize(lat.x[0].size());
    for (int d = 0; d < 3; ++d) {
      p.x[d] = lat.x[d];
      for (auto& x : p.x[d]) x = box.wrap(d, x);
      for (std::size_t i = 0; i < p.size(); ++i)
        p.v[d][i] = 0.01 * std::sin(2 * M_PI * p.x[(d + 1) % 3][i]);
    }
    std::fill(p.m.begin(), p.m.end(), dx * dx * dx);
    std::fill(p.h.begin(), p.h.end(), 1.2 * dx);
    return p;
  };
  Physics phys;
  phys.dim = 3;
  phys.threads = threads;
  phys.viscosity.reset();
  TwoFluid model;
  model.drag = ConstK{{1000.0}};
  model.reconstruct = reconstruct ? Reconstruction::kMc : Reconstruction::kOff;
  model.integration = implicit ? DragIntegration::kImplicit : DragIntegration::kExplicit;
  phys.dust = model;
  omp_set_num_threads(threads);
  std::vector<ParticleSet<3>> dust;
  dust.push_back(lattice_set(0.5 * dx));
  Solver<3, CubicSpline> sph(phys, box, lattice_set(0.0), std::move(dust));
  sph.initialise();
  return sph;
}

}  // namespace multigrain::bench
