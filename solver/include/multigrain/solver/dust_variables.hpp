// The evolved one-fluid dust variables (OneFluid::variable) and their updates: each maps to the
// dust fractions eps_j, and each one's rate follows from the one SPH dust flux of the paper's eq.
// 41. That flux is written here as deps_j,a/dt = -sqrt(eps_j,a) R_j,a, R_j,a = sum_b sqrt(eps_j,b)
// (t~_j,a + t~_j,b) m_b (P_a - P_b) Fbar_ab/(|r_ab| rho_a rho_b) (OneFluidDustPass's species
// sums), so that m_a deps_j,a/dt is antisymmetric in the pair and each species' dust mass is
// conserved by the rates to round-off whatever the variable (the SPH forms below are derived
// from that one flux, not taken from the cited papers' own discretisations). Per variable y:
//   theta_j = asin sqrt(eps_j) (the paper's eq. 36; eq. 41):  dtheta_j/dt = -R_j/(2 cos theta_j)
//   S_j = sqrt(eps_j rho) (Price & Laibe 2015, MNRAS 451, 813, their S variable):
//       dS_j/dt = -(sqrt(rho)/2) R_j + (S_j/(2 rho)) drho/dt,
//     the second term because eps_j = S_j^2/rho is a material constant only when S_j changes
//     with rho (drho/dt the SPH continuity equation, which with the grad-h term is the exact
//     time derivative of the summation density; zero for fixed particles);
//   s_j = sqrt(eps_j/(1 - eps)) = sqrt(rho_d,j/rho_g) (Ballabio et al. 2018, MNRAS 477, 2766,
//     their s for one species; with the total eps for several, unlike Phantom's per-species
//     sqrt(eps_j/(1 - eps_j)), so that the total and not only each eps_j stays below 1):
//       ds_j/dt = -R_j/(2 sqrt(1 - eps)) + s_j (deps/dt)/(2 (1 - eps)),  deps/dt = -sum_k
//       sqrt(eps_k) R_k,
//     and eps_j = s_j^2/(1 + sum_k s_k^2), so the total stays below 1 by construction.
// Every rate is regular at eps_j = 0 (sqrt(eps_j)/y_j is bounded) and none vanishes there: each
// variable is held at >= 0 by the integrators (Field::lower_bound). The linearised dust system
// in y is the one in eps under a diagonal change of variable (a similarity transform), so the
// Gershgorin bound of OneFluidDustPass is each variable's time-step bound; what differs is the
// nonlinear error of a finite step, which sets positivity, accuracy and mass drift.
//
// eps_j itself (kEps) takes another flux. The geometric mean sqrt(eps_a eps_b) of eq. 41 vanishes
// where one side is empty, so an empty particle beside a dusty one gains eps only as t^2 and a
// diffusion front advances late, a particle at a time (3D dust diffusion: the front lags and
// holds 68 % of the squared error). kEps uses the pair diffusivity of the usual SPH second
// derivative (Brookshaw 1985, Proc. ASA 6, 207; Cleary & Monaghan 1999, JCP 148, 227), the sum
// of the two particles' kappa_j = eps_j t~_s,j, so that deps_j,a/dt = -R_j,a with R_j,a = sum_b
// kbar_j,ab m_b (P_a - P_b) Fbar_ab/(|r_ab| rho_a rho_b): for fixed particles of uniform density
// (dust diffusion, d eps/dt = eta div(eps grad eps)) it is the SPH Laplacian of eps^2/2. Where the
// receiving particle holds more than 3x the donor's kappa, kbar is capped at 4 kappa_donor
// (pairs::dust_mean_diffusivity), so a particle gives at most in proportion to what it holds,
// and a forward-Euler step below 1/(4 max_j |t~_s,j,a| sum_b |w_ab (P_a - P_b)|) keeps every
// eps_j,a >= 0 (OneFluidDustPass returns that bound too); smooth fields never reach the cap. It
// is not a change of variable of eq. 41, so its results differ from the other three's beyond
// the nonlinear error.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include "multigrain/solver/fault_injection.hpp"
#include "multigrain/solver/pairs/one_fluid.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver::dust_variable {

/// The field that holds the variable (a snapshot's restart arrays are named by it).
inline constexpr std::string_view field_name(DustVariable v) {
  switch (v) {
    case DustVariable::kTheta:
      return kDustTheta;
    case DustVariable::kSqrtEpsRho:
      return "S";
    case DustVariable::kSqrtDustToGas:
      return "s";
    case DustVariable::kEps:
      return "epsilon";
  }
  return kDustTheta;
}

/// The command-line name (--variable).
inline constexpr std::string_view option_name(DustVariable v) {
  switch (v) {
    case DustVariable::kTheta:
      return "theta";
    case DustVariable::kSqrtEpsRho:
      return "sqrt-eps-rho";
    case DustVariable::kSqrtDustToGas:
      return "sqrt-dtg";
    case DustVariable::kEps:
      return "eps";
  }
  return "theta";
}

/// Every variable, in the order of the command line's choices.
inline constexpr DustVariable kAll[] = {DustVariable::kTheta, DustVariable::kSqrtEpsRho,
                                        DustVariable::kSqrtDustToGas, DustVariable::kEps};

/// The set's one-fluid dust field and its variable, if it has one.
template <class Set>
std::optional<std::pair<const Field*, DustVariable>> find(const Set& p) {
  for (DustVariable v : kAll)
    if (const Field* f = p.find(field_name(v))) return std::pair{f, v};
  return std::nullopt;
}

/// One particle's variables from its dust fractions eps[0..ns) (total below 1) and density.
inline void from_fractions(DustVariable v, const double* eps, std::size_t ns, double rho,
                           double* value) {
  double total = 0.0;
  for (std::size_t j = 0; j < ns; ++j) total += eps[j];
  for (std::size_t j = 0; j < ns; ++j) switch (v) {
      case DustVariable::kTheta:
        value[j] = std::asin(std::sqrt(eps[j]));
        break;
      case DustVariable::kSqrtEpsRho:
        value[j] = std::sqrt(eps[j] * rho);
        break;
      case DustVariable::kSqrtDustToGas:
        value[j] = std::sqrt(eps[j] / (1.0 - total));
        break;
      case DustVariable::kEps:
        value[j] = eps[j];
        break;
    }
}

/// One particle's sqrt(eps_j) into root[0..ns) from its variables and density; returns the
/// total eps = sum_j root_j^2.
inline double fractions(DustVariable v, const double* value, std::size_t ns, double rho,
                        double* root) {
  double scale = 1.0;  // root_j = value_j scale for S and s
  if (v == DustVariable::kSqrtEpsRho) scale = 1.0 / std::sqrt(rho);
  if (v == DustVariable::kSqrtDustToGas) {
    double q = 1.0;  // 1 + sum_k s_k^2 = 1/(1 - eps)
    for (std::size_t j = 0; j < ns; ++j) q += value[j] * value[j];
    scale = 1.0 / std::sqrt(q);
  }
  double total = 0.0;
  for (std::size_t j = 0; j < ns; ++j) {
    if (v == DustVariable::kTheta)
      root[j] = fault::kDustTransform * std::sin(value[j]);
    else if (v == DustVariable::kEps)
      root[j] = std::sqrt(std::max(value[j], 0.0));  // held >= 0 by the integrators
    else
      root[j] = value[j] * scale;
    total += root[j] * root[j];
  }
  return total;
}

/// One particle's d value_j/dt from the species sums R[0..ns) (above; kEps: its own flux's),
/// its variables, sqrt(eps_j), total eps, density and drho/dt (read by S only).
inline void rates(DustVariable v, const double* value, const double* root, double eps,
                  const double* R, std::size_t ns, double rho, double rho_rate, double* out) {
  switch (v) {
    case DustVariable::kTheta:
      for (std::size_t j = 0; j < ns; ++j)
        out[j] = pairs::dust_theta_rate(R[j], std::cos(value[j]));
      return;
    case DustVariable::kSqrtEpsRho: {
      const double half_root_rho = 0.5 * std::sqrt(rho), compression = 0.5 * rho_rate / rho;
      for (std::size_t j = 0; j < ns; ++j)
        out[j] = -fault::kDustRate * half_root_rho * R[j] + compression * value[j];
      return;
    }
    case DustVariable::kSqrtDustToGas: {
      double eps_rate = 0.0;
      for (std::size_t j = 0; j < ns; ++j) eps_rate -= fault::kDustRate * root[j] * R[j];
      const double gas = 1.0 - eps, inv_2_root_gas = 0.5 / std::sqrt(gas),
                   drift = 0.5 * eps_rate / gas;
      for (std::size_t j = 0; j < ns; ++j)
        out[j] = -fault::kDustRate * inv_2_root_gas * R[j] + drift * value[j];
      return;
    }
    case DustVariable::kEps:
      for (std::size_t j = 0; j < ns; ++j) out[j] = -fault::kDustRate * R[j];
      return;
  }
}

}  // namespace multigrain::solver::dust_variable
