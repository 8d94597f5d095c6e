// Two-fluid gas-dust drag between the gas set and each dust phase's set (the paper's eqs. 9-12
// with the velocity reconstruction 44-47; pairs/drag.hpp), over the cross lists of the sets
// (their cores while these cover both sets: a quarter of a list's entries lie in its skin).
// The pair coefficient, and how a pair is evaluated once for both sides: drag_pairs.hpp.
//
// Two updates, by the model's integration:
// - accelerate() (explicit, this file): the rates, added to a (and du/dt); the step must stay
//   below the stopping time, the bound returned is drag_factor min_pairs t_s^ai (Phantom: 0.9).
// - prepare() and relax() (implicit, drag_relaxer.hpp): a stiff-safe relaxation of the
//   velocities at fixed positions within each half-kick, exact in energy.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/passes/drag_pairs.hpp"
#include "multigrain/solver/passes/drag_relaxer.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class DragPass {
 public:
  using Pairs = DragPairs<Dim, Shape>;
  using Relaxer = DragRelaxer<Dim, Shape>;
  using Phase = typename Pairs::Phase;
  using Gas = typename Pairs::Gas;

  static PassInfo info() {
    return {"drag",
            {"x", "v", "m", "h", "rho", "cross.list", "gradients.grad_v", "eos.cs"},
            {"a", "v", "u", "u.rate"}};
  }

  /// gamma: the adiabatic index of the gas (1 if isothermal), for Epstein's thermal speed.
  DragPass(TwoFluid model, double drag_factor, double gamma)
      : pairs_(std::move(model), gamma), factor_(drag_factor) {}

  [[nodiscard]] bool implicit() const {
    return pairs_.model().integration == DragIntegration::kImplicit;
  }

  /// Implicit drag: every dust particle's relaxation rate at the current state, for the relax()
  /// calls until the next evaluation (DragRelaxer::prepare). A no-op for explicit drag.
  void prepare(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box, PassTimer& timer) {
    if (!implicit()) return;
    PassTimer::Scope s(timer, "drag");
    PassTimer::Scope inner(timer, "drag.rates");
    relaxer_.prepare(pairs_, gas, phases, box);
  }

  /// Explicit drag rates at the current state, added to the accelerations of both sides (and
  /// du/dt of the gas); returns the time-step bound drag_factor min t_s^ai.
  double accelerate(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box,
                    PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    double ts_min = kNoBound;
    rate_value_.resize(phases.size());
    for (std::size_t j = 0; j < phases.size(); ++j) {
      pairs_.for_law_and_mode(
          gas, phases[j], j, [&]<class Law, Reconstruction kMode>(const Law& law, double value) {
            ts_min =
                std::min(ts_min, gas_accelerations<Law, kMode>(gas, phases[j], j, box, law, value));
          });
      pairs_.dust_side(gas, phases[j], box, rate_value_[j].data(), phases[j].dust->a);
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

  /// The relaxations of two half-kicks at the same positions as one
  /// (DragRelaxer::relax_around_kick).
  void relax_around_kick(Gas gas, const std::vector<Phase>& phases, const Box<Dim>& box,
                         double tau_kicked, double tau_unkicked, PassTimer& timer) {
    PassTimer::Scope s(timer, "drag");
    PassTimer::Scope inner(timer, "drag.relax");
    relaxer_.relax_around_kick(pairs_, gas, phases, box, tau_kicked, tau_unkicked);
  }

  /// Adds the drag's change over the first half of the step to the leapfrog's predicted state
  /// (DragRelaxer::predict). Call after the drift, before any re-sort of the sets.
  void predict(Gas gas, const std::vector<Phase>& phases) const { relaxer_.predict(gas, phases); }

 private:
  using Scratch = typename Pairs::Scratch;
  using Side = typename Pairs::Side;

  /// Explicit rates of the gas with phase j, added to its accelerations and du/dt; keeps each
  /// pair's k u*; returns min t_s^ai over the pairs.
  template <class Law, Reconstruction kMode>
  double gas_accelerations(const Gas& gas, const Phase& ph, std::size_t j_phase,
                           const Box<Dim>& box, const Law& law, double value) {
    const Side sd = Pairs::template side<true>(gas, ph);
    ParticleSet<Dim>& self = *gas.set;
    const auto period = image_periods(box);
    const double *m_o = sd.other->m.data(), *rho_o = sd.other->rho.data();
    const std::uint32_t* idx = sd.list->indices.data();
    const std::uint64_t* target = ph.dust_to_gas->target.data();
    rate_value_[j_phase].resize(sd.list->pairs());
    double* const kept = rate_value_[j_phase].data();
    double* const du_dt = gas.energy ? gas.energy->rate.data() : nullptr;
    const std::size_t n = self.size();
    double ts_min = kNoBound;
#pragma omp parallel if (n > kSerialBelow) reduction(min : ts_min)
    {
      Scratch w;
#pragma omp for schedule(guided)
      for (std::size_t s = 0; s < n; ++s) {
        const std::size_t count =
            pairs_.template evaluate_pairs<true, Law, kMode>(gas, sd, s, period, law, value, w);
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

  Pairs pairs_;
  Relaxer relaxer_;
  double factor_;
  // Each pair's explicit rate k u* per phase, in the order of its dust -> gas list (the gas
  // side stores it through `target`, the dust side reads it in order; reading through `source`
  // instead cost as much as the gas side's whole evaluation).
  std::vector<std::vector<double>> rate_value_;
};

}  // namespace multigrain::solver
