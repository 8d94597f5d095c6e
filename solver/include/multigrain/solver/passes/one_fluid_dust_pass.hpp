// One-fluid (MULTIGRAIN) dust: dtheta_j/dt for every species by the paper's eq. 41 in its
// regular form (pairs/one_fluid.hpp), and the time-step bound of its explicit integration.
//
// The bound. deps/dt is linear in the pressure differences, and P depends on eps (eq. 24), so
// the rate of the total eps has a Jacobian whose eigenvalues lie in [-Lambda, 0], Lambda =
// max_a c_s^2 sum_b |w_ab| g_ab (rho_a + rho_b) (Gershgorin with the diagonal; see
// dust_stiffness_term). Per species the Jacobian factors through the total eps, so it has the
// same non-zero eigenvalues. An explicit integrator stable on [-span/dt, 0] of the real axis
// then needs dt <= span/Lambda: span = 2 for Heun (fixed particles), 1 for the leapfrog, which
// reuses the rate of the previous step's predicted state in its first half-kick (linear
// analysis: amplification matrix of trace 1 + 3z/2 and determinant z/2, stable for z = -dt
// Lambda >= -1). The bound returned is dust_factor span/Lambda, so dust_factor <= 1 is stable.
// This replaces the h^2/(eps t~ c_s^2) form of the paper's eq. 42, whose C0 = 0.25 is above the
// bound (about h^2/(6 eps t~ c_s^2) on a 3D cubic-spline lattice; a 1D run at 0.25 blows up).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/pairs/geometry.hpp"
#include "multigrain/solver/pairs/one_fluid.hpp"
#include "multigrain/solver/passes/eos_pass.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"
#include "multigrain/solver/passes/one_fluid_state_pass.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class OneFluidDustPass {
 public:
  using K = Kernel<Shape, Dim>;
  static PassInfo info() {
    return {"dust",
            {"x", "m", "rho", "theta", "eos.P", "eos.inv_h", "eos.gnorm", "one_fluid.sin_theta",
             "one_fluid.tts", "neighbours.list"},
            {"theta.rate"}};
  }

  /// cs: the isothermal sound speed; span: the stability interval of the integrator (above).
  OneFluidDustPass(double cs, double dust_factor, double span)
      : cs2_(cs * cs), dust_factor_(dust_factor), span_(span) {}

  double run(ParticleSet<Dim>& p, const Box<Dim>& box, const NeighbourPass<Dim>& nb,
             const EosPass<Dim, Shape>& eos, const OneFluidStatePass<Dim>& state,
             PassTimer& timer) {
    PassTimer::Scope s(timer, "dust");
    Field& theta_field = p.field(kDustTheta);
    const std::size_t n = p.size(), ns = theta_field.components;
    const double knorm = K::norm();
    const auto period = image_periods(box);
    const NeighbourList& list = nb.list();
    const std::uint64_t* offsets = list.offsets.data();
    const std::uint64_t* ends = nb.ends();
    const std::uint32_t* idx = list.indices.data();
    const std::uint32_t* img = list.images.data();
    std::array<const double*, Dim> pos;
    for (int d = 0; d < Dim; ++d) pos[d] = p.x[d].data();
    const double *inv_h = eos.inv_h.data(), *gnorm = eos.gnorm.data(), *mass = p.m.data(),
                 *rho = p.rho.data(), *press = eos.P.data();
    const double *sin_theta = state.sin_theta.data(), *tts = state.tts.data();
    double lambda = 0.0;  // largest Gershgorin bound over particles (a max: thread-independent)
#pragma omp parallel if (n > kSerialBelow) reduction(max : lambda)
    {
      std::vector<double> rate(ns), weight;
#pragma omp for schedule(guided)
      for (std::size_t a = 0; a < n; ++a) {
        std::fill(rate.begin(), rate.end(), 0.0);
        double stiffness = 0.0;
        const double* sin_a = sin_theta + a * ns;
        const double inv_ha = inv_h[a], gna = gnorm[a], Pa = press[a], rho_a = rho[a];
        const double* tts_a = tts + a * ns;
        std::array<double, Dim> xa;
        for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
        const std::uint64_t begin = offsets[a];
        const std::size_t count = ends[a] - begin;
        if (weight.size() < count) weight.resize(count);
        double* const w = weight.data();
        // Stage 1, vectorised over the neighbours (as in the force loop): m_b Fbar_ab / |r_ab|,
        // zero outside both supports.
#pragma omp simd
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = idx[begin + j];
          double dx[Dim];
          const double r2 = pairs::separation<Dim>(xa, pos, b, img[begin + j], period, dx);
          const double inv_hb = inv_h[b];
          const bool inside = pairs::in_either_support(r2, inv_ha, inv_hb, K::radius);
          const double r = std::sqrt(r2);
          const double Fbar =
              0.5 * (gna * Shape::df(r * inv_ha) +
                     pairs::gradient_norm<Dim>(knorm, inv_hb) * Shape::df(r * inv_hb));
          const double mb = mass[b];  // loaded unconditionally: a masked load stops vectorising
          w[j] = inside ? mb * Fbar / r : 0.0;
        }
        // Stage 2: the species sums.
        for (std::size_t j = 0; j < count; ++j) {
          const double mF = w[j];
          if (mF == 0.0) continue;
          const std::uint32_t b = idx[begin + j];
          const double rho_b = rho[b];
          const double pair_weight = pairs::dust_pair_weight(mF, rho_a, rho_b);
          const double c = pairs::dust_pair_factor(pair_weight, Pa, press[b]);
          const double* sin_b = sin_theta + b * ns;
          const double* tts_b = tts + b * ns;
          double coupling = 0.0;
#pragma omp simd reduction(+ : coupling)
          for (std::size_t k = 0; k < ns; ++k) {
            const double g = pairs::dust_species_factor(sin_b[k], tts_a[k], tts_b[k]);
            rate[k] += pairs::dust_species_term(g, c);
            coupling += pairs::dust_coupling_term(sin_a[k], g);
          }
          stiffness += pairs::dust_stiffness_term(pair_weight, rho_a, rho_b, coupling);
        }
        const double* theta = theta_field.of(a);
        double* dtheta = theta_field.rate.data() + a * ns;
        for (std::size_t k = 0; k < ns; ++k)
          dtheta[k] = pairs::dust_theta_rate(rate[k], std::cos(theta[k]));
        lambda = std::max(lambda, cs2_ * stiffness);
      }
    }
    return lambda > 0 ? dust_factor_ * span_ / lambda : kNoBound;
  }

 private:
  double cs2_, dust_factor_, span_;
};

}  // namespace multigrain::solver
