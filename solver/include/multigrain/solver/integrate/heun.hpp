// Heun's method (explicit trapezoidal rule, second order) on the first-order fields alone, for
// fixed particles: positions, density, h and the neighbour list stay as they are. Both rates
// are evaluated properly: k1 at the state theta^n (left in the rates by the previous step or by
// the initial evaluation), k2 at the Euler predictor; the step ends with the evaluation at
// theta^(n+1), which is the next step's k1 and sets its time-step bound. Stable on [-2/dt, 0]
// of the real axis.
#pragma once

#include <algorithm>
#include <vector>

#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim>
class Heun {
 public:
  static constexpr double kFirstOrderSpan = 2.0;

  /// evaluate(accepted): the passes that refill every field's rate from its value; accepted is
  /// false for the predictor, true for the step's result.
  template <class Evaluate>
  void step(ParticleSet<Dim>& p, double dt, Evaluate&& evaluate, PassTimer& timer) {
    const std::size_t nf = p.fields.size();
    start_.resize(nf);
    k1_.resize(nf);
    {
      PassTimer::Scope s(timer, "integrate");
      for (std::size_t k = 0; k < nf; ++k) {
        Field& f = p.fields[k];
        const std::size_t m = f.value.size();
        start_[k] = f.value;
        k1_[k] = f.rate;
#pragma omp parallel for schedule(static) if (m > kSerialBelow)
        for (std::size_t i = 0; i < m; ++i)
          f.value[i] = std::max(start_[k][i] + dt * k1_[k][i], f.lower_bound);
      }
    }
    evaluate(false);
    {
      PassTimer::Scope s(timer, "integrate");
      for (std::size_t k = 0; k < nf; ++k) {
        Field& f = p.fields[k];
        const std::size_t m = f.value.size();
        const double *y0 = start_[k].data(), *k1 = k1_[k].data();
#pragma omp parallel for schedule(static) if (m > kSerialBelow)
        for (std::size_t i = 0; i < m; ++i)
          f.value[i] = std::max(y0[i] + 0.5 * dt * (k1[i] + f.rate[i]), f.lower_bound);
      }
    }
    evaluate(true);
  }

 private:
  std::vector<std::vector<double>> start_, k1_;
};

}  // namespace multigrain::solver
