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
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double g[Dim * Dim] = {};
      const double h = p.h[a], inv_h = 1.0 / h;
      const double gnorm = K::norm() / (K::h_power(h) * h);
      const std::uint64_t end = list.core_covers(a, h) ? list.core_end[a] : list.offsets[a + 1];
      std::array<double, Dim> xa;
      for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
      for (std::uint64_t k = list.offsets[a]; k < end; ++k) {
        const std::uint32_t b = list.indices[k];
        double dx[Dim];
        const double r2 = pairs::separation<Dim>(xa, pos, b, list.images[k], period, dx);
        if (r2 >= (K::radius * h) * (K::radius * h) || r2 == 0.0) continue;
        const double r = std::sqrt(r2);
        const double w = p.m[b] * gnorm * Shape::df(r * inv_h) / r;  // m_b F_ab / |r_ab|
        for (int i = 0; i < Dim; ++i) {
          const double dv = p.v[i][a] - p.v[i][b];
          for (int j = 0; j < Dim; ++j) g[i * Dim + j] += w * dv * dx[j];
        }
      }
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
