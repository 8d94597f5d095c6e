// Pair physics of the hydrodynamics (the paper's eqs. 38-40; Price 2012, JCP 231, 759; Price et
// al. 2018, PASA 35, e031): one-sided terms of particle a, and the symmetric pair forms built
// from them. Pure functions of scalars; the force pass gathers their inputs. With F_ab <= 0 the
// convention of physics.md: grad_a W_ab(h) = r_hat_ab F_ab(h).
#pragma once

#include <algorithm>
#include <cmath>

namespace multigrain::solver::pairs {

/// v_sig of eq. 40 for one side: alpha c_s - beta (v_ab . r_hat) for an approaching pair,
/// where `approach` = min(v_ab . r_hat, 0).
inline double signal_speed(double alpha, double beta, double cs, double approach) {
  return alpha * cs - beta * approach;
}

/// The one-sided factor of eq. 38 for particle a, (P_a + q^a_ab)/(Omega_a rho_a^2), from
/// pfac = P_a/(Omega_a rho_a^2), qfac = 1/(Omega_a rho_a) and eq. 40:
/// q^a_ab/(Omega_a rho_a^2) = -1/2 v_sig,a approach/(Omega_a rho_a).
inline double pressure_term(double pfac, double qfac, double vsig, double approach) {
  return pfac - 0.5 * vsig * approach * qfac;
}

/// The scalar f of eq. 38, dv_a/dt|_b = -f r_ab, given both one-sided terms and the kernel
/// gradients F_ab(h_a), F_ab(h_b): f = m_b (t_a F_a + t_b F_b)/|r_ab|. Symmetric under a <-> b
/// (with m_b -> m_a), so m_a dv_a/dt|_b = -m_b dv_b/dt|_a: momentum is conserved pairwise.
inline double force_scalar(double mb, double ta, double Fa, double tb, double Fb, double inv_r) {
  return mb * (ta * Fa + tb * Fb) * inv_r;
}

/// du_a/dt|_b of eq. 39: m_b t_a (v_ab . r_hat) F_ab(h_a) (one-sided: a's own pressure term).
inline double energy_rate(double mb, double ta, double vdotr, double Fa) {
  return mb * ta * vdotr * Fa;
}

/// Artificial conductivity (Price 2008, JCP 227, 10040, eq. 28 in Phantom's form):
/// du_a/dt|_b = m_b alpha_u v_sig^u (u_a - u_b) Fbar/rho_bar, v_sig^u = sqrt(|P_a - P_b|/rho_bar),
/// Fbar = (F_a/Omega_a + F_b/Omega_b)/2. Antisymmetric: m_a du_a|_b = -m_b du_b|_a.
inline double conductivity_rate(double mb, double alpha_u, double Pa, double Pb, double rho_a,
                                double rho_b, double ua, double ub, double Fa_over_omega,
                                double Fb_over_omega) {
  const double rho_bar = 0.5 * (rho_a + rho_b);
  const double vsu = std::sqrt(std::abs(Pa - Pb) / rho_bar);
  const double Fbar = 0.5 * (Fa_over_omega + Fb_over_omega);
  return mb * alpha_u * vsu * (ua - ub) * Fbar / rho_bar;
}

}  // namespace multigrain::solver::pairs
