// Pair physics of one-fluid (MULTIGRAIN) dust: the paper's update (41) for theta_j = asin
// sqrt(eps_j) (Hutchison, Price & Laibe 2018, MNRAS 476, 2186, eq. 43 in their notation) and the
// stiffness of its explicit integration. Pure functions of scalars.
#pragma once

#include "multigrain/solver/fault_injection.hpp"

#include <algorithm>
#include <cmath>

namespace multigrain::solver::pairs {

/// The geometric weight of a pair in eq. 41: m_b Fbar_ab/(|r_ab| rho_a rho_b), from mF = m_b
/// Fbar_ab/|r_ab| (Fbar = (F_ab(h_a) + F_ab(h_b))/2 <= 0). Symmetric in a <-> b (with m_b ->
/// m_a).
inline double dust_pair_weight(double mF, double rho_a, double rho_b) {
  return mF / (rho_a * rho_b);
}
/// The pair factor of eq. 41 common to every species: weight (P_a - P_b).
inline double dust_pair_factor(double weight, double Pa, double Pb) {
  return weight * (Pa - Pb);
}

/// The species factor of one pair in eq. 41: sin(theta_j,b) (t~_j,a + t~_j,b).
inline double dust_species_factor(double sin_b, double tts_a, double tts_b) {
  return sin_b * (tts_a + tts_b);
}
/// The sum in eq. 41 for species j, one pair: the species factor times the pair factor. With
/// the prefactor -1/(2 cos theta_j,a) = -sin(theta_j,a)/sin(2 theta_j,a) (the regular form of
/// eq. 41) it gives dtheta_j,a/dt; m_a deps_j,a/dt = m_a sin(2 theta) dtheta/dt = -m_a
/// sin(theta_j,a) (this sum) is antisymmetric in a <-> b, so each species' dust mass is
/// conserved by the rates to round-off.
inline double dust_species_term(double species_factor, double pair_factor) {
  return species_factor * pair_factor;
}
/// dtheta_j,a/dt from the summed species terms (eq. 41). It does not vanish as theta_j,a -> 0:
/// the pair fluxes of eq. 41 go as sqrt(eps_j,a) and empty a particle in finite time, so theta
/// reaches zero with a non-zero rate; the integrators keep it there (Field::lower_bound).
inline double dust_theta_rate(double species_sum, double cos_a) {
  return -fault::kDustRate * species_sum / (2.0 * cos_a);
}

/// The coupling of total eps through the pair: g_ab = sum_j sin(theta_j,a) sin(theta_j,b)
/// (t~_j,a + t~_j,b), one species' share, from its species factor (symmetric in a <-> b).
inline double dust_coupling_term(double sin_a, double species_factor) {
  return sin_a * species_factor;
}

/// The cap of dust_mean_diffusivity, in units of the donor's kappa.
inline constexpr double kDustDonorCap = 4.0;
/// The pair diffusivity of species j for the eps variable (dust_variables.hpp): kappa_a + kappa_b
/// with kappa = eps_j t~_s,j (Brookshaw 1985; Cleary & Monaghan 1999: the SPH second derivative's
/// sum of the two coefficients), where the pair flux c kbar (c = weight (P_a - P_b)) takes dust
/// from a when positive, from b when negative. Its magnitude is capped at 4 |kappa| of that
/// donor: a particle then gives in proportion to what it holds, and a forward-Euler step below
/// 1/(4 |t~_s,j| sum_b |c_ab|) keeps its eps_j >= 0. The cap acts only where the receiver holds
/// more than 3x the donor (a front, never a resolved gradient); the sign is kept, so m_a times
/// the flux stays antisymmetric in the pair (the donor is the same seen from either side).
inline double dust_mean_diffusivity(double kappa_a, double kappa_b, double pair_factor) {
  const double sum = kappa_a + kappa_b;
  const double donor = pair_factor * sum > 0.0 ? kappa_a : kappa_b;
  const double cap = kDustDonorCap * std::abs(donor);
  return std::abs(sum) > cap ? std::copysign(cap, sum) : sum;
}
/// The limited donor-cell pair diffusivity (OneFluid::dust_flux kLimited): 2 kappa at the pair's
/// midpoint, reconstructed from the donor (the particle upwind of the drift, as in
/// dust_donor_diffusivity below) along the pair with the donor's gradient, kappa_d + s/2, s =
/// minmod(slope, 2 (kappa_r - kappa_d)) (van Leer 1979's MUSCL with the minmod limiter; slope =
/// (x_r - x_d) . grad kappa_d, which the caller passes for either donor). Where kappa is smooth s
/// is the pair difference and the flux the second-order kappa_a + kappa_b; at an extremum or a
/// front it falls back to the donor cell. Capped at 4 |kappa_d| (kDustDonorCap), which keeps the
/// eps variable's positivity bound, and zero where the donor's t~ has the other sign than the
/// pair's. m_a times the pair flux is antisymmetric when slope_a and slope_b are the same seen from
/// either side.
inline double dust_limited_diffusivity(double kappa_a, double kappa_b, double tts_a, double tts_b,
                                       double pair_factor, double slope_a, double slope_b) {
  // Without the drift's sign: the minmod (the median of 0, slope and jump2) is odd, so it needs
  // no scaling by sign(t~_a + t~_b); the cap is the median of 0, the reconstruction and 4
  // kappa_d, which brackets [0, 4 kappa_d] for either sign; and a donor whose kappa (the sign of
  // its t~) is not that of the drift gives nothing. Min, max and one select only (this runs per
  // species and pair, vectorised over the species: a fifth fewer instructions than scaling every
  // operand by the sign, the same values; test_pairs.cpp compares the two).
  const double mean = tts_a + tts_b;
  const bool from_a = pair_factor * mean > 0.0;
  const double kd = from_a ? kappa_a : kappa_b, kr = from_a ? kappa_b : kappa_a;
  const double slope = from_a ? slope_a : slope_b, jump2 = 2.0 * (kr - kd);
  const double s = std::max(std::min(slope, jump2), std::min(std::max(slope, jump2), 0.0));
  const double x = 2.0 * kd + s, cap = kDustDonorCap * kd;
  const double g = std::max(std::min(x, cap), std::min(std::max(x, cap), 0.0));
  return kd * mean > 0.0 ? g : 0.0;
}
/// The donor-cell pair diffusivity of species j for the eps variable (OneFluid::dust_flux kDonor):
/// 2 kappa of the particle the dust leaves, the one upwind of the pair's drift (c (t~_a + t~_b)
/// > 0: a, else b), so that it equals kappa_a + kappa_b where the two hold the same dust. The
/// first-order upwind flux of finite volumes (Godunov 1959; donor cell): a particle's outflow is
/// in proportion to what it holds and its inflow to what its upwind neighbours hold, so noise
/// in eps_j between particles decays instead of growing (the central means feed a dusty particle
/// from its neighbours in proportion to its own dust), and a forward-Euler step below
/// 1/(2 |t~_s,j| sum_b |c_ab|) keeps eps_j >= 0. Zero where the donor's t~ has the other sign
/// than the pair's (where t~ changes sign across the pair: no drift to carry). Antisymmetric as
/// dust_mean_diffusivity (the donor is the same seen from either side).
inline double dust_donor_diffusivity(double kappa_a, double kappa_b, double tts_a, double tts_b,
                                     double pair_factor) {
  // The limited donor cell without its slopes: 2 kappa_donor exactly (below the cap of 4).
  return dust_limited_diffusivity(kappa_a, kappa_b, tts_a, tts_b, pair_factor, 0.0, 0.0);
}
/// The positivity-bound factor of the donor-cell flux (dust_donor_diffusivity), in units of
/// |t~_s,j| sum_b |c_ab|.
inline constexpr double kDustDonorCellFactor = 2.0;
/// The pair's share of the Gershgorin bound of the rate matrix of the total eps. From eq. 41,
/// deps_a/dt = sum_b |w_ab| g_ab (P_a - P_b) with w the pair weight; with P = c_s^2 (1 - eps)
/// rho (eq. 24, isothermal) the Jacobian d(deps_a/dt)/d(eps) has the diagonal -c_s^2 rho_a
/// sum_b |w_ab| g_ab and the off-diagonal entries c_s^2 rho_b |w_ab| g_ab, so every eigenvalue
/// lies within c_s^2 sum_b |w_ab| g_ab (rho_a + rho_b) of zero (Gershgorin: centre plus radius;
/// the diagonal carries rho_a, the row sum rho_b, and they differ where density varies across
/// a kernel). Returns that pair's term without c_s^2 (weight <= 0, so the result is >= 0).
inline double dust_stiffness_term(double weight, double rho_a, double rho_b, double coupling) {
  return -weight * (rho_a + rho_b) * coupling;
}

}  // namespace multigrain::solver::pairs
