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
// Each pair is computed once, from the gas side: prepare() (at every evaluation, after density,
// gradients and EOS) stores per entry of the gas -> dust list k_ai, r_hat and the
// reconstruction's offset u - u*, all fixed until the particles drift; the dust side reads them
// through the transposed list (its `source`), so each side gathers its own sums in a fixed
// order (the result does not depend on the thread count). Everything that depends on the
// stopping time is evaluated at the evaluation's state, as the density is; Epstein's supersonic
// correction with the evaluation's velocities (so the implicit rates bound what they must).
//
// Two updates:
// - accelerate(): explicit rates, added to a (and du/dt); the step must stay below the stopping
//   time, the bound returned by prepare() is drag_factor min_pairs t_s^ai (Phantom: 0.9).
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
#include <numbers>
#include <type_traits>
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
            {"x", "v", "m", "h", "rho", "cross.list", "gradients.grad_v", "eos.cs"},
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
  /// The gas side: its set, its thermal energy (nullptr if isothermal), its gradients and its
  /// sound speeds (the EOS pass's).
  struct Gas {
    ParticleSet<Dim>* set;
    Field* energy;
    const double* gradients;
    const double* sound_speed;
  };

  /// gamma: the adiabatic index of the gas (1 if isothermal), for Epstein's thermal speed.
  DragPass(TwoFluid model, double drag_factor, double gamma)
      : model_(std::move(model)),
        factor_(drag_factor),
        thermal_factor_(std::sqrt(8.0 / (std::numbers::pi * gamma))) {}

  [[nodiscard]] bool implicit() const {
    return model_.integration == DragIntegration::kImplicit;
  }

  /// The pair coefficients at the current positions (and, implicit drag, every particle's
  /// relaxation rate); returns the explicit bound drag_factor min t_s^ai, or kNoBound when the
  /// drag is implicit.
  double prepare(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box,
                 PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    PassTimer::Scope inner(timer, "drag.pairs");
    pairs_.resize(phases.size());
    if (implicit()) gas_rate_.assign(gas.set->size(), 0.0);
    double ts_min = kNoBound;
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const double value = law_values(model_.drag)[j];
      std::visit(
          [&](const auto& law) {
            ts_min = std::min(ts_min, gas_side(gas, phases[j], box, law, value, pairs_[j]));
          },
          model_.drag);
      if (implicit()) dust_rates(gas, phases[j], pairs_[j]);
    }
    return implicit() ? kNoBound : factor_ * ts_min;
  }

  /// Explicit drag rates from the prepared pairs and the current velocities, added to the
  /// accelerations of both sides (and du/dt of the gas).
  void accelerate(Gas gas, const std::vector<Phase>& phases, PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    for (std::size_t j = 0; j < phases.size(); ++j) {
      Pairs& c = pairs_[j];
      const ParticleSet<Dim>& dust = *phases[j].dust;
      ParticleSet<Dim>& g = *gas.set;
      const CrossList& list = *phases[j].gas_to_dust;
      c.flux.resize(list.pairs());
      const std::size_t n = g.size();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        double acc[Dim] = {};
        double du = 0.0;
        for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
          if (c.k[e] == 0.0) {
            c.flux[e] = 0.0;
            continue;
          }
          const std::uint32_t b = list.indices[e];
          const double u = projected(g, dust, a, b, c, e);
          const double f = c.k[e] * (c.correction.empty() ? u : u - c.correction[e]);
          c.flux[e] = f;
          for (int d = 0; d < Dim; ++d) acc[d] -= dust.m[b] * f * c.rhat[d][e];
          du += dust.m[b] * f * u;
        }
        for (int d = 0; d < Dim; ++d) g.a[d][a] += acc[d];
        if (gas.energy) gas.energy->rate[a] += du;
      }
      gather(g, *phases[j].dust, *phases[j].dust_to_gas, c, phases[j].dust->a);
    }
  }

  /// Relaxes the velocities of the gas and every phase by drag over tau at fixed positions (the
  /// prepared pairs), and heats an adiabatic gas by the kinetic energy lost.
  void relax(Gas gas, const std::vector<Phase>& phases, double tau, PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    PassTimer::Scope inner(timer, "drag.relax");
    ParticleSet<Dim>& g = *gas.set;
    const std::size_t n = g.size();
    for (auto& dv : dv_gas_) dv.assign(n, 0.0);
    dv_dust_.resize(phases.size());
    // 1. Each pair's impulse per unit mass from the velocities at the start, summed on the gas
    // side; 2. the dust side reads them back. Nothing is applied yet.
    for (std::size_t j = 0; j < phases.size(); ++j) {
      Pairs& c = pairs_[j];
      const ParticleSet<Dim>& dust = *phases[j].dust;
      const CrossList& list = *phases[j].gas_to_dust;
      c.flux.resize(list.pairs());
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        double change[Dim] = {};
        for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
          if (c.k[e] == 0.0) {
            c.flux[e] = 0.0;
            continue;
          }
          const std::uint32_t b = list.indices[e];
          const double u = projected(g, dust, a, b, c, e);
          const double u_star = c.correction.empty() ? u : u - c.correction[e];
          const double fraction =
              pairs::relaxed_fraction((gas_rate_[a] + c.dust_rate[b]) * tau);
          const double J = tau * fraction * c.k[e] * u_star;
          c.flux[e] = J;
          for (int d = 0; d < Dim; ++d) change[d] -= dust.m[b] * J * c.rhat[d][e];
        }
        for (int d = 0; d < Dim; ++d) dv_gas_[d][a] += change[d];
      }
      for (auto& dv : dv_dust_[j]) dv.assign(dust.size(), 0.0);
      gather(g, dust, *phases[j].dust_to_gas, c, dv_dust_[j]);
    }
    // 3. The heat of each pair from the midpoint velocities, then the new velocities.
    if (gas.energy)
      for (std::size_t j = 0; j < phases.size(); ++j)
        heat(g, *phases[j].dust, *phases[j].gas_to_dust, pairs_[j], dv_dust_[j],
             gas.energy->value);
    apply(g, dv_gas_);
    for (std::size_t j = 0; j < phases.size(); ++j) apply(*phases[j].dust, dv_dust_[j]);
  }

 private:
  /// The pairs of one phase, per entry of its gas -> dust list.
  struct Pairs {
    std::vector<double> k;                      // k_ai; 0 outside the support of max(h_a, h_i)
    std::array<std::vector<double>, Dim> rhat;  // r_hat_ai = (r_a - r_i)/|r_a - r_i|
    std::vector<double> correction;             // u - u* (eq. 46); empty without reconstruction
    std::vector<double> flux;       // scratch: k u* (explicit) or the relaxed impulse (relax)
    std::vector<double> dust_rate;  // Gamma_i of each particle of the phase (implicit)
  };

  /// u = (v_a - v_i) . r_hat_ai of entry e (the same number seen from either side).
  static double projected(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust, std::size_t a,
                          std::uint32_t b, const Pairs& c, std::uint64_t e) {
    double u = 0.0;
    for (int d = 0; d < Dim; ++d) u += (g.v[d][a] - dust.v[d][b]) * c.rhat[d][e];
    return u;
  }

  static double gershgorin(const double (&T)[Dim][Dim]) {
    double bound = 0.0;
    for (int i = 0; i < Dim; ++i) {
      double row = 0.0;
      for (int j = 0; j < Dim; ++j) row += std::abs(T[i][j]);
      bound = std::max(bound, row);
    }
    return bound;
  }

  /// Fills the pairs of one phase from the gas side; returns min t_s^ai over them. Adds each gas
  /// particle's relaxation rate (implicit drag).
  template <class Law>
  double gas_side(Gas gas, const Phase& ph, const Box<Dim>& box, const Law& law, double value,
                  Pairs& c) {
    const ParticleSet<Dim>& g = *gas.set;
    const ParticleSet<Dim>& dust = *ph.dust;
    const CrossList& list = *ph.gas_to_dust;
    const auto period = image_periods(box);
    const std::size_t n = g.size(), P = list.pairs();
    const bool reconstruct =
        gas.gradients && ph.gradients && model_.reconstruct != Reconstruction::kOff;
    const bool rates = implicit();
    c.k.resize(P);
    for (auto& r : c.rhat) r.resize(P);
    if (reconstruct)
      c.correction.resize(P);
    else
      c.correction.clear();
    double ts_min = kNoBound;
#pragma omp parallel for schedule(guided) reduction(min : ts_min) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double T[Dim][Dim] = {};
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        const std::uint32_t b = list.indices[e];
        double dx[Dim], r2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          dx[d] = g.x[d][a] - dust.x[d][b] - NeighbourList::image(list.images[e], d) * period[d];
          r2 += dx[d] * dx[d];
        }
        const double h = std::max(g.h[a], dust.h[b]);
        if (!(r2 < (K::radius * h) * (K::radius * h)) || r2 == 0.0) {
          c.k[e] = 0.0;
          for (int d = 0; d < Dim; ++d) c.rhat[d][e] = 0.0;
          if (reconstruct) c.correction[e] = 0.0;
          continue;
        }
        const double r = std::sqrt(r2), inv_r = 1.0 / r;
        for (int d = 0; d < Dim; ++d) c.rhat[d][e] = dx[d] * inv_r;
        pairs::DragPairState state{g.rho[a], dust.rho[b], gas.sound_speed[a], 0.0};
        if constexpr (std::is_same_v<Law, Epstein>) state.u = projected(g, dust, a, b, c, e);
        const double rate = pairs::drag_rate_factor(law, value, state, thermal_factor_);
        c.k[e] = Dim * K::D(r, h) * rate;
        ts_min = std::min(ts_min, 1.0 / ((g.rho[a] + dust.rho[b]) * rate));  // t_s^ai (eq. 12)
        if (reconstruct) {
          // S = r_hat^alpha r_hat^beta dv^alpha/dx^beta of each particle (eq. 46).
          const double* Ga = gas.gradients + a * Dim * Dim;
          const double* Gb = ph.gradients + std::size_t(b) * Dim * Dim;
          double Sa = 0.0, Sb = 0.0;
          for (int i = 0; i < Dim; ++i)
            for (int jj = 0; jj < Dim; ++jj) {
              const double rr = c.rhat[i][e] * c.rhat[jj][e];
              Sa += rr * Ga[i * Dim + jj];
              Sb += rr * Gb[i * Dim + jj];
            }
          c.correction[e] = pairs::reconstruction_offset(model_.reconstruct, r, Sa, Sb);
        }
        if (rates) {
          const double w = dust.m[b] * c.k[e];
          for (int i = 0; i < Dim; ++i)
            for (int jj = 0; jj < Dim; ++jj) T[i][jj] += w * c.rhat[i][e] * c.rhat[jj][e];
        }
      }
      if (rates) gas_rate_[a] += gershgorin(T);
    }
    return ts_min;
  }

  /// Gamma_i of every particle of a phase, from its pairs as the gas side stored them.
  void dust_rates(Gas gas, const Phase& ph, Pairs& c) const {
    const ParticleSet<Dim>& g = *gas.set;
    const CrossList& list = *ph.dust_to_gas;
    const std::size_t n = ph.dust->size();
    c.dust_rate.resize(n);
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t b = 0; b < n; ++b) {
      double T[Dim][Dim] = {};
      for (std::uint64_t e = list.offsets[b]; e < list.offsets[b + 1]; ++e) {
        const std::uint64_t src = list.source[e];
        const double w = g.m[list.indices[e]] * c.k[src];
        for (int i = 0; i < Dim; ++i)
          for (int jj = 0; jj < Dim; ++jj) T[i][jj] += w * c.rhat[i][src] * c.rhat[jj][src];
      }
      c.dust_rate[b] = gershgorin(T);
    }
  }

  /// The dust side of each pair's flux: out_i += sum_a m_a flux_ai r_hat_ai.
  static void gather(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust,
                     const CrossList& list, const Pairs& c,
                     std::array<std::vector<double>, Dim>& out) {
    const std::size_t n = dust.size();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t b = 0; b < n; ++b) {
      double sum[Dim] = {};
      for (std::uint64_t e = list.offsets[b]; e < list.offsets[b + 1]; ++e) {
        const std::uint64_t src = list.source[e];
        const double f = g.m[list.indices[e]] * c.flux[src];
        for (int d = 0; d < Dim; ++d) sum[d] += f * c.rhat[d][src];
      }
      for (int d = 0; d < Dim; ++d) out[d][b] += sum[d];
    }
  }

  /// Heat of the gas from its pairs with one phase: -sum_i m_i dv_ai . (vbar_a - vbar_i) per unit
  /// mass, with dv_ai = -J r_hat the pair's impulse per unit mass of the partner.
  void heat(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust, const CrossList& list,
            const Pairs& c, const std::array<std::vector<double>, Dim>& dv_dust,
            std::vector<double>& u) const {
    const std::size_t n = g.size();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double q = 0.0;
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        if (c.k[e] == 0.0) continue;
        const std::uint32_t b = list.indices[e];
        double w = 0.0;
        for (int d = 0; d < Dim; ++d) {
          const double vbar_a = g.v[d][a] + 0.5 * dv_gas_[d][a];
          const double vbar_b = dust.v[d][b] + 0.5 * dv_dust[d][b];
          w += c.rhat[d][e] * (vbar_a - vbar_b);
        }
        q += dust.m[b] * c.flux[e] * w;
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
  double thermal_factor_;  // v_th / c_s = sqrt(8/(pi gamma)) (Epstein)
  std::vector<Pairs> pairs_;
  std::vector<double> gas_rate_;  // Gamma_a of each gas particle, summed over the phases
  // Scratch of relax(): velocity changes of the gas and of each phase.
  std::array<std::vector<double>, Dim> dv_gas_;
  std::vector<std::array<std::vector<double>, Dim>> dv_dust_;
};

}  // namespace multigrain::solver
