// The dust phases of a two-fluid run (the paper's §2): one particle set per phase with its own
// neighbour list, density (its own h-rho iteration), velocity gradients when the drag is
// reconstructed, leapfrog, and the cross lists to the gas; and the drag pass between them. The
// solver calls it at fixed points of its pass order (see Solver). Dust phases feel no pressure:
// their accelerations are gravity and drag alone.
#pragma once

#include <optional>
#include <vector>

#include "multigrain/solver/integrate/leapfrog.hpp"
#include "multigrain/solver/lists/cross_list.hpp"
#include "multigrain/solver/passes/density_pass.hpp"
#include "multigrain/solver/passes/drag_pass.hpp"
#include "multigrain/solver/passes/gradient_pass.hpp"
#include "multigrain/solver/passes/gravity_pass.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class TwoFluidPhases {
 public:
  using K = Kernel<Shape, Dim>;
  using Drag = DragPass<Dim, Shape>;

  struct Phase {
    ParticleSet<Dim> set;
    NeighbourPass<Dim> neighbours;
    DensityPass<Dim, Shape> density;
    std::optional<GradientPass<Dim, Shape>> gradients;
    Leapfrog<Dim> leapfrog;
    CrossList gas_to_dust, dust_to_gas;
    std::array<std::vector<double>, Dim> moved;  // displacement since the cross-list build
    long sorts_at_cross = -1;
  };

  TwoFluidPhases(const Physics& phys, const TwoFluid& model, std::vector<ParticleSet<Dim>> dust,
                 double hfact)
      : model_(model),
        drag_(model, phys.drag_factor,
              phys.adiabatic() ? std::get<Adiabatic>(phys.gas).gamma : 1.0),
        skin_(phys.neighbour_skin),
        core_skin_(phys.neighbour_core_skin) {
    if (dust.size() != model.phases())
      throw std::invalid_argument("two-fluid dust: " + std::to_string(dust.size()) +
                                  " dust particle sets for " + std::to_string(model.phases()) +
                                  " phases");
    for (auto& d : dust) {
      phases_.push_back(
          Phase{std::move(d),
                NeighbourPass<Dim>(K::radius, phys.neighbour_skin, phys.neighbour_core_skin),
                DensityPass<Dim, Shape>(hfact, phys.h_tolerance, phys.h_max_iterations),
                std::nullopt,
                Leapfrog<Dim>(phys.force_factor),
                {},
                {},
                {},
                -1});
      if (model.reconstruct != Reconstruction::kOff) phases_.back().gradients.emplace();
    }
    if (phys.gravity) gravity_.emplace(*phys.gravity);
  }

  std::vector<Phase>& phases() { return phases_; }
  const std::vector<Phase>& phases() const { return phases_; }
  [[nodiscard]] bool implicit() const { return model_.integration == DragIntegration::kImplicit; }

  void build(const Box<Dim>& box, PassTimer& timer) {
    for (auto& ph : phases_) ph.neighbours.build(ph.set, box, timer);
  }

  /// Density (and gradients) of every phase, then the cross lists, rebuilt where a set was
  /// re-sorted or the drift and growth of h have used up their skin.
  void evaluate_phases(ParticleSet<Dim>& gas, const NeighbourPass<Dim>& gas_nb, const Box<Dim>& box,
                       PassTimer& timer) {
    for (std::size_t j = 0; j < phases_.size(); ++j) {
      auto& ph = phases_[j];
      try {
        ph.density.run(ph.set, box, ph.neighbours, timer);
      } catch (const std::runtime_error& e) {  // which set: the particle ids are per set
        throw std::runtime_error("dust phase " + std::to_string(j + 1) + " " + e.what());
      }
      if (ph.gradients) ph.gradients->run(ph.set, box, ph.neighbours, timer);
    }
    PassTimer::Scope s(timer, "neighbours.cross");
    // One reference time for every cross list (the gas displacement is shared): all are
    // rebuilt together when any set was re-sorted or any list's skin is used up.
    bool valid = gas_nb.sorts() == gas_sorts_at_cross_;
    const double gas_moved = max_displacement(gas_moved_);
    for (auto& ph : phases_) {
      CrossList& list = ph.gas_to_dust;
      list.drift = gas_moved + max_displacement(ph.moved);
      valid = valid && ph.neighbours.sorts() == ph.sorts_at_cross &&
              list.offsets.size() == gas.size() + 1;
      for (std::size_t a = 0; valid && a < gas.size(); ++a) valid = list.covers_a(a, gas.h[a]);
      for (std::size_t b = 0; valid && b < ph.set.size(); ++b)
        valid = list.covers_b(b, ph.set.h[b]);
    }
    if (!valid) {
      for (auto& ph : phases_) {
        build_cross_neighbours(gas, ph.set, box, K::radius, skin_, ph.gas_to_dust, core_skin_);
        ph.dust_to_gas = transpose(ph.gas_to_dust, ph.set.size());
        ph.sorts_at_cross = ph.neighbours.sorts();
        for (auto& m : ph.moved) m.assign(ph.set.size(), 0.0);
      }
      for (auto& m : gas_moved_) m.assign(gas.size(), 0.0);
      gas_sorts_at_cross_ = gas_nb.sorts();
      ++cross_builds_;
    }
    // Every pair loop of the drag reads only the core while it covers both sets.
    for (auto& ph : phases_) decide_core(ph.gas_to_dust, ph.dust_to_gas, gas.h, ph.set.h);
  }

  /// Dust accelerations (gravity, and the explicit drag on both sides) after the drag pairs are
  /// prepared at the current positions; returns the drag bound.
  double forces(typename Drag::Gas gas, const Box<Dim>& box, PassTimer& timer) {
    for (auto& ph : phases_) {
      for (int d = 0; d < Dim; ++d) std::fill(ph.set.a[d].begin(), ph.set.a[d].end(), 0.0);
      if (gravity_) gravity_->run(ph.set, timer);
    }
    const auto v = views();
    if (implicit()) {
      drag_.prepare(gas, v, box, timer);
      return kNoBound;
    }
    return drag_.accelerate(gas, v, box, timer);
  }

  /// The stiff-safe drag update (implicit drag only) over tau_kicked after a half-kick and
  /// tau_unkicked before the next (DragPass::relax_around_kick), with the rates of the last
  /// evaluation (the particles have not drifted since).
  void relax(typename Drag::Gas gas, const Box<Dim>& box, double tau_kicked, double tau_unkicked,
             PassTimer& timer) {
    drag_.relax_around_kick(gas, views(), box, tau_kicked, tau_unkicked, timer);
  }

  /// Adds the drag's first-half change to the predicted state (DragPass::predict), after the
  /// drift of every set and before their neighbour updates.
  void predict(typename Drag::Gas gas) { drag_.predict(gas, views()); }

  /// The leapfrog of every phase, around the gas's (displacements recorded for the cross lists).
  void drift(const ParticleSet<Dim>& gas, double dt, PassTimer& timer) {
    for (auto& ph : phases_) {
      ph.leapfrog.drift(ph.set, ph.neighbours, dt, timer);
      record(ph.set, ph.moved, dt);
    }
    record(gas, gas_moved_, dt);
  }
  void update_neighbours(const Box<Dim>& box, PassTimer& timer) {
    // A re-sort makes the cross lists stale; evaluate_phases sees it (sorts()) and rebuilds
    // them, resetting the displacements recorded since.
    for (auto& ph : phases_) {
      ph.neighbours.update(ph.set, box, timer);
      ph.leapfrog.stash(ph.set, timer);
    }
  }
  void kick(double dt, PassTimer& timer) {
    for (auto& ph : phases_) ph.leapfrog.kick(ph.set, dt, timer);
  }
  [[nodiscard]] double bound() const {
    double dt = kNoBound;
    for (const auto& ph : phases_) dt = std::min(dt, ph.leapfrog.bound(ph.set));
    return dt;
  }
  [[nodiscard]] long cross_builds() const { return cross_builds_; }

 private:
  std::vector<typename Drag::Phase> views() {
    std::vector<typename Drag::Phase> v;
    for (auto& ph : phases_)
      v.push_back({&ph.set, &ph.gas_to_dust, &ph.dust_to_gas,
                   ph.gradients ? ph.gradients->of(0) : nullptr});
    return v;
  }
  /// After a drift the half-step velocity is in p.a: the displacement was dt times it.
  static void record(const ParticleSet<Dim>& p, std::array<std::vector<double>, Dim>& moved,
                     double dt) {
    for (int d = 0; d < Dim; ++d) {
      moved[d].resize(p.size(), 0.0);
      for (std::size_t a = 0; a < p.size(); ++a) moved[d][a] += dt * p.a[d][a];
    }
  }
  static double max_displacement(const std::array<std::vector<double>, Dim>& moved) {
    double worst = 0.0;
    for (std::size_t a = 0; a < moved[0].size(); ++a) {
      double d2 = 0.0;
      for (int d = 0; d < Dim; ++d) d2 += moved[d][a] * moved[d][a];
      worst = std::max(worst, d2);
    }
    return std::sqrt(worst);
  }

  TwoFluid model_;
  Drag drag_;
  double skin_, core_skin_;
  std::vector<Phase> phases_;
  std::optional<GravityPass<Dim>> gravity_;
  std::array<std::vector<double>, Dim> gas_moved_;
  long gas_sorts_at_cross_ = -1;
  long cross_builds_ = 0;
};

}  // namespace multigrain::solver
