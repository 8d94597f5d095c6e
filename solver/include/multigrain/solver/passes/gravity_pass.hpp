// External vertical gravity g = -Omega^2 z along the last axis (a thin disc's column; the
// paper's §V-B), added to the accelerations of the passes before it.
#pragma once

#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim>
class GravityPass {
 public:
  static PassInfo info() { return {"gravity", {"x", "a"}, {"a"}}; }

  explicit GravityPass(VerticalGravity g) : omega2_(g.omega * g.omega) {}

  double run(ParticleSet<Dim>& p, PassTimer& timer) {
    PassTimer::Scope s(timer, "gravity");
    constexpr int z = Dim - 1;
    const std::size_t n = p.size();
    const double w2 = omega2_;
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) p.a[z][a] -= w2 * p.x[z][a];
    return kNoBound;  // its effect on the step is in the acceleration bound of the integrator
  }

 private:
  double omega2_;
};

}  // namespace multigrain::solver
