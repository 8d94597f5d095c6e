// Pair physics of two-fluid gas-dust drag (the paper's eqs. 9-12; Laibe & Price 2012a, MNRAS 420,
// 2345) with the velocity reconstruction of Price & Laibe 2020 (the paper's eqs. 44-47). Pure
// functions of scalars; the drag pass gathers their inputs. Conventions of physics.md: a gas, i
// dust, r_ai = r_a - r_i, u = v_ai . r_hat_ai, so the gas is pulled towards the dust velocity.
#pragma once

#include "multigrain/solver/fault_injection.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "multigrain/solver/physics.hpp"

namespace multigrain::solver::pairs {

/// What a pair's stopping time may depend on besides the law: the gas and dust densities of the
/// pair, the gas sound speed and the pair's projected velocity difference u (Epstein only).
struct DragPairState {
  double rho_gas, rho_dust;
  double cs = 0.0, u = 0.0;
};

/// 1/((rho_a + rho_i) t_s^ai) of eqs. 9-11 for each drag law (eq. 12 and physics.md's
/// stopping-time conventions); the pair coefficient is nu D_ai times this. value: K, t_s, tau or
/// the grain size of the phase.
/// Constant K: t_s^ai = rho_a rho_i/(K (rho_a + rho_i)), so the factor is K/(rho_a rho_i).
inline double drag_rate_factor(const ConstK&, double value, const DragPairState& s) {
  return fault::kDragRate * value / (s.rho_gas * s.rho_dust);
}
/// Constant t_s (the mixture stopping time of eq. 7, pair by pair).
inline double drag_rate_factor(const ConstTs&, double value, const DragPairState& s) {
  return fault::kDragTs / ((s.rho_gas + s.rho_dust) * value);
}
/// Constant grain stopping time tau = rho_d/K (K = rho_i/tau pair by pair): 1/(rho_a tau).
inline double drag_rate_factor(const ConstTau&, double value, const DragPairState& s) {
  return fault::kDragTau / (s.rho_gas * value);
}
/// Epstein (eq. 35) with the gas density of the pair: tau = rho_grain s/(rho_g v_th), so the
/// factor is v_th/(rho_grain s), v_th = thermal_factor c_s with thermal_factor = sqrt(8/(pi
/// gamma)); times Kwok's (1975) sqrt(1 + 9 pi/128 u^2/c_s^2) when supersonic drag is on (as
/// Phantom's get_ts).
inline double drag_rate_factor(const Epstein& law, double size, const DragPairState& s,
                               double thermal_factor) {
  double f = fault::kDragEpstein * thermal_factor * s.cs / (law.grain_density * size);
  if (law.supersonic && s.cs > 0)
    f *= std::sqrt(1.0 + fault::kDragKwok * (9.0 * std::numbers::pi / 128.0) * s.u * s.u /
                             (s.cs * s.cs));
  return f;
}
template <class Law>
double drag_rate_factor(const Law& law, double value, const DragPairState& s, double) {
  return drag_rate_factor(law, value, s);
}

/// The van Leer monotonised-central limit of the mean slope (S_a + S_i)/2 (physics.md §2):
/// sign(S_a) min(|S_a + S_i|/2, 2|S_a|, 2|S_i|) when the slopes agree in sign, else 0, so the
/// reconstruction creates no new extrema.
inline double mc_slope(double Sa, double Si) {
  // Branch-free (selects, no jumps), so the pair loops using it vectorise.
  const double m = std::min({0.5 * std::abs(Sa + Si), 2.0 * std::abs(Sa), 2.0 * std::abs(Si)});
  const bool agree = Sa * Si > 0.0;
  return agree ? (Sa > 0 ? m : -m) : 0.0;
}

/// u - u* of eq. 46: the projected velocity difference reconstructed to the pair midpoint is
/// u* = u - |r_ai| slope, slope = (S_a + S_i)/2 (linear) or its MC limit; 0 when off.
inline double reconstruction_offset(Reconstruction mode, double r, double Sa, double Si) {
  switch (mode) {
    case Reconstruction::kOff:
      return 0.0;
    case Reconstruction::kLinear:
      return fault::kReconstructSlope * 0.5 * r * (Sa + Si);
    case Reconstruction::kMc:
      return fault::kReconstructSlope * r *
             (fault::kLimiterOff ? 0.5 * (Sa + Si) : mc_slope(Sa, Si));
  }
  return 0.0;
}
/// The same with the mode fixed at compile time (for the vectorised pair loops).
template <Reconstruction kMode>
inline double reconstruction_offset(double r, double Sa, double Si) {
  if constexpr (kMode == Reconstruction::kLinear)
    return fault::kReconstructSlope * 0.5 * r * (Sa + Si);
  else if constexpr (kMode == Reconstruction::kMc)
    return fault::kReconstructSlope * r *
           (fault::kLimiterOff ? 0.5 * (Sa + Si) : mc_slope(Sa, Si));
  else return 0.0;
}
/// u* itself.
inline double reconstructed(Reconstruction mode, double u, double r, double Sa, double Si) {
  return u - reconstruction_offset(mode, r, Sa, Si);
}

/// phi(x) = (1 - e^-x)/x, the fraction of an explicit step's drag impulse that an exact
/// exponential relaxation at rate x/dt delivers over dt (1 at x = 0, 1/x for large x).
inline double relaxed_fraction(double x) {
  return x > 1e-8 ? -std::expm1(-x) / x : 1.0 - 0.5 * x;
}

/// The relaxed impulse per unit mass of the partner over a step tau (the exact integral of k u
/// over the step of a pair relaxing at the rates of its two particles, at constant relative
/// acceleration da), J = tau k (phi (u* + gamma tau da) + tau
/// psi da), with x = (Gamma_g + Gamma_d) tau, phi(x) = (1 - e^-x)/x, psi(x) = (1 - phi)/x,
/// da = (a_g - a_d) . r_hat, and gamma tau the offset of the velocities in memory from their
/// true start (0: the kick follows; -1: it was applied, over the same tau), from the rates and
/// expm1 of the pair's gas and dust particle. x = 0 only where every k of the particle is 0
/// (then k = 0 anyway).
inline double relaxed_impulse(double rate_g, double em_g, double rate_d, double em_d, double tau,
                              double gamma, double k, double u_star, double da) {
  const double x = (rate_g + rate_d) * tau;
  const double em = em_g + em_d + em_g * em_d;  // e^-x - 1
  const double safe_x = x > 0.0 ? x : 1.0;
  const double phi = -em / safe_x;
  // psi = (x + e^-x - 1)/x^2, by its series where that difference cancels.
  const double psi = x < 1e-3 ? 0.5 - x * (1.0 / 6.0 - x / 24.0) : (x + em) / (safe_x * safe_x);
  return tau * k * (phi * u_star + tau * (psi + gamma * phi) * da);
}

}  // namespace multigrain::solver::pairs
