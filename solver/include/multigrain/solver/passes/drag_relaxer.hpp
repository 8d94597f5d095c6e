// The implicit two-fluid drag update: relaxes the velocities of the gas and of every dust
// phase over tau at fixed positions, phase by phase in a symmetric order, with the heat of an
// adiabatic gas kept exact, and the predictor's share of the first half-step's change.
//
// relax(tau): a stiff-safe update of the velocities over tau at fixed positions (our own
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

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/lists/cross_list.hpp"
#include "multigrain/solver/pairs/drag.hpp"
#include "multigrain/solver/passes/drag_pairs.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class DragRelaxer {
 public:
  using Pairs = DragPairs<Dim, Shape>;
  using Gas = typename Pairs::Gas;
  using Phase = typename Pairs::Phase;
  using Scratch = typename Pairs::Scratch;
  using Side = typename Pairs::Side;

  /// Implicit drag: every dust particle's relaxation rate at the current state, for the relax()
  /// calls until the next evaluation (the particles do not drift in between; the gas's rates
  /// come with its pair impulses, from the same positions).
  void prepare(const Pairs& pairs, Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box) {
    dust_rate_.resize(phases.size());
    for (std::size_t j = 0; j < phases.size(); ++j)
      pairs.for_law(j, [&]<class Law>(const Law& law, double value) {
        dust_rates<Law>(pairs, gas, phases[j], box, law, value, dust_rate_[j]);
      });
  }

  /// The relaxations of two half-kicks of one acceleration at the same positions, the second
  /// half-kick of a step and the first of the next, as one: tau_kicked after the half-kick
  /// already applied, tau_unkicked before the one to follow (either may be 0, not both). For one
  /// phase a single relaxation over their sum, with the pair's relative velocity started at its
  /// value before the applied half-kick (the exact two-body solution with constant forcing is
  /// the same over tau_kicked + tau_unkicked as over the two in turn): half the cost of
  /// relaxing each.
  void relax_around_kick(const Pairs& pairs, Gas gas, const std::vector<Phase>& phases,
                         const Box<Dim>& box, double tau_kicked, double tau_unkicked) {
    const std::size_t n = gas.set->size(), n_phases = phases.size();
    last_.dust.resize(n_phases);
    impulse_.resize(n_phases);
    em_dust_.resize(n_phases);
    pair_heat_.resize(n_phases);
    const bool before_kick = tau_unkicked > 0.0;
    if (before_kick) {
      for (auto& dv : first_half_.gas) dv.assign(n, 0.0);
      first_half_.dust.resize(n_phases);
      first_half_.heat.assign(gas.energy ? n : 0, 0.0);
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
      relax_phase(pairs, gas, phases[j], j, box, sw.sigma, sw.gamma);
      if (sw.share_after > 0.0) keep_share_after_kick(j, sw.share_after, n, phases[j].dust->size());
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
    if (first_half_.gas[0].size() != gas.set->size()) return;  // no relax yet
    Pairs::apply(*gas.set, first_half_.gas);
    for (std::size_t j = 0; j < phases.size() && j < first_half_.dust.size(); ++j)
      Pairs::apply(*phases[j].dust, first_half_.dust[j]);
    if (gas.energy && first_half_.heat.size() == gas.set->size())
      for (std::size_t a = 0; a < first_half_.heat.size(); ++a)
        gas.energy->value[a] += first_half_.heat[a];
  }

 private:
  /// The velocity changes of the gas and of each phase, and the gas's drag heating.
  struct Changes {
    std::array<std::vector<double>, Dim> gas;
    std::vector<std::array<std::vector<double>, Dim>> dust;
    std::vector<double> heat;
  };

  /// Adds the share f of phase j's last sweep that falls after the kick (n gas particles, nd of
  /// the phase) to the first half-step's changes.
  void keep_share_after_kick(std::size_t j, double f, std::size_t n, std::size_t nd) {
    first_half_.dust[j] = last_.dust[j];
    const bool heating = !first_half_.heat.empty();
#pragma omp parallel if (n > kSerialBelow)
    {
#pragma omp for schedule(static) nowait
      for (std::size_t a = 0; a < n; ++a) {
        for (int d = 0; d < Dim; ++d) first_half_.gas[d][a] += f * last_.gas[d][a];
        if (heating) first_half_.heat[a] += f * last_.heat[a];
      }
      if (f != 1.0) {
#pragma omp for schedule(static) nowait
        for (std::size_t b = 0; b < nd; ++b)
          for (int d = 0; d < Dim; ++d) first_half_.dust[j][d][b] *= f;
      }
    }
  }

  /// Gamma of every particle of a phase: the Gershgorin bound of sum_a m_a k r_hat r_hat over
  /// its gas partners, into `rate` (at each evaluation; the gas's comes with its impulses).
  template <class Law>
  static void dust_rates(const Pairs& pairs, const Gas& gas, const Phase& ph, const Box<Dim>& box,
                         const Law& law, double value, std::vector<double>& rate) {
    const Side sd = Pairs::template side<false>(gas, ph);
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
        const std::size_t count =
            pairs.template evaluate_pairs<false, Law, Reconstruction::kOff, true>(
                gas, sd, s, period, law, value, w);
        rate[s] = Pairs::relaxation_rate(w, m_o, idx + sd.list->offsets[s], count);
      }
    }
  }

  /// One phase's relaxation over tau: the velocity changes of the gas and the phase from the
  /// velocities at the start (into last_.gas and last_.dust[j]), the heat of each pair from the
  /// midpoint velocities (into last_.heat, added to the energy), then the new velocities.
  void relax_phase(const Pairs& pairs, const Gas& gas, const Phase& ph, std::size_t j,
                   const Box<Dim>& box, double tau, double gamma) {
    const std::size_t n = gas.set->size();
    for (auto& dv : last_.gas) dv.assign(n, 0.0);
    for (auto& dv : last_.dust[j]) dv.assign(ph.dust->size(), 0.0);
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
    if (gas.energy) last_.heat.assign(n, 0.0);
    pairs.for_law_and_mode(
        gas, ph, j, [&]<class Law, Reconstruction kMode>(const Law& law, double value) {
          gas_impulses<Law, kMode>(pairs, gas, ph, j, box, law, value, tau, gamma);
        });
    double* pair_heat = nullptr;
    if (gas.energy) {
      pair_heat_[j].resize(ph.dust_to_gas->pairs());
      pair_heat = pair_heat_[j].data();
    }
    pairs.dust_side(gas, ph, box, impulse_[j].data(), last_.dust[j], pair_heat);
    if (gas.energy) finish_heat(gas, ph, j);
    Pairs::apply(*gas.set, last_.gas);
    Pairs::apply(*ph.dust, last_.dust[j]);
  }

  /// The gas's velocity changes over tau from its pairs with phase j (added to last_.gas);
  /// keeps each pair's impulse J.
  template <class Law, Reconstruction kMode>
  void gas_impulses(const Pairs& pairs, const Gas& gas, const Phase& ph, std::size_t j_phase,
                    const Box<Dim>& box, const Law& law, double value, double tau, double gamma) {
    const Side sd = Pairs::template side<true>(gas, ph);
    const auto period = image_periods(box);
    const double* m_o = sd.other->m.data();
    const std::uint32_t* idx = sd.list->indices.data();
    std::array<const double*, Dim> acc_o;
    for (int d = 0; d < Dim; ++d) acc_o[d] = sd.other->a[d].data();
    const double* rate_o = dust_rate_[j_phase].data();
    const double* em_o = em_dust_[j_phase].data();
    const std::uint64_t* target = ph.dust_to_gas->target.data();
    impulse_[j_phase].resize(sd.list->pairs());
    double* const kept = impulse_[j_phase].data();
    const bool heating = gas.energy != nullptr;
    const std::size_t n = sd.self->size();
#pragma omp parallel if (n > kSerialBelow)
    {
      Scratch w;
#pragma omp for schedule(guided)
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t count =
            pairs.template evaluate_pairs<true, Law, kMode>(gas, sd, s, period, law, value, w);
        const std::uint64_t begin = sd.list->offsets[s];
        const std::uint32_t* ib = idx + begin;
        const std::uint64_t* tb = target + begin;
        // The gas particle's rate from the pairs just evaluated: the same positions as at the
        // evaluation, so the same Gamma as evaluating it there (a pass over the pairs saved).
        const double rs = Pairs::relaxation_rate(w, m_o, ib, count), es = std::expm1(-rs * tau);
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
        for (int d = 0; d < Dim; ++d) last_.gas[d][s] += ch[d];
        if (heating) last_.heat[s] += q;
      }
    }
  }

  /// Completes the heat of each gas particle from phase j's relaxation, -sum_i m_i dv_ai .
  /// (vbar_a - vbar_i) per unit mass with dv_ai = -J r_hat the pair's impulse per unit mass of
  /// the partner and vbar the mean of the old and new velocities, written as three sums:
  /// sum_i m_i J u_ai (gas_impulses), (dv_a/2) . sum_i m_i J r_hat = -|dv_a|^2/2, and -sum_i m_i
  /// J r_hat . dv_i/2 (kept per pair by dust_side): no pass over the pairs of its own. Adds the
  /// completed heat to the gas's thermal energy (last_.heat keeps it, for predict()'s share).
  void finish_heat(const Gas& gas, const Phase& ph, std::size_t j) {
    const std::size_t n = gas.set->size();
    const CrossList& list = *ph.gas_to_dust;
    const double* pair_heat = pair_heat_[j].data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double q = 0.0;
      for (std::uint64_t e = list.offsets[a]; e < list.end(a); ++e) q += pair_heat[e];
      double dv2 = 0.0;
      for (int d = 0; d < Dim; ++d) dv2 += last_.gas[d][a] * last_.gas[d][a];
      last_.heat[a] += q - 0.5 * dv2;
      gas.energy->value[a] += last_.heat[a];
    }
  }

  // Relaxation rates Gamma of each phase's particles at the last prepare() (the gas's are
  // evaluated with its impulses), and expm1(-Gamma tau) of the sweep being made.
  std::vector<std::vector<double>> dust_rate_;
  std::vector<std::vector<double>> em_dust_;
  // Each pair's impulse J per phase, in the order of its dust -> gas list (as the explicit
  // rates, DragPass), and its dust velocity change's share of the gas's heat.
  std::vector<std::vector<double>> impulse_;
  std::vector<std::vector<double>> pair_heat_;
  Changes last_;        // of the phase last relaxed (the gas's from that phase alone)
  Changes first_half_;  // of the last relax before a kick, summed over its phases: predict()
};

}  // namespace multigrain::solver
