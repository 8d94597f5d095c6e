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
            ts_min = std::min(ts_min, gas_side_of(gas, phases[j], box, law, value, pairs_[j]));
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
      const View v = view(g, dust, list, c);
      double* const du_dt = gas.energy ? gas.energy->rate.data() : nullptr;
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        double va[Dim];
        for (int d = 0; d < Dim; ++d) va[d] = g.v[d][a];
        double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0, du = 0.0;
        // Entries outside the support carry k = 0 (and r_hat = 0): no branch, so it vectorises.
#pragma omp simd reduction(+ : acc0, acc1, acc2, du)
        for (std::uint64_t e = v.offsets[a]; e < v.offsets[a + 1]; ++e) {
          const std::uint32_t b = v.idx[e];
          double u = 0.0;
          for (int d = 0; d < Dim; ++d) u += (va[d] - v.vel[d][b]) * v.rhat[d][e];
          const double f = v.k[e] * (v.corr ? u - v.corr[e] : u);
          v.flux[e] = f;
          const double mf = v.mass[b] * f;
          acc0 -= mf * v.rhat[0][e];
          if constexpr (Dim > 1) acc1 -= mf * v.rhat[1][e];
          if constexpr (Dim > 2) acc2 -= mf * v.rhat[2][e];
          du += mf * u;
        }
        const double acc[3] = {acc0, acc1, acc2};
        for (int d = 0; d < Dim; ++d) g.a[d][a] += acc[d];
        if (du_dt) du_dt[a] += du;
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
    em_gas_.resize(n);
    for (std::size_t a = 0; a < n; ++a) em_gas_[a] = std::expm1(-gas_rate_[a] * tau);
    // 1. Each pair's impulse per unit mass from the velocities at the start, summed on the gas
    // side; 2. the dust side reads them back. Nothing is applied yet.
    for (std::size_t j = 0; j < phases.size(); ++j) {
      Pairs& c = pairs_[j];
      const ParticleSet<Dim>& dust = *phases[j].dust;
      const CrossList& list = *phases[j].gas_to_dust;
      c.flux.resize(list.pairs());
      // e^-(Gamma_a + Gamma_i) tau = e^-Gamma_a tau e^-Gamma_i tau: the exponentials per particle,
      // not per pair; with em = expm1(-Gamma tau), 1 - e^-x = -(em_a + em_i + em_a em_i) without
      // cancellation for small x.
      em_dust_.resize(dust.size());
      for (std::size_t b = 0; b < dust.size(); ++b) em_dust_[b] = std::expm1(-c.dust_rate[b] * tau);
      const View v = view(g, dust, list, c);
      const double* const rate_d = c.dust_rate.data();
      const double* const em_d = em_dust_.data();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        double va[Dim];
        for (int d = 0; d < Dim; ++d) va[d] = g.v[d][a];
        const double rate_a = gas_rate_[a], em_a = em_gas_[a];
        double ch0 = 0.0, ch1 = 0.0, ch2 = 0.0;
#pragma omp simd reduction(+ : ch0, ch1, ch2)
        for (std::uint64_t e = v.offsets[a]; e < v.offsets[a + 1]; ++e) {
          const std::uint32_t b = v.idx[e];
          double u = 0.0;
          for (int d = 0; d < Dim; ++d) u += (va[d] - v.vel[d][b]) * v.rhat[d][e];
          const double u_star = v.corr ? u - v.corr[e] : u;
          // phi(x) = (1 - e^-x)/x; x = 0 only where every k of the particle is 0 (J = 0 anyway).
          const double x = (rate_a + rate_d[b]) * tau, em_b = em_d[b];
          const double fraction = -(em_a + em_b + em_a * em_b) / (x > 0.0 ? x : 1.0);
          const double J = tau * fraction * v.k[e] * u_star;
          v.flux[e] = J;
          const double mJ = v.mass[b] * J;
          ch0 -= mJ * v.rhat[0][e];
          if constexpr (Dim > 1) ch1 -= mJ * v.rhat[1][e];
          if constexpr (Dim > 2) ch2 -= mJ * v.rhat[2][e];
        }
        const double ch[3] = {ch0, ch1, ch2};
        for (int d = 0; d < Dim; ++d) dv_gas_[d][a] += ch[d];
      }
      for (auto& dv : dv_dust_[j]) dv.assign(dust.size(), 0.0);
      gather(g, dust, *phases[j].dust_to_gas, c, dv_dust_[j]);
    }
    // 3. The heat of each pair from the midpoint velocities, then the new velocities.
    if (gas.energy)
      for (std::size_t j = 0; j < phases.size(); ++j)
        heat(g, *phases[j].dust, *phases[j].gas_to_dust, pairs_[j], dv_dust_[j], gas.energy->value);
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

  /// Raw pointers for the vectorised entry loops of one phase, seen from the gas side: the
  /// list, the dust velocities and masses, the stored pairs.
  struct View {
    const std::uint64_t* offsets;
    const std::uint32_t* idx;
    std::array<const double*, Dim> vel;
    const double* mass;
    const double* k;
    std::array<const double*, Dim> rhat;
    const double* corr;  // nullptr without reconstruction
    double* flux;
  };
  static View view(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust, const CrossList& list,
                   Pairs& c) {
    (void)g;
    View v{list.offsets.data(), list.indices.data(), {}, dust.m.data(), c.k.data(), {},
           c.correction.empty() ? nullptr : c.correction.data(), c.flux.data()};
    for (int d = 0; d < Dim; ++d) {
      v.vel[d] = dust.v[d].data();
      v.rhat[d] = c.rhat[d].data();
    }
    return v;
  }

  /// The largest Gershgorin row sum of the symmetric tensor with upper entries t (row-major:
  /// t00; or t00 t01 t02 t11 t12 t22).
  static double gershgorin(double t00, double t01, double t02, double t11, double t12,
                           double t22) {
    if constexpr (Dim == 1) return std::abs(t00);
    else if constexpr (Dim == 2) return std::max(std::abs(t00), std::abs(t11)) + std::abs(t01);
    else
      return std::max({std::abs(t00) + std::abs(t01) + std::abs(t02),
                       std::abs(t01) + std::abs(t11) + std::abs(t12),
                       std::abs(t02) + std::abs(t12) + std::abs(t22)});
  }

  /// gas_side with the reconstruction mode and the rates fixed at compile time (a run-time
  /// switch inside the entry loop kept it from vectorising).
  template <class Law>
  double gas_side_of(Gas gas, const Phase& ph, const Box<Dim>& box, const Law& law, double value,
                     Pairs& c) {
    const bool reconstruct =
        gas.gradients && ph.gradients && model_.reconstruct != Reconstruction::kOff;
    const Reconstruction mode = reconstruct ? model_.reconstruct : Reconstruction::kOff;
    const auto with = [&]<Reconstruction kMode>() {
      return implicit() ? gas_side<Law, kMode, true>(gas, ph, box, law, value, c)
                        : gas_side<Law, kMode, false>(gas, ph, box, law, value, c);
    };
    switch (mode) {
      case Reconstruction::kLinear:
        return with.template operator()<Reconstruction::kLinear>();
      case Reconstruction::kMc:
        return with.template operator()<Reconstruction::kMc>();
      case Reconstruction::kOff:
        break;
    }
    return with.template operator()<Reconstruction::kOff>();
  }

  /// Fills the pairs of one phase from the gas side; returns min t_s^ai over them. Adds each gas
  /// particle's relaxation rate (implicit drag, kRates). Branch-free over the entries (outside
  /// the support k = 0 and r_hat = 0), so the entry loop vectorises.
  template <class Law, Reconstruction kMode, bool kRates>
  double gas_side(Gas gas, const Phase& ph, const Box<Dim>& box, const Law& law, double value,
                  Pairs& c) {
    const ParticleSet<Dim>& g = *gas.set;
    const ParticleSet<Dim>& dust = *ph.dust;
    const CrossList& list = *ph.gas_to_dust;
    const auto period = image_periods(box);
    const std::size_t n = g.size(), P = list.pairs();
    constexpr bool reconstruct = kMode != Reconstruction::kOff;
    c.k.resize(P);
    for (auto& r : c.rhat) r.resize(P);
    if constexpr (reconstruct)
      c.correction.resize(P);
    else
      c.correction.clear();
    // Hoisted: the kernel's normalisation is a function-local static (a guard check per pair).
    const double hump = Dim * K::hump_norm(), thermal = thermal_factor_;
    std::array<const double*, Dim> pos, vel_d;
    std::array<double*, Dim> rhat;
    for (int d = 0; d < Dim; ++d) {
      pos[d] = dust.x[d].data();
      vel_d[d] = dust.v[d].data();
      rhat[d] = c.rhat[d].data();
    }
    const std::uint32_t *idx = list.indices.data(), *img = list.images.data();
    const double *h_d = dust.h.data(), *rho_d = dust.rho.data(), *m_d = dust.m.data();
    const double* grad_d = reconstruct ? ph.gradients : nullptr;
    double *k = c.k.data(), *corr = reconstruct ? c.correction.data() : nullptr;
    double ts_min = kNoBound;
#pragma omp parallel for schedule(guided) reduction(min : ts_min) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      std::array<double, Dim> xa, va;
      for (int d = 0; d < Dim; ++d) {
        xa[d] = g.x[d][a];
        va[d] = g.v[d][a];
      }
      const double ha = g.h[a], rho_a = g.rho[a], cs_a = gas.sound_speed[a];
      const double* Ga = reconstruct ? gas.gradients + a * Dim * Dim : nullptr;
      double t00 = 0.0, t01 = 0.0, t02 = 0.0, t11 = 0.0, t12 = 0.0, t22 = 0.0, ts = kNoBound;
#pragma omp simd reduction(+ : t00, t01, t02, t11, t12, t22) reduction(min : ts)
      for (std::uint64_t e = list.offsets[a]; e < list.offsets[a + 1]; ++e) {
        const std::uint32_t b = idx[e];
        double dx[Dim];
        const double r2 = pairs::separation<Dim>(xa, pos, b, img[e], period, dx);
        const double inv_h = 1.0 / std::max(ha, h_d[b]);
        const double r = std::sqrt(r2), q = r * inv_h;
        const bool inside = (q < K::radius) & (r2 > 0.0);
        const double inv_r = inside ? 1.0 / (inside ? r : 1.0) : 0.0;
        double rh[Dim];
        for (int d = 0; d < Dim; ++d) rhat[d][e] = rh[d] = dx[d] * inv_r;
        pairs::DragPairState state{rho_a, rho_d[b], cs_a, 0.0};
        if constexpr (std::is_same_v<Law, Epstein>) {
          double u = 0.0;
          for (int d = 0; d < Dim; ++d) u += (va[d] - vel_d[d][b]) * rh[d];
          state.u = u;
        }
        const double rate = pairs::drag_rate_factor(law, value, state, thermal);
        double hpow = inv_h;
        for (int d = 1; d < Dim; ++d) hpow *= inv_h;
        const double kk = inside ? hump * hpow * q * q * Shape::f(q) * rate : 0.0;
        k[e] = kk;
        // t_s^ai (eq. 12) of the pairs in the support.
        ts = std::min(ts, inside ? 1.0 / ((rho_a + rho_d[b]) * rate) : kNoBound);
        if constexpr (reconstruct) {
          // S = r_hat^alpha r_hat^beta dv^alpha/dx^beta of each particle (eq. 46).
          const double* Gb = grad_d + std::size_t(b) * Dim * Dim;
          double Sa = 0.0, Sb = 0.0;
          for (int i = 0; i < Dim; ++i)
            for (int jj = 0; jj < Dim; ++jj) {
              const double rr = rh[i] * rh[jj];
              Sa += rr * Ga[i * Dim + jj];
              Sb += rr * Gb[i * Dim + jj];
            }
          corr[e] = pairs::reconstruction_offset<kMode>(r, Sa, Sb);
        }
        if constexpr (kRates) {
          const double w = m_d[b] * kk;
          t00 += w * rh[0] * rh[0];
          if constexpr (Dim > 1) {
            t01 += w * rh[0] * rh[1];
            t11 += w * rh[1] * rh[1];
          }
          if constexpr (Dim > 2) {
            t02 += w * rh[0] * rh[2];
            t12 += w * rh[1] * rh[2];
            t22 += w * rh[2] * rh[2];
          }
        }
      }
      ts_min = std::min(ts_min, ts);
      if constexpr (kRates) gas_rate_[a] += gershgorin(t00, t01, t02, t11, t12, t22);
    }
    return ts_min;
  }

  /// Gamma_i of every particle of a phase, from its pairs as the gas side stored them.
  void dust_rates(Gas gas, const Phase& ph, Pairs& c) const {
    const CrossList& list = *ph.dust_to_gas;
    const std::size_t n = ph.dust->size();
    c.dust_rate.resize(n);
    const double *m_g = gas.set->m.data(), *k = c.k.data();
    const std::uint32_t* idx = list.indices.data();
    const std::uint64_t* src = list.source.data();
    std::array<const double*, Dim> rhat;
    for (int d = 0; d < Dim; ++d) rhat[d] = c.rhat[d].data();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t b = 0; b < n; ++b) {
      double t00 = 0.0, t01 = 0.0, t02 = 0.0, t11 = 0.0, t12 = 0.0, t22 = 0.0;
#pragma omp simd reduction(+ : t00, t01, t02, t11, t12, t22)
      for (std::uint64_t e = list.offsets[b]; e < list.offsets[b + 1]; ++e) {
        const std::uint64_t s = src[e];
        const double w = m_g[idx[e]] * k[s];
        double rh[Dim];
        for (int d = 0; d < Dim; ++d) rh[d] = rhat[d][s];
        t00 += w * rh[0] * rh[0];
        if constexpr (Dim > 1) {
          t01 += w * rh[0] * rh[1];
          t11 += w * rh[1] * rh[1];
        }
        if constexpr (Dim > 2) {
          t02 += w * rh[0] * rh[2];
          t12 += w * rh[1] * rh[2];
          t22 += w * rh[2] * rh[2];
        }
      }
      c.dust_rate[b] = gershgorin(t00, t01, t02, t11, t12, t22);
    }
  }

  /// The dust side of each pair's flux: out_i += sum_a m_a flux_ai r_hat_ai.
  static void gather(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust,
                     const CrossList& list, const Pairs& c,
                     std::array<std::vector<double>, Dim>& out) {
    const std::size_t n = dust.size();
    const double *m_g = g.m.data(), *flux = c.flux.data();
    const std::uint32_t* idx = list.indices.data();
    const std::uint64_t* src = list.source.data();
    std::array<const double*, Dim> rhat;
    for (int d = 0; d < Dim; ++d) rhat[d] = c.rhat[d].data();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t b = 0; b < n; ++b) {
      double s0 = 0.0, s1 = 0.0, s2 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2)
      for (std::uint64_t e = list.offsets[b]; e < list.offsets[b + 1]; ++e) {
        const std::uint64_t s = src[e];
        const double f = m_g[idx[e]] * flux[s];
        s0 += f * rhat[0][s];
        if constexpr (Dim > 1) s1 += f * rhat[1][s];
        if constexpr (Dim > 2) s2 += f * rhat[2][s];
      }
      const double sum[3] = {s0, s1, s2};
      for (int d = 0; d < Dim; ++d) out[d][b] += sum[d];
    }
  }

  /// Heat of the gas from its pairs with one phase: -sum_i m_i dv_ai . (vbar_a - vbar_i) per unit
  /// mass, with dv_ai = -J r_hat the pair's impulse per unit mass of the partner.
  void heat(const ParticleSet<Dim>& g, const ParticleSet<Dim>& dust, const CrossList& list,
            Pairs& c, const std::array<std::vector<double>, Dim>& dv_dust,
            std::vector<double>& u) const {
    const std::size_t n = g.size();
    const View v = view(g, dust, list, c);
    std::array<const double*, Dim> dvd;
    for (int d = 0; d < Dim; ++d) dvd[d] = dv_dust[d].data();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double vbar_a[Dim];
      for (int d = 0; d < Dim; ++d) vbar_a[d] = g.v[d][a] + 0.5 * dv_gas_[d][a];
      double q = 0.0;
#pragma omp simd reduction(+ : q)
      for (std::uint64_t e = v.offsets[a]; e < v.offsets[a + 1]; ++e) {
        const std::uint32_t b = v.idx[e];
        double w = 0.0;
        for (int d = 0; d < Dim; ++d)
          w += v.rhat[d][e] * (vbar_a[d] - (v.vel[d][b] + 0.5 * dvd[d][b]));
        q += v.mass[b] * v.flux[e] * w;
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
  std::vector<double> em_gas_, em_dust_;  // expm1(-Gamma tau) per particle
};

}  // namespace multigrain::solver
