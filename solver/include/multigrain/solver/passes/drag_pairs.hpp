// The pair machinery shared by the two drag updates (the explicit rates, drag_pass.hpp; the
// implicit relaxation, drag_relaxer.hpp): the views of the gas and of a dust phase, and the
// evaluation of every pair of a particle into per-thread scratch.
//
// Pair coefficient k_ai = nu D_ai(h) / ((rho_a + rho_i) t_s^ai), with D the double-hump kernel
// normalised in nu dimensions and h = max(h_a, h_i): the larger smoothing length, as Phantom
// does, so both particles see the pair alike (the pair term stays antisymmetric) and D spans
// the sparser phase's spacing. Then dv_a/dt = -sum_i m_i k_ai u*_ai r_hat, dv_i/dt = +sum_a m_a
// k_ai u*_ai r_hat (the same expression seen from either side: momentum is exchanged pairwise),
// du_a/dt = sum_i m_i k_ai u*_ai u_ai (eq. 11, written with the raw u so that the kinetic energy
// lost is exactly the heat gained).
//
// Each side gathers its own sums over its own list (gas -> dust, and its transpose), in a fixed
// order, so the result does not depend on the thread count. A pair is evaluated once, from the
// gas side: each gas particle's pairs go into a small per-thread scratch by a vectorised loop
// (geometry, kernel, stopping time, reconstruction) and are reduced by a second; the one number
// the dust side needs (its explicit rate k u* or its impulse J) is kept per pair, stored in the
// order of the transposed list so the dust side reads it in order, recomputing only the
// direction (r_ia = -r_ai exactly), so momentum is exchanged exactly. (Keeping the whole pair
// instead made the pass memory-bound; evaluating it again from the dust side doubled its cost.) The
// relaxation rates of the implicit update are evaluated at each evaluation of the state (as the
// density is), Epstein's supersonic correction with that state's velocities: the dust's by a pass
// of their own, the gas's with its pair impulses (the same positions, so the same values).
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
#include "multigrain/solver/pairs/geometry.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class DragPairs {
 public:
  using K = Kernel<Shape, Dim>;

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
  DragPairs(TwoFluid model, double gamma)
      : model_(std::move(model)), thermal_factor_(std::sqrt(8.0 / (std::numbers::pi * gamma))) {}

  [[nodiscard]] const TwoFluid& model() const { return model_; }

  /// Calls f(law, value) with phase j's drag law and value.
  template <class F>
  void for_law(std::size_t j, F&& f) const {
    const double value = law_values(model_.drag)[j];
    std::visit(
        [&](const auto& law) { f.template operator()<std::decay_t<decltype(law)>>(law, value); },
        model_.drag);
  }
  /// The same with the reconstruction mode of the pair (off without gradients) fixed at compile
  /// time: a run-time switch inside the pair loops kept them from vectorising.
  template <class F>
  void for_law_and_mode(const Gas& gas, const Phase& ph, std::size_t j, F&& f) const {
    const bool reconstruct =
        gas.gradients && ph.gradients && model_.reconstruct != Reconstruction::kOff;
    const Reconstruction mode = reconstruct ? model_.reconstruct : Reconstruction::kOff;
    for_law(j, [&]<class Law>(const Law& law, double value) {
      switch (mode) {
        case Reconstruction::kLinear:
          f.template operator()<Law, Reconstruction::kLinear>(law, value);
          return;
        case Reconstruction::kMc:
          f.template operator()<Law, Reconstruction::kMc>(law, value);
          return;
        case Reconstruction::kOff:
          break;
      }
      f.template operator()<Law, Reconstruction::kOff>(law, value);
    });
  }

  /// One particle's pairs, evaluated into per-thread scratch (stage 1 of every pair loop).
  struct Scratch {
    std::vector<double> data;
    double *k = nullptr, *rate = nullptr, *u = nullptr, *u_star = nullptr;
    std::array<double*, Dim> rhat{};
    void size_for(std::size_t count) {
      if (data.size() < (4 + Dim) * count) data.resize((4 + Dim) * count);
      k = data.data();
      rate = k + count;
      u = rate + count;
      u_star = u + count;
      for (int d = 0; d < Dim; ++d) rhat[d] = u_star + (d + 1) * count;
    }
  };

  /// The lists and sets of one side of a phase: `self` gathers over its entries in `list`,
  /// partners in `other`.
  struct Side {
    const ParticleSet<Dim>* self;
    const ParticleSet<Dim>* other;
    const CrossList* list;
    const double* grad_self;
    const double* grad_other;
  };
  /// Particle s's entries on its side, as both pair loops read them: the count (w sized for
  /// it), its partners' indices and images, the partners' positions and its own. One place, so
  /// that evaluate_pairs and directions compute the same separations to the bit.
  struct Entries {
    std::size_t count;
    const std::uint32_t* idx;
    const std::uint32_t* img;
    std::array<const double*, Dim> pos;
    std::array<double, Dim> xs;
  };
  static Entries entries(const Side& sd, std::size_t s, Scratch& w) {
    const std::uint64_t begin = sd.list->offsets[s];
    Entries en{sd.list->end(s) - begin,
               sd.list->indices.data() + begin,
               sd.list->images.data() + begin,
               {},
               {}};
    for (int d = 0; d < Dim; ++d) {
      en.pos[d] = sd.other->x[d].data();
      en.xs[d] = sd.self->x[d][s];
    }
    w.size_for(en.count);
    return en;
  }

  template <bool kGasSide>
  static Side side(const Gas& gas, const Phase& ph) {
    if constexpr (kGasSide)
      return {gas.set, ph.dust, ph.gas_to_dust, gas.gradients, ph.gradients};
    else
      return {ph.dust, gas.set, ph.dust_to_gas, ph.gradients, gas.gradients};
  }

  /// Stage 1: k_sb, the drag rate factor, u = (v_s - v_b) . r_hat_sb, u* and r_hat_sb of every
  /// entry of particle s, into w (entry e at index e - offsets[s]); returns the count. Entries
  /// outside the support of max(h_s, h_b) get k = 0 and r_hat = 0 (branch-free, so it
  /// vectorises). Gas and dust roles are kept whichever side s is on, so both sides compute the
  /// same numbers for a pair. kRatesOnly: k, the rate and r_hat alone (for the relaxation
  /// rates; u and u* are left unset).
  template <bool kGasSide, class Law, Reconstruction kMode, bool kRatesOnly = false>
  std::size_t evaluate_pairs(const Gas& gas, const Side& sd, std::size_t s,
                             const std::array<double, Dim>& period, const Law& law, double value,
                             Scratch& w) const {
    const ParticleSet<Dim>& self = *sd.self;
    const ParticleSet<Dim>& other = *sd.other;
    const auto [count, idx, img, pos, xs] = entries(sd, s, w);
    std::array<const double*, Dim> vel;
    std::array<double, Dim> vs;
    for (int d = 0; d < Dim; ++d) {
      vel[d] = other.v[d].data();
      vs[d] = self.v[d][s];
    }
    const double *h_o = other.h.data(), *rho_o = other.rho.data();
    const double hs = self.h[s], rho_s = self.rho[s];
    const double* cs_gas = gas.sound_speed;
    const double cs_s = kGasSide ? cs_gas[s] : 0.0;
    constexpr bool kReconstruct = kMode != Reconstruction::kOff;
    // The relaxation rates need only k (and r_hat): u only where the law depends on it.
    constexpr bool kNeedsU = !kRatesOnly || Law::kDependsOnPairVelocity;
    static_assert(!kRatesOnly || !kReconstruct);
    const double* Gs = kReconstruct ? sd.grad_self + s * Dim * Dim : nullptr;
    const double* G_o = sd.grad_other;
    // Hoisted: the kernel's normalisation is a function-local static (a guard check per pair).
    const double hump = Dim * K::hump_norm(), thermal = thermal_factor_;
    double *k = w.k, *rate_of = w.rate, *u_of = w.u, *us_of = w.u_star;
    std::array<double*, Dim> rhat = w.rhat;
#pragma omp simd
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t b = idx[j];
      double dx[Dim];
      const double r2 = pairs::separation<Dim>(xs, pos, b, img[j], period, dx);
      const double inv_h = 1.0 / std::max(hs, h_o[b]);
      const double r = std::sqrt(r2), q = r * inv_h;
      const bool inside = (q < K::radius) & (r2 > 0.0);
      const double inv_r = inside ? 1.0 / (inside ? r : 1.0) : 0.0;
      double rh[Dim], u = 0.0;
      for (int d = 0; d < Dim; ++d) {
        rh[d] = dx[d] * inv_r;
        rhat[d][j] = rh[d];
        if constexpr (kNeedsU) u += (vs[d] - vel[d][b]) * rh[d];
      }
      const pairs::DragPairState state{kGasSide ? rho_s : rho_o[b], kGasSide ? rho_o[b] : rho_s,
                                       kGasSide ? cs_s : cs_gas[b], u};
      const double rate = pairs::drag_rate_factor(law, value, state, thermal);
      double hpow = inv_h;
      for (int d = 1; d < Dim; ++d) hpow *= inv_h;
      k[j] = inside ? hump * hpow * q * q * Shape::f(q) * rate : 0.0;
      rate_of[j] = rate;
      if constexpr (!kRatesOnly) u_of[j] = u;
      double offset = 0.0;
      if constexpr (kReconstruct) {
        // S = r_hat^alpha r_hat^beta dv^alpha/dx^beta of each particle (eq. 46), in gas-dust
        // order.
        const double* Gb = G_o + std::size_t(b) * Dim * Dim;
        double S_self = 0.0, S_other = 0.0;
        for (int i = 0; i < Dim; ++i)
          for (int jj = 0; jj < Dim; ++jj) {
            const double rr = rh[i] * rh[jj];
            S_self += rr * Gs[i * Dim + jj];
            S_other += rr * Gb[i * Dim + jj];
          }
        offset = kGasSide ? pairs::reconstruction_offset<kMode>(r, S_self, S_other)
                          : pairs::reconstruction_offset<kMode>(r, S_other, S_self);
      }
      if constexpr (!kRatesOnly) us_of[j] = u - offset;
    }
    return count;
  }

  /// The largest Gershgorin row sum of the symmetric tensor with upper entries t.
  static double gershgorin(double t00, double t01, double t02, double t11, double t12, double t22) {
    if constexpr (Dim == 1)
      return std::abs(t00);
    else if constexpr (Dim == 2)
      return std::max(std::abs(t00), std::abs(t11)) + std::abs(t01);
    else
      return std::max({std::abs(t00) + std::abs(t01) + std::abs(t02),
                       std::abs(t01) + std::abs(t11) + std::abs(t12),
                       std::abs(t02) + std::abs(t12) + std::abs(t22)});
  }

  /// The directions r_hat_sb of particle s's entries into w.rhat (no kernel: for the side that
  /// reads the pair's value); the same operations as evaluate_pairs, so the same bits.
  static std::size_t directions(const Side& sd, std::size_t s,
                                const std::array<double, Dim>& period, Scratch& w) {
    const auto [count, idx, img, pos, xs] = entries(sd, s, w);
    std::array<double*, Dim> rhat = w.rhat;
#pragma omp simd
    for (std::size_t j = 0; j < count; ++j) {
      double dx[Dim];
      const double r2 = pairs::separation<Dim>(xs, pos, idx[j], img[j], period, dx);
      const double r = std::sqrt(r2);
      const double inv_r = r2 > 0.0 ? 1.0 / (r2 > 0.0 ? r : 1.0) : 0.0;
      for (int d = 0; d < Dim; ++d) rhat[d][j] = dx[d] * inv_r;
    }
    return count;
  }

  /// Gamma of one particle from its evaluated pairs in w: the Gershgorin bound of sum_b m_b k
  /// r_hat r_hat over them (ib: the partners' indices).
  static double relaxation_rate(const Scratch& w, const double* m_o, const std::uint32_t* ib,
                                std::size_t count) {
    double t00 = 0.0, t01 = 0.0, t02 = 0.0, t11 = 0.0, t12 = 0.0, t22 = 0.0;
#pragma omp simd reduction(+ : t00, t01, t02, t11, t12, t22)
    for (std::size_t j = 0; j < count; ++j) {
      const double c = m_o[ib[j]] * w.k[j];
      t00 += c * w.rhat[0][j] * w.rhat[0][j];
      if constexpr (Dim > 1) {
        t01 += c * w.rhat[0][j] * w.rhat[1][j];
        t11 += c * w.rhat[1][j] * w.rhat[1][j];
      }
      if constexpr (Dim > 2) {
        t02 += c * w.rhat[0][j] * w.rhat[2][j];
        t12 += c * w.rhat[1][j] * w.rhat[2][j];
        t22 += c * w.rhat[2][j] * w.rhat[2][j];
      }
    }
    return gershgorin(t00, t01, t02, t11, t12, t22);
  }

  /// The dust side of a phase's pairs: out_i -= sum_a m_a f_ai r_hat_ia, f the value each pair
  /// kept (`kept`, in the order of the dust -> gas list: its explicit rate k u*, or its relaxed
  /// impulse J). With `pair_heat` (a relaxation of an adiabatic gas, out the phase's velocity
  /// changes; sized to the list's pairs): each pair's share -m_i J r_hat_ai . dv_i/2 of its gas
  /// particle's heat, kept per pair.
  void dust_side(const Gas& gas, const Phase& ph, const Box<Dim>& box, const double* kept,
                 std::array<std::vector<double>, Dim>& out, double* pair_heat = nullptr) const {
    const Side sd = side<false>(gas, ph);
    const auto period = image_periods(box);
    const double* m_o = sd.other->m.data();
    const std::uint32_t* idx = sd.list->indices.data();
    const std::uint64_t* src = sd.list->source.data();
    const std::size_t n = sd.self->size();
#pragma omp parallel if (n > kSerialBelow)
    {
      Scratch w;
#pragma omp for schedule(guided)
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t count = directions(sd, s, period, w);
        const std::uint64_t begin = sd.list->offsets[s];
        const std::uint32_t* ib = idx + begin;
        const std::uint64_t* sb = src + begin;
        const double* fb = kept + begin;
        double s0 = 0.0, s1 = 0.0, s2 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2)
        for (std::size_t j = 0; j < count; ++j) {
          const double mf = m_o[ib[j]] * fb[j];
          s0 -= mf * w.rhat[0][j];
          if constexpr (Dim > 1) s1 -= mf * w.rhat[1][j];
          if constexpr (Dim > 2) s2 -= mf * w.rhat[2][j];
        }
        const double sum[3] = {s0, s1, s2};
        for (int d = 0; d < Dim; ++d) out[d][s] += sum[d];
        if (pair_heat) {
          // r_hat_ia = -r_hat_ai: the share -m_i J r_hat_ai . dv_i/2 is +m_i J r_hat_ia . dv_i/2.
          double dv_s[Dim];
          for (int d = 0; d < Dim; ++d) dv_s[d] = out[d][s];
          const double half_m = 0.5 * sd.self->m[s];
#pragma omp simd
          for (std::size_t j = 0; j < count; ++j) {
            double dot = 0.0;
            for (int d = 0; d < Dim; ++d) dot += w.rhat[d][j] * dv_s[d];
            pair_heat[sb[j]] = half_m * fb[j] * dot;
          }
        }
      }
    }
  }

  static void apply(ParticleSet<Dim>& p, const std::array<std::vector<double>, Dim>& dv) {
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a)
      for (int d = 0; d < Dim; ++d) p.v[d][a] += dv[d][a];
  }

 private:
  TwoFluid model_;
  double thermal_factor_;  // v_th / c_s = sqrt(8/(pi gamma)) (Epstein)
};

}  // namespace multigrain::solver
