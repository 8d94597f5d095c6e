// Dusty shock tube with perfect gas-dust coupling: the exact Riemann solution of the mixture
// (the DUSTYSHOCK test of Laibe & Price 2012a, MNRAS 420, 2345; physics.md §6a), and the gas-only
// Sod (1978, J. Comput. Phys. 27, 1) problem as its dust-free case. With a uniform dust-to-gas
// ratio d the mixture rho = (1 + d) rho_g, eps = d/(1 + d), P = P_g is a single fluid
// (physics.md §3, eqs. 20-24 with t_s -> 0; Laibe & Price 2014, MNRAS 440, 2136): isothermal with
// c~ = cs sqrt(1 - eps), or ideal with the same gamma in (rho, v, P) since
// P = (gamma - 1) rho_g u_g = (gamma - 1) rho u~, u~ = (1 - eps) u_g.
#pragma once

#include <span>
#include <vector>

#include "multigrain/analytic/riemann.hpp"
#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

struct DustyShockSetup {
  bool adiabatic = true;
  double gamma = 5.0 / 3.0;  // adiabatic only, > 1
  double cs = 1.0;           // isothermal gas sound speed (P_g = cs^2 rho_g), isothermal only
  double rho_L = 1.0, rho_R = 0.125;  // GAS densities, > 0
  double P_L = 1.0, P_R = 0.1;        // gas pressures (adiabatic only), > 0
  double v_L = 0.0, v_R = 0.0;
  double x0 = 0.0;        // initial interface position
  double dtg = 1.0;       // uniform dust-to-gas ratio rho_d/rho_g, >= 0
  void validate() const;  // throws ParameterError naming the parameter
};

class DustyShock {
 public:
  explicit DustyShock(DustyShockSetup setup);
  [[nodiscard]] const DustyShockSetup& setup() const { return setup_; }
  /// The Riemann solution in mixture variables (rho = rho_g + rho_d, v, P = P_g): star state and
  /// the speeds of each wave's head and tail, and of the contact.
  [[nodiscard]] const ExactRiemann& mixture() const { return mix_; }
  /// Mixture sound speed c~ of the left/right/star state (isothermal: cs/sqrt(1 + d)).
  [[nodiscard]] double mixture_sound_speed(const ExactRiemann::State& s) const {
    return mix_.sound_speed(s);
  }
  // Star-region gas densities (the mixture ones divided by 1 + d).
  [[nodiscard]] double gas_density_star_left() const;
  [[nodiscard]] double gas_density_star_right() const;

  /// Columns x, rho_g, v_g, [rho_d, v_d,] P_g, [u_g (adiabatic)] at time t >= 0. At t = 0 the
  /// initial state (left for x < x0, right for x >= x0). Dust columns are omitted when
  /// dust_columns is false.
  [[nodiscard]] Table evaluate(double t, std::span<const double> x, bool dust_columns = true) const;

 private:
  DustyShockSetup setup_;
  ExactRiemann mix_;
};

}  // namespace multigrain::analytic
