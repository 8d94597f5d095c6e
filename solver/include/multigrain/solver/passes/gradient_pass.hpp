// Velocity gradients dv^alpha/dx^beta = -(1/(Omega_a rho_a)) sum_b m_b v_ab^alpha
// grad^beta W_ab(h_a) (the paper's eq. 47; Price & Laibe 2020), for the passes that need them
// (velocity reconstruction of two-fluid drag, switches). Never entered unless asked for.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/pairs/geometry.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class GradientPass {
 public:
  using K = Kernel<Shape, Dim>;
  static PassInfo info() {
    return {
        "gradients", {"x", "v", "m", "h", "rho", "omega", "neighbours.list"}, {"gradients.grad_v"}};
  }

  double run(const ParticleSet<Dim>& p, const Box<Dim>& box, const NeighbourPass<Dim>& nb,
             PassTimer& timer) {
    PassTimer::Scope s(timer, "gradients");
    const NeighbourList& list = nb.list();
    const std::size_t n = p.size();
    grad_v_.resize(n * Dim * Dim);
    const auto period = image_periods(box);
    std::array<const double*, Dim> pos;
    for (int d = 0; d < Dim; ++d) pos[d] = p.x[d].data();
    std::array<const double*, Dim> vel;
    for (int d = 0; d < Dim; ++d) vel[d] = p.v[d].data();
    const double* mass = p.m.data();
    const std::uint32_t *idx = list.indices.data(), *img = list.images.data();
    // Hoisted: the kernel's normalisation is a function-local static (a guard check per call).
    const double knorm = K::norm();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double h = p.h[a], inv_h = 1.0 / h;
      const double gnorm = knorm / (K::h_power(h) * h);
      const double R2 = (K::radius * h) * (K::radius * h);
      const std::uint64_t end = list.core_covers(a, h) ? list.core_end[a] : list.offsets[a + 1];
      std::array<double, Dim> xa, va;
      for (int d = 0; d < Dim; ++d) {
        xa[d] = pos[d][a];
        va[d] = vel[d][a];
      }
      // Scalar accumulators, branch-free entries (w = 0 outside the support): it vectorises.
      double g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0, g5 = 0, g6 = 0, g7 = 0, g8 = 0;
#pragma omp simd reduction(+ : g0, g1, g2, g3, g4, g5, g6, g7, g8)
      for (std::uint64_t k = list.offsets[a]; k < end; ++k) {
        const std::uint32_t b = idx[k];
        double dx[Dim];
        const double r2 = pairs::separation<Dim>(xa, pos, b, img[k], period, dx);
        const bool inside = (r2 < R2) & (r2 > 0.0);
        const double r = std::sqrt(r2);
        // m_b F_ab / |r_ab|
        const double w = inside ? mass[b] * gnorm * Shape::df(r * inv_h) / (inside ? r : 1.0) : 0.0;
        double dv[Dim];
        for (int d = 0; d < Dim; ++d) dv[d] = va[d] - vel[d][b];
        if constexpr (Dim == 1) {
          g0 += w * dv[0] * dx[0];
        } else if constexpr (Dim == 2) {
          g0 += w * dv[0] * dx[0];
          g1 += w * dv[0] * dx[1];
          g2 += w * dv[1] * dx[0];
          g3 += w * dv[1] * dx[1];
        } else {
          g0 += w * dv[0] * dx[0];
          g1 += w * dv[0] * dx[1];
          g2 += w * dv[0] * dx[2];
          g3 += w * dv[1] * dx[0];
          g4 += w * dv[1] * dx[1];
          g5 += w * dv[1] * dx[2];
          g6 += w * dv[2] * dx[0];
          g7 += w * dv[2] * dx[1];
          g8 += w * dv[2] * dx[2];
        }
      }
      const double g[9] = {g0, g1, g2, g3, g4, g5, g6, g7, g8};
      const double factor = -1.0 / (p.omega[a] * p.rho[a]);
      for (int i = 0; i < Dim * Dim; ++i) grad_v_[a * Dim * Dim + i] = factor * g[i];
    }
    return kNoBound;
  }

  /// Row-major per particle: of(a)[alpha * Dim + beta] = dv^alpha/dx^beta.
  [[nodiscard]] const double* of(std::size_t a) const {
    return grad_v_.data() + a * Dim * Dim;
  }

 private:
  std::vector<double> grad_v_;
};

}  // namespace multigrain::solver
