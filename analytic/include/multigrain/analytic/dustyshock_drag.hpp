// Steady isothermal J-type shock in a gas with N dust species and finite constant drag K_j
// (physics.md §6b; Lehmann & Wardle 2018, MNRAS 476, 3185, for several species; the one-species
// structure is the DUSTYSHOCK of Laibe & Price 2012a, MNRAS 420, 2345, in the shock frame).
//
// Shock frame, flow in +x. Upstream (xi < 0): uniform equilibrium, v_g = v_dj = v0 = mach cs.
// At xi = 0 the gas jumps (isothermal Rankine-Hugoniot v0 v1 = cs^2, rho_g1 = rho_g0 v0/v1); the
// dust velocities are continuous. Downstream (xi > 0), with the mass fluxes J_g = rho_g v_g and
// J_dj = rho_dj v_dj constant (eqs. 1-2 of physics.md, steady):
//   J_dj dv_dj/dxi = -K_j (v_dj - v_g)                                 (dust momentum, eq. 4)
//   J_g (1 - cs^2/v_g^2) dv_g/dxi = sum_j K_j (v_dj - v_g)              (gas momentum, eq. 3)
// Both are integrated as ODEs (GSL odeiv2, BDF with analytic Jacobian), so that the total
// momentum flux J_g v_g + cs^2 J_g/v_g + sum_j J_dj v_dj stays an independent check. Far
// downstream everything relaxes to v_f = cs^2 J_g/(v0 (J_g + J_d)), J_d = sum_j J_dj (the other
// root of the total momentum balance, whose first root is v0).
//
// Observer frames: the observer moves at V relative to the shock frame, so the shock sits at
// x_s(t) = x0 - V t and every velocity is v - V. V = v_frame (shock frame) or v_f + v_frame
// (downstream frame: the post-shock state is at rest, as in a simulation where the flow hits a
// wall).
#pragma once

#include <span>
#include <vector>

#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

enum class ShockFrame { kShock, kDownstream };

struct DustyShockDragSetup {
  double cs = 1.0;                 // isothermal sound speed, > 0
  double mach = 2.0;               // upstream Mach number v0/cs, > 1 (J-type shock)
  double rho_g = 1.0;              // upstream gas density, > 0
  std::vector<double> rho_d{1.0};  // upstream dust density per species, > 0
  std::vector<double> K{1.0};      // drag coefficient per species, > 0
  ShockFrame frame = ShockFrame::kShock;
  double v_frame = 0.0;   // added to the frame velocity (relative to the frame chosen above)
  double x0 = 0.0;        // gas jump position at t = 0
  void validate() const;  // throws ParameterError naming the parameter
};

class DustyShockDrag {
 public:
  explicit DustyShockDrag(DustyShockDragSetup setup);
  [[nodiscard]] const DustyShockDragSetup& setup() const { return setup_; }
  [[nodiscard]] std::size_t species() const { return setup_.rho_d.size(); }

  // Shock-frame quantities.
  [[nodiscard]] double v0() const { return v0_; }        // upstream velocity
  [[nodiscard]] double v1() const { return v1_; }        // gas just behind the jump
  [[nodiscard]] double v_final() const { return vf_; }   // far-downstream common velocity
  [[nodiscard]] double gas_flux() const { return Jg_; }  // J_g
  [[nodiscard]] double dust_flux(std::size_t j) const { return Jd_[j]; }
  [[nodiscard]] double momentum_flux() const { return Pi_; }  // upstream total momentum flux
  /// Velocity V of the observer frame relative to the shock frame.
  [[nodiscard]] double frame_velocity() const { return V_; }
  /// Shock position in the observer frame at time t: x0 - V t.
  [[nodiscard]] double shock_position(double t) const { return setup_.x0 - V_ * t; }

  /// Shock-frame velocities (v_g, v_d1, ..., v_dN) at shock-frame positions xi (any order;
  /// xi < 0 upstream, xi >= 0 behind the gas jump). One integration to max(xi).
  [[nodiscard]] std::vector<std::vector<double>> shock_frame_velocities(
      std::span<const double> xi) const;

  /// Columns x, rho_g, v_g, rho_d[j], v_d[j] in the observer frame at time t.
  [[nodiscard]] Table evaluate(double t, std::span<const double> x) const;

 private:
  DustyShockDragSetup setup_;
  double v0_ = 0.0, v1_ = 0.0, vf_ = 0.0, Jg_ = 0.0, Pi_ = 0.0, V_ = 0.0;
  std::vector<double> Jd_;
};

}  // namespace multigrain::analytic
