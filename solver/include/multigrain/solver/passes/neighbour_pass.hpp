// The neighbour pass: the set's Verlet list (lists/neighbour_list.hpp) and the bookkeeping that
// decides when to rebuild it: displacement since the build, growth of h, and whether the pair
// loops may stay in the list's core.
#pragma once

#include <array>
#include <vector>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/lists/neighbour_list.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim>
class NeighbourPass {
 public:
  static PassInfo info() { return {"neighbours", {"x", "h"}, {"neighbours.list", "order"}}; }

  NeighbourPass(double kernel_radius, double skin, double core_skin)
      : radius_(kernel_radius), skin_(skin), core_skin_(core_skin) {}

  /// Wraps positions into the box, sorts the set by cell and rebuilds the list.
  void build(ParticleSet<Dim>& p, const Box<Dim>& box, PassTimer& timer) {
    PassTimer::Scope s(timer, "neighbours");
    {
      PassTimer::Scope sort(timer, "neighbours.sort");
      wrap_positions(p, box);
      sort_by_cell(p, box, neighbour_cell_size(p, radius_, skin_));
    }
    PassTimer::Scope b(timer, "neighbours.build");
    rebuild(p, box);
    ++sorts_;
  }

  /// Rebuilds only when some particle's h and the drift since the last build have used up the
  /// skin (a missed pair is then impossible; see NeighbourList::covers).
  void update(ParticleSet<Dim>& p, const Box<Dim>& box, PassTimer& timer) {
    bool covered = list_.offsets.size() == p.size() + 1;
    {
      PassTimer::Scope s(timer, "neighbours");
      const std::size_t n = p.size();
      if (covered) {
#pragma omp parallel for schedule(static) reduction(&& : covered) if (n > kSerialBelow)
        for (std::size_t a = 0; a < n; ++a) covered = covered && list_.covers(a, p.h[a]);
      }
    }
    if (!covered) build(p, box, timer);
  }

  /// A new list at the current h without re-sorting (the integrator's scratch is in the
  /// current order): for the density pass when an h outgrows the list.
  void rebuild_in_place(ParticleSet<Dim>& p, const Box<Dim>& box, PassTimer& timer) {
    PassTimer::Scope s(timer, "neighbours");
    wrap_positions(p, box);
    rebuild(p, box);
    // Wrapping moved some particles by a period: the periodic images that lists into this set
    // hold (the two-fluid cross lists) are stale, as after a sort. Counting it as one made the
    // cross lists rebuild; without it a gas-dust pair across the boundary was lost for a step
    // (a 4e-4 kick on one dust particle in the three-phase DUSTYBOX study at Courant 0.1).
    ++sorts_;
  }

  /// Whether the pair loops may visit only the core: true if it covers every particle's h.
  void decide_core(const ParticleSet<Dim>& p) {
    bool core = true;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(&& : core) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) core = core && list_.core_covers(a, p.h[a]);
    core_only_ = core;
  }

  /// Displacement since the build, per axis (the integrator adds each drift to it and sets the
  /// list's drift bound from it).
  std::array<std::vector<double>, Dim>& displacement() {
    return displacement_;
  }
  NeighbourList& list() {
    return list_;
  }
  [[nodiscard]] const NeighbourList& list() const {
    return list_;
  }
  [[nodiscard]] bool core_only() const {
    return core_only_;
  }
  [[nodiscard]] long builds() const {
    return builds_;
  }
  /// Builds that re-sorted the set or wrapped its positions into the box (its order or its
  /// positions' periodic images changed: lists into it are stale).
  [[nodiscard]] long sorts() const {
    return sorts_;
  }
  [[nodiscard]] double skin() const {
    return skin_;
  }
  /// End of the entries a pair loop visits for particle a.
  [[nodiscard]] const std::uint64_t* ends() const {
    return core_only_ ? list_.core_end.data() : list_.offsets.data() + 1;
  }

 private:
  static void wrap_positions(ParticleSet<Dim>& p, const Box<Dim>& box) {
    const std::size_t n = p.size();
    for (int d = 0; d < Dim; ++d) {
      if (!box.periodic[d]) continue;
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) p.x[d][a] = box.wrap(d, p.x[d][a]);
    }
  }
  void rebuild(const ParticleSet<Dim>& p, const Box<Dim>& box) {
    build_neighbours(p, box, radius_, skin_, list_, core_skin_);
    for (auto& disp : displacement_) disp.assign(p.size(), 0.0);
    core_only_ = false;
    ++builds_;
  }

  double radius_, skin_, core_skin_;
  NeighbourList list_;
  std::array<std::vector<double>, Dim> displacement_;
  bool core_only_ = false;
  long builds_ = 0;
  long sorts_ = 0;
};

}  // namespace multigrain::solver
