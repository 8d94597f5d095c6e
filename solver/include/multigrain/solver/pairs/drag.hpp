// Pair physics of two-fluid gas-dust drag (the paper's eqs. 9-12; Laibe & Price 2012a, MNRAS 420,
// 2345) with the velocity reconstruction of Price & Laibe 2020 (the paper's eqs. 44-47). Pure
// functions of scalars; the drag pass gathers their inputs. Conventions of physics.md: a gas, i
// dust, r_ai = r_a - r_i, u = v_ai . r_hat_ai, so the gas is pulled towards the dust velocity.
#pragma once

#include <algorithm>
#include <cmath>

#include "multigrain/solver/physics.hpp"

namespace multigrain::solver::pairs {

/// 1/((rho_a + rho_i) t_s^ai) of eqs. 9-11 for each drag law (eq. 12 and physics.md's
/// stopping-time conventions); the pair coefficient is nu D_ai times this. value: K, t_s or
/// tau of the phase.
/// Constant K: t_s^ai = rho_a rho_i/(K (rho_a + rho_i)), so the factor is K/(rho_a rho_i).
inline double drag_rate_factor(const ConstK&, double value, double rho_a, double rho_i) {
  return value / (rho_a * rho_i);
}
/// Constant t_s (the mixture stopping time of eq. 7, pair by pair).
inline double drag_rate_factor(const ConstTs&, double value, double rho_a, double rho_i) {
  return 1.0 / ((rho_a + rho_i) * value);
}
/// Constant grain stopping time tau = rho_d/K (K = rho_i/tau pair by pair): 1/(rho_a tau).
inline double drag_rate_factor(const ConstTau&, double value, double rho_a, double) {
  return 1.0 / (rho_a * value);
}

/// The van Leer monotonised-central limit of the mean slope (S_a + S_i)/2 (physics.md §2):
/// sign(S_a) min(|S_a + S_i|/2, 2|S_a|, 2|S_i|) when the slopes agree in sign, else 0, so the
/// reconstruction creates no new extrema.
inline double mc_slope(double Sa, double Si) {
  if (!(Sa * Si > 0.0)) return 0.0;
  const double m = std::min({0.5 * std::abs(Sa + Si), 2.0 * std::abs(Sa), 2.0 * std::abs(Si)});
  return Sa > 0 ? m : -m;
}

/// The projected velocity difference reconstructed to the pair midpoint (eq. 46):
/// u* = u - |r_ai| slope, slope = (S_a + S_i)/2 (linear) or its MC limit; u itself when off.
inline double reconstructed(Reconstruction mode, double u, double r, double Sa, double Si) {
  switch (mode) {
    case Reconstruction::kOff:
      return u;
    case Reconstruction::kLinear:
      return u - 0.5 * r * (Sa + Si);
    case Reconstruction::kMc:
      return u - r * mc_slope(Sa, Si);
  }
  return u;
}

/// phi(x) = (1 - e^-x)/x, the fraction of an explicit step's drag impulse that an exact
/// exponential relaxation at rate x/dt delivers over dt (1 at x = 0, 1/x for large x).
inline double relaxed_fraction(double x) {
  return x > 1e-8 ? -std::expm1(-x) / x : 1.0 - 0.5 * x;
}

}  // namespace multigrain::solver::pairs
