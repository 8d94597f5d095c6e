// Two-fluid gas-dust drag between the gas set and each dust phase's set (the paper's eqs. 9-12
// with the velocity reconstruction 44-47; pairs/drag.hpp), over the cross lists of the sets.
//
// Pair coefficient k_ai = nu D_ai(h) / ((rho_a + rho_i) t_s^ai), with D the double-hump kernel
// normalised in nu dimensions and h = max(h_a, h_i): the larger smoothing length, as Phantom
// does, so both particles see the pair alike (the pair term stays antisymmetric) and D spans
// the sparser phase's spacing. Then dv_a/dt = -sum_i m_i k_ai u*_ai r_hat, dv_i/dt = +sum_a m_a
// k_ai u*_ai r_hat (the same expression seen from either side: momentum is exchanged pairwise),
// du_a/dt = sum_i m_i k_ai u*_ai u_ai (eq. 11, written with the raw u so that the kinetic energy
// lost is exactly the heat gained).
//
// Two updates:
// - accelerate(): explicit rates, added to a (and du/dt); the step must stay below the stopping
//   time, the bound returned is drag_factor min_pairs t_s^ai (Phantom: 0.9).
// - relax(tau): a stiff-safe update of the velocities over tau at fixed positions (our own
//   scheme, in the spirit of the pairwise exponential of Loren-Aguilar & Bate 2014, MNRAS 443,
//   927). Each particle's relaxation rate Gamma_a bounds the largest eigenvalue of sum_i m_i k
//   r_hat r_hat (Gershgorin on the tensor; summed over every phase for the gas); each pair then
//   delivers the fraction phi((Gamma_a + Gamma_i) tau) = (1 - e^-x)/x of its explicit impulse,
//   computed from the velocities at the start. Pair impulses stay antisymmetric (momentum to
//   round-off); a particle moves by at most the fraction Gamma_a/(Gamma_a + Gamma_i) < 1 of its
//   relative velocities (stable for any tau/t_s, no overshoot); a uniform mixture on a lattice
//   relaxes exactly as e^-(Gamma_g + Gamma_d) tau, and as t_s -> 0 both phases go to the
//   barycentric velocity (the terminal behaviour). The heat of each pair is -m_a dv_ai . (vbar_a
//   - vbar_i) with vbar the mean of the old and new velocities: that is the pair's share of the
//   exact kinetic-energy change, so total energy is conserved to round-off.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <variant>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/lists/cross_list.hpp"
#include "multigrain/solver/pairs/drag.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class DragPass {
 public:
  using K = Kernel<Shape, Dim>;
  static PassInfo info() {
    return {"drag",
            {"x", "v", "m", "h", "rho", "cross.list", "gradients.grad_v"},
            {"a", "v", "u", "u.rate"}};
  }

  /// A dust phase as the pass sees it: its set, the cross lists (gas -> dust and dust -> gas,
  /// its transpose) and the velocity gradients of its particles (nullptr without
  /// reconstruction).
  struct Phase {
    ParticleSet<Dim>* dust;
    const CrossList* gas_to_dust;
    const CrossList* dust_to_gas;
    const double* gradients;
  };
  /// The gas side: its set, its thermal energy (nullptr if isothermal) and its gradients.
  struct Gas {
    ParticleSet<Dim>* set;
    Field* energy;
    const double* gradients;
  };

  DragPass(TwoFluid model, double drag_factor) : model_(std::move(model)), factor_(drag_factor) {}

  /// Explicit drag rates added to the accelerations of both sides (and du/dt of the gas);
  /// returns the time-step bound drag_factor min t_s^ai.
  double accelerate(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box,
                    PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    double bound = kNoBound;
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const Phase& ph = phases[j];
      const double value = law_values(model_.drag)[j];
      std::visit(
          [&](const auto& law) {
            bound = std::min(
                bound, explicit_side<true>(*gas.set, *ph.dust, *ph.gas_to_dust, box, gas.gradients,
                                           ph.gradients, law, value, gas.energy));
            bound = std::min(
                bound, explicit_side<false>(*ph.dust, *gas.set, *ph.dust_to_gas, box, ph.gradients,
                                            gas.gradients, law, value, nullptr));
          },
          model_.drag);
    }
    return bound;
  }

  /// Relaxes the velocities of the gas and every phase by drag over tau at fixed positions,
  /// and heats an adiabatic gas by the kinetic energy lost.
  void relax(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box, double tau,
             PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    ParticleSet<Dim>& g = *gas.set;
    gas_rate_.assign(g.size(), 0.0);
    dust_rate_.resize(phases.size());
    dv_dust_.resize(phases.size());
    // 1. Relaxation rates of every particle (the gas summed over the phases).
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const double value = law_values(model_.drag)[j];
      std::visit(
          [&](const auto& law) {
            rates<true>(g, *phases[j].dust, *phases[j].gas_to_dust, box, law, value, gas_rate_);
            dust_rate_[j].assign(phases[j].dust->size(), 0.0);
            rates<false>(*phases[j].dust, g, *phases[j].dust_to_gas, box, law, value,
                         dust_rate_[j]);
          },
          model_.drag);
    }
    // 2. Velocity changes from the velocities at the start (not applied yet).
    for (auto& dv : dv_gas_) dv.assign(g.size(), 0.0);
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const Phase& ph = phases[j];
      const double value = law_values(model_.drag)[j];
      for (auto& dv : dv_dust_[j]) dv.assign(ph.dust->size(), 0.0);
      std::visit(
          [&](const auto& law) {
            impulses<true>(g, *ph.dust, *ph.gas_to_dust, box, gas.gradients, ph.gradients, law,
                           value, gas_rate_, dust_rate_[j], tau, dv_gas_);
            impulses<false>(*ph.dust, g, *ph.dust_to_gas, box, ph.gradients, gas.gradients, law,
                            value, dust_rate_[j], gas_rate_, tau, dv_dust_[j]);
          },
          model_.drag);
    }
    // 3. The heat of each pair from the midpoint velocities, then the new velocities.
    if (gas.energy) {
      for (std::size_t j = 0; j < phases.size(); ++j) {
        const Phase& ph = phases[j];
        const double value = law_values(model_.drag)[j];
        std::visit(
            [&](const auto& law) {
              heat(g, *ph.dust, *ph.gas_to_dust, box, gas.gradients, ph.gradients, law, value,
                   gas_rate_, dust_rate_[j], tau, dv_dust_[j], gas.energy->value);
            },
            model_.drag);
      }
    }
    apply(g, dv_gas_);
    for (std::size_t j = 0; j < phases.size(); ++j) apply(*phases[j].dust, dv_dust_[j]);
  }

 private:
  /// The geometry, coefficient and projected velocity differences of one pair, seen from a
  /// (gas if kGasSide) with b on the other side; false outside the support of max(h_a, h_b).
  struct Pair {
    double dx[Dim];
    double r, k, u, u_star;
    double rate, rho_sum;  // 1/((rho_a + rho_i) t_s^ai) and rho_a + rho_i
  };
  template <bool kGasSide, class Law>
  bool pair(const ParticleSet<Dim>& self, const ParticleSet<Dim>& other, std::size_t a,
            std::uint32_t b, std::uint32_t image, const std::array<double, Dim>& period,
            const double* grad_self, const double* grad_other, const Law& law, double value,
            Pair& out) const {
    double r2 = 0.0;
    for (int d = 0; d < Dim; ++d) {
      out.dx[d] = self.x[d][a] - other.x[d][b] - NeighbourList::image(image, d) * period[d];
      r2 += out.dx[d] * out.dx[d];
    }
    const double h = std::max(self.h[a], other.h[b]);
    if (!(r2 < (K::radius * h) * (K::radius * h)) || r2 == 0.0) return false;
    out.r = std::sqrt(r2);
    const double rho_gas = kGasSide ? self.rho[a] : other.rho[b];
    const double rho_dust = kGasSide ? other.rho[b] : self.rho[a];
    out.rate = pairs::drag_rate_factor(law, value, rho_gas, rho_dust);
    out.rho_sum = rho_gas + rho_dust;
    out.k = Dim * K::D(out.r, h) * out.rate;
    // u = (v_a - v_b) . r_hat_ab is the same number seen from either side.
    double u = 0.0;
    for (int d = 0; d < Dim; ++d) u += (self.v[d][a] - other.v[d][b]) * out.dx[d];
    out.u = u / out.r;
    out.u_star = out.u;
    if (grad_self && grad_other && model_.reconstruct != Reconstruction::kOff) {
      // S = r_hat^alpha r_hat^beta dv^alpha/dx^beta of each particle (eq. 46).
      double Sa = 0.0, Sb = 0.0;
      const double* Ga = grad_self + a * Dim * Dim;
      const double* Gb = grad_other + std::size_t(b) * Dim * Dim;
      for (int i = 0; i < Dim; ++i)
        for (int jj = 0; jj < Dim; ++jj) {
          Sa += out.dx[i] * Ga[i * Dim + jj] * out.dx[jj];
          Sb += out.dx[i] * Gb[i * Dim + jj] * out.dx[jj];
        }
      Sa /= r2;
      Sb /= r2;
      out.u_star = pairs::reconstructed(model_.reconstruct, out.u, out.r, Sa, Sb);
    }
    return true;
  }

  /// Explicit rates of one side; returns drag_factor min t_s^ai over its pairs.
  template <bool kGasSide, class Law>
  double explicit_side(ParticleSet<Dim>& self, const ParticleSet<Dim>& other, const CrossList& list,
                       const Box<Dim>& box, const double* grad_self, const double* grad_other,
                       const Law& law, double value, Field* energy) {
    const auto period = image_periods(box);
    const std::size_t n = self.size();
    double ts_min = kNoBound;
#pragma omp parallel for schedule(guided) reduction(min : ts_min) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double acc[Dim] = {};
      double du = 0.0;
      Pair p;
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        const std::uint32_t b = list.indices[e];
        if (!pair<kGasSide>(self, other, a, b, list.images[e], period, grad_self, grad_other, law,
                            value, p))
          continue;
        const double f = other.m[b] * p.k * p.u_star / p.r;
        for (int d = 0; d < Dim; ++d) acc[d] -= f * p.dx[d];
        if (energy) du += other.m[b] * p.k * p.u_star * p.u;
        const double ts = 1.0 / (p.rho_sum * p.rate);  // t_s^ai (eq. 12)
        ts_min = std::min(ts_min, ts);
      }
      for (int d = 0; d < Dim; ++d) self.a[d][a] += acc[d];
      if (energy) energy->rate[a] += du;
    }
    return factor_ * ts_min;
  }

  /// Gamma of each particle of one side: the Gershgorin bound of sum_b m_b k r_hat r_hat,
  /// added to `rate` (the gas sums over the phases).
  template <bool kGasSide, class Law>
  void rates(const ParticleSet<Dim>& self, const ParticleSet<Dim>& other, const CrossList& list,
             const Box<Dim>& box, const Law& law, double value, std::vector<double>& rate) const {
    const auto period = image_periods(box);
    const std::size_t n = self.size();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double T[Dim][Dim] = {};
      Pair p;
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        const std::uint32_t b = list.indices[e];
        if (!pair<kGasSide>(self, other, a, b, list.images[e], period, nullptr, nullptr, law, value,
                            p))
          continue;
        const double w = other.m[b] * p.k / (p.r * p.r);
        for (int i = 0; i < Dim; ++i)
          for (int j = 0; j < Dim; ++j) T[i][j] += w * p.dx[i] * p.dx[j];
      }
      double bound = 0.0;
      for (int i = 0; i < Dim; ++i) {
        double row = 0.0;
        for (int j = 0; j < Dim; ++j) row += std::abs(T[i][j]);
        bound = std::max(bound, row);
      }
      rate[a] += bound;
    }
  }

  /// The velocity change of each particle of one side over tau (added to dv).
  template <bool kGasSide, class Law>
  void impulses(const ParticleSet<Dim>& self, const ParticleSet<Dim>& other, const CrossList& list,
                const Box<Dim>& box, const double* grad_self, const double* grad_other,
                const Law& law, double value, const std::vector<double>& rate_self,
                const std::vector<double>& rate_other, double tau,
                std::array<std::vector<double>, Dim>& dv) const {
    const auto period = image_periods(box);
    const std::size_t n = self.size();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double change[Dim] = {};
      Pair p;
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        const std::uint32_t b = list.indices[e];
        if (!pair<kGasSide>(self, other, a, b, list.images[e], period, grad_self, grad_other, law,
                            value, p))
          continue;
        const double fraction = pairs::relaxed_fraction((rate_self[a] + rate_other[b]) * tau);
        const double f = tau * fraction * other.m[b] * p.k * p.u_star / p.r;
        for (int d = 0; d < Dim; ++d) change[d] -= f * p.dx[d];
      }
      for (int d = 0; d < Dim; ++d) dv[d][a] += change[d];
    }
  }

  /// Heat of the gas from its pairs with one phase: -sum_i dv_ai . (vbar_a - vbar_i).
  template <class Law>
  void heat(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust, const CrossList& list,
            const Box<Dim>& box, const double* grad_gas, const double* grad_dust, const Law& law,
            double value, const std::vector<double>& rate_gas, const std::vector<double>& rate_dust,
            double tau, const std::array<std::vector<double>, Dim>& dv_dust,
            std::vector<double>& u) const {
    const auto period = image_periods(box);
    const std::size_t n = g.size();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double q = 0.0;
      Pair p;
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        const std::uint32_t b = list.indices[e];
        if (!pair<true>(g, dust, a, b, list.images[e], period, grad_gas, grad_dust, law, value, p))
          continue;
        const double fraction = pairs::relaxed_fraction((rate_gas[a] + rate_dust[b]) * tau);
        const double f = tau * fraction * dust.m[b] * p.k * p.u_star / p.r;
        for (int d = 0; d < Dim; ++d) {
          const double vbar_a = g.v[d][a] + 0.5 * dv_gas_[d][a];
          const double vbar_b = dust.v[d][b] + 0.5 * dv_dust[d][b];
          q += f * p.dx[d] * (vbar_a - vbar_b);  // -dv_ai . (vbar_a - vbar_b), dv_ai = -f dx
        }
      }
      u[a] += q;
    }
  }

  static void apply(ParticleSet<Dim>& p, const std::array<std::vector<double>, Dim>& dv) {
    const std::size_t n = p.size();
    for (int d = 0; d < Dim; ++d)
      for (std::size_t a = 0; a < n; ++a) p.v[d][a] += dv[d][a];
  }

  TwoFluid model_;
  double factor_;
  // Scratch of relax(): rates and velocity changes of the gas and of each phase.
  std::vector<double> gas_rate_;
  std::vector<std::vector<double>> dust_rate_;
  std::array<std::vector<double>, Dim> dv_gas_;
  std::vector<std::array<std::vector<double>, Dim>> dv_dust_;
};

}  // namespace multigrain::solver
