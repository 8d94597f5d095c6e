// Two-fluid gas-dust drag between the gas set and each dust phase's set (the paper's eqs. 9-12
// with the velocity reconstruction 44-47; pairs/drag.hpp), over the cross lists of the sets
// (their cores while these cover both sets: a quarter of a list's entries lie in its skin).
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
//
// Two updates:
// - accelerate(): explicit rates, added to a (and du/dt); the step must stay below the stopping
//   time, the bound returned is drag_factor min_pairs t_s^ai (Phantom: 0.9).
// - relax(tau): a stiff-safe update of the velocities over tau at fixed positions (our own
//   scheme, in the spirit of the pairwise exponential of Loren-Aguilar & Bate 2014, MNRAS 443,
//   927). Each particle's relaxation rate Gamma_a bounds the largest eigenvalue of sum_i m_i k
//   r_hat r_hat (Gershgorin on the tensor; for the gas, over its pairs with the phase being
//   relaxed: several phases relax in turn, see relax()); each pair then delivers the fraction
//   phi((Gamma_a + Gamma_i) tau) = (1 - e^-x)/x of its explicit impulse, computed from the
//   velocities at the start. Pair impulses stay antisymmetric (momentum to
//   round-off); a particle moves by at most the fraction Gamma_a/(Gamma_a + Gamma_i) < 1 of its
//   relative velocities (stable for any tau/t_s, no overshoot); a uniform mixture on a lattice
//   relaxes exactly as e^-(Gamma_g + Gamma_d) tau, and as t_s -> 0 both phases go to the
//   barycentric velocity (the terminal behaviour). The heat of each pair is -m_a dv_ai . (vbar_a
//   - vbar_i) with vbar the mean of the old and new velocities: that is the pair's share of the
//   exact kinetic-energy change, so total energy is conserved to round-off.
//   The other forces enter the relaxation, as in Loren-Aguilar & Bate 2015 (MNRAS 454, 4114):
//   each half-kick of the leapfrog is relaxed with its acceleration a, so that a pair's relative
//   velocity follows the exact two-body solution du/dt = da - x/tau u, u(tau) = u0 e^-x + da
//   tau phi(x), and reaches the terminal drift da t_s when the drag is stiff (a split kick then
//   relax would leave the relative velocity of the kick, da tau, for the whole drift). The pair
//   impulse is then J = tau k (phi u* + tau psi da), psi(x) = (1 - phi)/x, from the velocities
//   before the kick; or J = tau k (phi u* + tau (psi - phi) da) from those after it.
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

  /// Implicit drag: every dust particle's relaxation rate at the current state, for the relax()
  /// calls until the next evaluation (the particles do not drift in between; the gas's rates
  /// come with its pair impulses, from the same positions). A no-op for explicit drag.
  void prepare(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box, PassTimer& timer) {
    if (!implicit()) return;
    PassTimer::Scope s(timer, "drag");
    PassTimer::Scope inner(timer, "drag.rates");
    dust_rate_.resize(phases.size());
    for (std::size_t j = 0; j < phases.size(); ++j)
      for_law(j, [&]<class Law>(const Law& law, double value) {
        dust_rates<Law>(gas, phases[j], box, law, value, dust_rate_[j]);
      });
  }

  /// Explicit drag rates at the current state, added to the accelerations of both sides (and
  /// du/dt of the gas); returns the time-step bound drag_factor min t_s^ai.
  double accelerate(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box,
                    PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    double ts_min = kNoBound;
    pair_value_.resize(phases.size());
    for (std::size_t j = 0; j < phases.size(); ++j) {
      for_law_and_mode(gas, phases[j], j, [&]<class Law, Reconstruction kMode>(const Law& law,
                                                                              double value) {
        ts_min = std::min(ts_min, gas_accelerations<Law, kMode>(gas, phases[j], j, box, law, value));
      });
      dust_side(gas, phases[j], j, box, phases[j].dust->a);
    }
    return factor_ * ts_min;
  }

  /// Relaxes the velocities of the gas and every phase by drag over tau at fixed positions, with
  /// the rates of the last prepare(), and heats an adiabatic gas by the kinetic energy lost.
  /// The accelerations in the sets' `a` (every force but drag) are those of the half-kick this
  /// relaxation belongs to; `kicked`: that kick has already been applied to the velocities
  /// (else it is applied after). Without other forces, a plain relaxation.
  void relax(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box, double tau,
             bool kicked, PassTimer& timer) {
    relax_around_kick(gas, phases, box, kicked ? tau : 0.0, kicked ? 0.0 : tau, timer);
  }

  /// The relaxations of two half-kicks of one acceleration at the same positions, the second
  /// half-kick of a step and the first of the next, as one: tau_kicked after the half-kick
  /// already applied, tau_unkicked before the one to follow (either may be 0, not both). For one
  /// phase a single relaxation over their sum, with the pair's relative velocity started at its
  /// value before the applied half-kick (the exact two-body solution with constant forcing is
  /// the same over tau_kicked + tau_unkicked as over the two in turn): half the cost of
  /// relaxing each.
  void relax_around_kick(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box,
                         double tau_kicked, double tau_unkicked, PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    PassTimer::Scope inner(timer, "drag.relax");
    const std::size_t n = gas.set->size(), n_phases = phases.size();
    dv_dust_.resize(n_phases);
    pair_value_.resize(n_phases);
    em_dust_.resize(n_phases);
    pair_heat_.resize(n_phases);
    const bool before_kick = tau_unkicked > 0.0;
    if (before_kick) {
      for (auto& dv : first_dv_gas_) dv.assign(n, 0.0);
      first_dv_dust_.resize(n_phases);
      first_heat_.assign(gas.energy ? n : 0, 0.0);
    }
    // Several phases: one phase at a time, each from the velocities the previous left, the
    // relaxation before a kick in phase order and the one after it in reverse, so that a step
    // (relax, kick-drift-kick, relax) is the symmetric product B_1 ... B_N B_N ... B_1 of the
    // phases' relaxations: second order in dt (Strang 1968, SIAM J. Numer. Anal. 5, 506). All
    // phases at once from the same start velocities (each pair at the gas's total rate) was
    // exact for one phase but first order for several (2.6e-3 against exp(Mt) in DUSTYBOX with
    // K = 0.1, 1, 10 at the gas step). Each sweep is a one-phase relaxation, with the gas's rate
    // from that phase's pairs alone. Around a kick, the first phase's two sweeps meet and are
    // one. A sweep over sigma: its offset gamma sigma from the pair's velocities in memory to
    // their true value at its start (-tau_kicked with the applied half-kick in them), and the
    // share of its changes that falls after the kick (for predict()).
    struct Sweep {
      std::size_t phase;
      double sigma, gamma, share_after;
    };
    std::vector<Sweep> sweeps;
    const bool after_kick = tau_kicked > 0.0, merged = after_kick && before_kick;
    const std::size_t first = merged ? 1 : 0;  // phase 0's two sweeps meet when merged
    if (after_kick)
      for (std::size_t j = n_phases; j-- > first;) sweeps.push_back({j, tau_kicked, -1.0, 0.0});
    if (merged) {
      const double both = tau_kicked + tau_unkicked;
      sweeps.push_back({0, both, -tau_kicked / both, tau_unkicked / both});
    }
    if (before_kick)
      for (std::size_t j = first; j < n_phases; ++j) sweeps.push_back({j, tau_unkicked, 0.0, 1.0});
    for (const Sweep& sw : sweeps) {
      const std::size_t j = sw.phase;
      relax_phase(gas, phases[j], j, box, sw.sigma, sw.gamma);
      if (sw.share_after > 0.0) {
        const double f = sw.share_after;
        const std::size_t nd = phases[j].dust->size();
        first_dv_dust_[j] = dv_dust_[j];
        const bool heating = !first_heat_.empty();
#pragma omp parallel if (n > kSerialBelow)
        {
#pragma omp for schedule(static) nowait
          for (std::size_t a = 0; a < n; ++a) {
            for (int d = 0; d < Dim; ++d) first_dv_gas_[d][a] += f * dv_gas_[d][a];
            if (heating) first_heat_[a] += f * heat_[a];
          }
          if (f != 1.0) {
#pragma omp for schedule(static) nowait
            for (std::size_t b = 0; b < nd; ++b)
              for (int d = 0; d < Dim; ++d) first_dv_dust_[j][d][b] *= f;
          }
        }
      }
    }
  }

  /// Adds the drag's change over the first half of the step (the last relax before the kick) to
  /// the leapfrog's predicted velocities and thermal energies, as the estimate of its change
  /// over the second half: the predictor v* = v^n + dt a^n knows nothing of drag, and with stiff
  /// drag it would put the gas dt a from its true velocity (the dust sharing its momentum), so
  /// that the forces and the PdV work of the evaluation saw a velocity field off by O(dt) and
  /// the total energy of an adiabatic run drifted at first order. Call after the drift, before
  /// any re-sort of the sets.
  void predict(Gas gas, const std::vector<Phase>& phases) const {
    if (first_dv_gas_[0].size() != gas.set->size()) return;  // no relax yet
    apply(*gas.set, first_dv_gas_);
    for (std::size_t j = 0; j < phases.size() && j < first_dv_dust_.size(); ++j)
      apply(*phases[j].dust, first_dv_dust_[j]);
    if (gas.energy && first_heat_.size() == gas.set->size())
      for (std::size_t a = 0; a < first_heat_.size(); ++a)
        gas.energy->value[a] += first_heat_[a];
  }

 private:
  /// Calls f(law, value) with phase j's drag law and value.
  template <class F>
  void for_law(std::size_t j, F&& f) const {
    const double value = law_values(model_.drag)[j];
    std::visit([&](const auto& law) { f.template operator()<std::decay_t<decltype(law)>>(law, value); },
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
  static double gershgorin(double t00, double t01, double t02, double t11, double t12,
                           double t22) {
    if constexpr (Dim == 1) return std::abs(t00);
    else if constexpr (Dim == 2) return std::max(std::abs(t00), std::abs(t11)) + std::abs(t01);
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

  /// Gamma of every particle of a phase: the Gershgorin bound of sum_a m_a k r_hat r_hat over
  /// its gas partners, into `rate` (at each evaluation; the gas's comes with its impulses).
  template <class Law>
  void dust_rates(const Gas& gas, const Phase& ph, const Box<Dim>& box, const Law& law,
                  double value, std::vector<double>& rate) const {
    const Side sd = side<false>(gas, ph);
    const auto period = image_periods(box);
    const double* m_o = sd.other->m.data();
    const std::uint32_t* idx = sd.list->indices.data();
    const std::size_t n = sd.self->size();
    rate.resize(n);
#pragma omp parallel if (n > kSerialBelow)
    {
      Scratch w;
#pragma omp for schedule(guided)
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t count = evaluate_pairs<false, Law, Reconstruction::kOff, true>(
            gas, sd, s, period, law, value, w);
        rate[s] = relaxation_rate(w, m_o, idx + sd.list->offsets[s], count);
      }
    }
  }

  /// Explicit rates of the gas with phase j, added to its accelerations and du/dt; keeps each
  /// pair's k u*; returns min t_s^ai over the pairs.
  template <class Law, Reconstruction kMode>
  double gas_accelerations(const Gas& gas, const Phase& ph, std::size_t j_phase,
                           const Box<Dim>& box, const Law& law, double value) {
    const Side sd = side<true>(gas, ph);
    ParticleSet<Dim>& self = *gas.set;
    const auto period = image_periods(box);
    const double *m_o = sd.other->m.data(), *rho_o = sd.other->rho.data();
    const std::uint32_t* idx = sd.list->indices.data();
    const std::uint64_t* target = ph.dust_to_gas->target.data();
    pair_value_[j_phase].resize(sd.list->pairs());
    double* const kept = pair_value_[j_phase].data();
    double* const du_dt = gas.energy ? gas.energy->rate.data() : nullptr;
    const std::size_t n = self.size();
    double ts_min = kNoBound;
#pragma omp parallel if (n > kSerialBelow) reduction(min : ts_min)
    {
      Scratch w;
#pragma omp for schedule(guided)
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t count =
            evaluate_pairs<true, Law, kMode>(gas, sd, s, period, law, value, w);
        const std::uint64_t begin = sd.list->offsets[s];
        const std::uint32_t* ib = idx + begin;
        const std::uint64_t* tb = target + begin;
        const double rho_s = self.rho[s];
        double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0, du = 0.0, ts = kNoBound;
#pragma omp simd reduction(+ : acc0, acc1, acc2, du) reduction(min : ts)
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = ib[j];
          const double f = w.k[j] * w.u_star[j];
          kept[tb[j]] = f;
          const double mf = m_o[b] * f;
          acc0 -= mf * w.rhat[0][j];
          if constexpr (Dim > 1) acc1 -= mf * w.rhat[1][j];
          if constexpr (Dim > 2) acc2 -= mf * w.rhat[2][j];
          du += mf * w.u[j];
          // t_s^ai (eq. 12) of the pairs in the support.
          ts = std::min(ts, w.k[j] > 0.0 ? 1.0 / ((rho_s + rho_o[b]) * w.rate[j]) : kNoBound);
        }
        const double acc[3] = {acc0, acc1, acc2};
        for (int d = 0; d < Dim; ++d) self.a[d][s] += acc[d];
        if (du_dt) du_dt[s] += du;
        ts_min = std::min(ts_min, ts);
      }
    }
    return ts_min;
  }

  /// The dust side of phase j's pairs: out_i -= sum_a m_a f_ai r_hat_ia, f the value each pair
  /// kept (its explicit rate k u*, or its relaxed impulse J).
  /// With `heat_share` (a relaxation of an adiabatic gas, out the phase's velocity changes):
  /// each pair's share -m_i J r_hat_ai . dv_i/2 of its gas particle's heat, kept per pair.
  void dust_side(const Gas& gas, const Phase& ph, std::size_t j_phase, const Box<Dim>& box,
                 std::array<std::vector<double>, Dim>& out, bool heat_share = false) {
    const Side sd = side<false>(gas, ph);
    double* pair_heat = nullptr;
    if (heat_share) {
      pair_heat_[j_phase].resize(sd.list->pairs());
      pair_heat = pair_heat_[j_phase].data();
    }
    const auto period = image_periods(box);
    const double* m_o = sd.other->m.data();
    const std::uint32_t* idx = sd.list->indices.data();
    const std::uint64_t* src = sd.list->source.data();
    const double* kept = pair_value_[j_phase].data();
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

  /// One phase's relaxation over tau: the velocity changes of the gas and the phase from the
  /// velocities at the start (into dv_gas_ and dv_dust_[j]), the heat of each pair from the
  /// midpoint velocities (into heat_, added to the energy), then the new velocities.
  void relax_phase(const Gas& gas, const Phase& ph, std::size_t j, const Box<Dim>& box, double tau,
                   double gamma) {
    const std::size_t n = gas.set->size();
    for (auto& dv : dv_gas_) dv.assign(n, 0.0);
    for (auto& dv : dv_dust_[j]) dv.assign(ph.dust->size(), 0.0);
    // e^-(Gamma_a + Gamma_i) tau = e^-Gamma_a tau e^-Gamma_i tau: the exponentials per particle,
    // not per pair (the gas's in gas_impulses); with em = expm1(-Gamma tau), 1 - e^-x = -(em_a +
    // em_i + em_a em_i) without cancellation for small x.
    em_dust_[j].resize(ph.dust->size());
    {
      const std::size_t nd = em_dust_[j].size();
      double* em = em_dust_[j].data();
      const double* rate = dust_rate_[j].data();
#pragma omp parallel for schedule(static) if (nd > kSerialBelow)
      for (std::size_t b = 0; b < nd; ++b) em[b] = std::expm1(-rate[b] * tau);
    }
    if (gas.energy) heat_.assign(n, 0.0);
    for_law_and_mode(gas, ph, j,
                     [&]<class Law, Reconstruction kMode>(const Law& law, double value) {
                       gas_impulses<Law, kMode>(gas, ph, j, box, law, value, tau, gamma);
                     });
    dust_side(gas, ph, j, box, dv_dust_[j], gas.energy != nullptr);
    if (gas.energy) finish_heat(gas, ph, j);
    apply(*gas.set, dv_gas_);
    apply(*ph.dust, dv_dust_[j]);
  }

  /// The gas's velocity changes over tau from its pairs with phase j (added to dv_gas_); keeps
  /// each pair's impulse J.
  template <class Law, Reconstruction kMode>
  void gas_impulses(const Gas& gas, const Phase& ph, std::size_t j_phase, const Box<Dim>& box,
                    const Law& law, double value, double tau, double gamma) {
    const Side sd = side<true>(gas, ph);
    const auto period = image_periods(box);
    const double* m_o = sd.other->m.data();
    const std::uint32_t* idx = sd.list->indices.data();
    std::array<const double*, Dim> acc_o;
    for (int d = 0; d < Dim; ++d) acc_o[d] = sd.other->a[d].data();
    const double* rate_o = dust_rate_[j_phase].data();
    const double* em_o = em_dust_[j_phase].data();
    const std::uint64_t* target = ph.dust_to_gas->target.data();
    pair_value_[j_phase].resize(sd.list->pairs());
    double* const kept = pair_value_[j_phase].data();
    const bool heating = gas.energy != nullptr;
    const std::size_t n = sd.self->size();
#pragma omp parallel if (n > kSerialBelow)
    {
      Scratch w;
#pragma omp for schedule(guided)
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t count =
            evaluate_pairs<true, Law, kMode>(gas, sd, s, period, law, value, w);
        const std::uint64_t begin = sd.list->offsets[s];
        const std::uint32_t* ib = idx + begin;
        const std::uint64_t* tb = target + begin;
        // The gas particle's rate from the pairs just evaluated: the same positions as at the
        // evaluation, so the same Gamma as evaluating it there (a pass over the pairs saved).
        const double rs = relaxation_rate(w, m_o, ib, count), es = std::expm1(-rs * tau);
        double acc_s[Dim];
        for (int d = 0; d < Dim; ++d) acc_s[d] = sd.self->a[d][s];
        double ch0 = 0.0, ch1 = 0.0, ch2 = 0.0, q = 0.0;
#pragma omp simd reduction(+ : ch0, ch1, ch2, q)
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = ib[j];
          double da = 0.0;
          for (int d = 0; d < Dim; ++d) da += (acc_s[d] - acc_o[d][b]) * w.rhat[d][j];
          const double J = pairs::relaxed_impulse(rs, es, rate_o[b], em_o[b], tau, gamma, w.k[j],
                                                  w.u_star[j], da);
          kept[tb[j]] = J;
          const double mJ = m_o[b] * J;
          ch0 -= mJ * w.rhat[0][j];
          if constexpr (Dim > 1) ch1 -= mJ * w.rhat[1][j];
          if constexpr (Dim > 2) ch2 -= mJ * w.rhat[2][j];
          q += mJ * w.u[j];  // the heat's share of the start velocities (see finish_heat)
        }
        const double ch[3] = {ch0, ch1, ch2};
        for (int d = 0; d < Dim; ++d) dv_gas_[d][s] += ch[d];
        if (heating) heat_[s] += q;
      }
    }
  }

  /// Completes the heat of each gas particle from phase j's relaxation, -sum_i m_i dv_ai .
  /// (vbar_a - vbar_i) per unit mass with dv_ai = -J r_hat the pair's impulse per unit mass of
  /// the partner and vbar the mean of the old and new velocities, written as three sums:
  /// sum_i m_i J u_ai (gas_impulses), (dv_a/2) . sum_i m_i J r_hat = -|dv_a|^2/2, and -sum_i m_i
  /// J r_hat . dv_i/2 (kept per pair by dust_side): no pass over the pairs of its own. Adds the
  /// completed heat to the gas's thermal energy (heat_ keeps it, for predict()'s share).
  void finish_heat(const Gas& gas, const Phase& ph, std::size_t j) {
    const std::size_t n = gas.set->size();
    const CrossList& list = *ph.gas_to_dust;
    const double* pair_heat = pair_heat_[j].data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double q = 0.0;
      for (std::uint64_t e = list.offsets[a]; e < list.end(a); ++e) q += pair_heat[e];
      double dv2 = 0.0;
      for (int d = 0; d < Dim; ++d) dv2 += dv_gas_[d][a] * dv_gas_[d][a];
      heat_[a] += q - 0.5 * dv2;
      gas.energy->value[a] += heat_[a];
    }
  }

  static void apply(ParticleSet<Dim>& p, const std::array<std::vector<double>, Dim>& dv) {
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a)
      for (int d = 0; d < Dim; ++d) p.v[d][a] += dv[d][a];
  }

  TwoFluid model_;
  double factor_;
  double thermal_factor_;  // v_th / c_s = sqrt(8/(pi gamma)) (Epstein)
  // Relaxation rates Gamma of each phase's particles at the last prepare() (the gas's are
  // evaluated with its impulses).
  std::vector<std::vector<double>> dust_rate_;
  // Scratch of relax(): velocity changes of the gas (for the phase being relaxed) and of each
  // phase, and expm1(-Gamma tau) of each phase.
  std::array<std::vector<double>, Dim> dv_gas_;
  std::vector<std::array<std::vector<double>, Dim>> dv_dust_;
  std::vector<std::vector<double>> em_dust_;
  std::vector<double> heat_;                    // the gas's drag heating of the last phase relaxed
  std::vector<std::vector<double>> pair_heat_;  // per pair: its dust velocity change's share
  // Per pair of each phase, in the order of its dust -> gas list (the gas side stores each
  // pair's value through `target`, the dust side reads them in order; reading them through
  // `source` instead cost as much as the gas side's whole evaluation): the value the dust side
  // reads (k u* or J).
  std::vector<std::vector<double>> pair_value_;
  // The changes of the last relax before a kick (summed over its phases), for predict().
  std::array<std::vector<double>, Dim> first_dv_gas_;
  std::vector<std::array<std::vector<double>, Dim>> first_dv_dust_;
  std::vector<double> first_heat_;
};

}  // namespace multigrain::solver
