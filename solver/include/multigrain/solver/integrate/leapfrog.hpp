// Kick-drift-kick leapfrog (Price et al. 2018, PASA 35, e031, eqs. 48-51) over positions and
// velocities and every first-order field the physics registered (thermal energy, dust
// variables). Velocity-dependent rates are evaluated at the predicted state v* = v^n + dt a^n
// (and u*, theta* alike), so each step needs one evaluation of the derivatives; the first-order
// fields thereby reuse the rate of the previous step's predicted state in the first half-kick
// (see OneFluidDustPass for what that does to the dust step's stability).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "multigrain/solver/fault_injection.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim>
class Leapfrog {
 public:
  /// Stability interval of the first-order fields' update on the real axis, in units of dt.
  static constexpr double kFirstOrderSpan = 1.0;

  explicit Leapfrog(double force_factor) : force_factor_(force_factor) {}

  /// Half kick, drift and predictor. The half-step v (and fields) are stored in p.a (and the
  /// rates), so that they travel with the particles through the neighbour pass's spatial sort;
  /// stash() moves them aside after it.
  void drift(ParticleSet<Dim>& p, NeighbourPass<Dim>& nb, double dt, PassTimer& timer) {
    PassTimer::Scope s(timer, "integrate");
    const std::size_t n = p.size();
    auto& displacement = nb.displacement();
    double d2max = 0.0;  // largest displacement since the list build; a max: thread-independent
#pragma omp parallel for schedule(static) reduction(max : d2max) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double d2 = 0.0;
      for (int d = 0; d < Dim; ++d) {
        const double acc = p.a[d][a];
        const double vh = p.v[d][a] + 0.5 * dt * acc;
        // Not wrapped into the box: the list's periodic images stay valid until the next build.
        p.x[d][a] += dt * vh;
        displacement[d][a] += dt * vh;
        d2 += displacement[d][a] * displacement[d][a];
        p.v[d][a] = vh + 0.5 * dt * acc;  // predictor
        p.a[d][a] = vh;
      }
      d2max = std::max(d2max, d2);
    }
    for (auto& f : p.fields) {  // like v: half step, predictor
      const std::size_t m = f.value.size();
      double *value = f.value.data(), *rate = f.rate.data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t i = 0; i < m; ++i) {
        const double half = std::max(value[i] + 0.5 * dt * rate[i], f.lower_bound);
        value[i] = std::max(half + 0.5 * dt * rate[i], f.lower_bound);
        rate[i] = half;
      }
    }
    nb.list().drift = 2.0 * std::sqrt(d2max);
  }

  /// Moves the half-step values out of p.a and the rates, after the neighbour pass.
  void stash(const ParticleSet<Dim>& p, PassTimer& timer) {
    PassTimer::Scope s(timer, "integrate");
    const std::size_t n = p.size();
    v_half_.resize(Dim * n);
    field_half_.resize(p.fields.size());
    for (std::size_t k = 0; k < p.fields.size(); ++k)
      field_half_[k].resize(p.fields[k].rate.size());
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      for (int d = 0; d < Dim; ++d) v_half_[d * n + a] = p.a[d][a];
      for (std::size_t k = 0; k < p.fields.size(); ++k) {
        const std::size_t nc = p.fields[k].components;
        for (std::size_t j = a * nc; j < (a + 1) * nc; ++j) field_half_[k][j] = p.fields[k].rate[j];
      }
    }
  }

  /// The second half kick, with the rates evaluated at the new positions and predicted state.
  void kick(ParticleSet<Dim>& p, double dt, PassTimer& timer) {
    PassTimer::Scope s(timer, "integrate");
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a)
      for (int d = 0; d < Dim; ++d)
        p.v[d][a] = v_half_[d * n + a] + fault::kSecondStage * 0.5 * dt * p.a[d][a];
    for (std::size_t k = 0; k < p.fields.size(); ++k) {
      Field& f = p.fields[k];
      const std::size_t m = f.value.size();
      const double* half = field_half_[k].data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t i = 0; i < m; ++i)
        f.value[i] = std::max(half[i] + 0.5 * dt * f.rate[i], f.lower_bound);
    }
  }

  /// The force condition C_force sqrt(h/|a|) on the total acceleration (Phantom's; Price et
  /// al. 2018, eq. 74).
  [[nodiscard]] double bound(const ParticleSet<Dim>& p) const {
    double dt = kNoBound;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(min : dt) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double a2 = 0.0;
      for (int d = 0; d < Dim; ++d) a2 += p.a[d][a] * p.a[d][a];
      if (a2 > 0) dt = std::min(dt, force_factor_ * std::sqrt(p.h[a] / std::sqrt(a2)));
    }
    return dt;
  }

 private:
  double force_factor_;
  std::vector<double> v_half_;
  std::vector<std::vector<double>> field_half_;
};

}  // namespace multigrain::solver
