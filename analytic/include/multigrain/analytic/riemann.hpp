// Exact solution of the 1-D Riemann problem for an ideal (adiabatic) or isothermal gas.
// References: Toro (2009), "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed.,
// ch. 4 (pressure function eqs. 4.5-4.8, 4.37; star densities 4.50, 4.53, 4.57, 4.60; wave speeds
// 4.52, 4.55, 4.59, 4.62; fans 4.56, 4.63); isothermal gas: LeVeque (2002), "Finite Volume Methods
// for Hyperbolic Problems", §14.6 (isothermal Hugoniot locus and integral curves).
#pragma once

namespace multigrain::analytic {

/// Self-similar solution W(xi), xi = (x - x0)/t, of a Riemann problem between two uniform states.
/// The solution has a left wave (shock or rarefaction), a contact at the star velocity and a
/// right wave. For a shock the head and tail speeds are both the shock speed. Vacuum-generating
/// data are rejected with multigrain::ParameterError.
class ExactRiemann {
 public:
  struct State {
    double rho = 1.0;  // density
    double v = 0.0;    // velocity
    double P = 1.0;    // pressure (isothermal: c^2 rho)
  };
  enum class Wave { kShock, kRarefaction };

  /// Ideal gas P = (gamma - 1) rho e, gamma > 1.
  static ExactRiemann adiabatic(State left, State right, double gamma);
  /// Isothermal gas P = c^2 rho (the P of the inputs is ignored and recomputed).
  static ExactRiemann isothermal(State left, State right, double c);

  /// The state at xi = (x - x0)/t; xi = -inf / +inf give the left / right state.
  [[nodiscard]] State sample(double xi) const;

  [[nodiscard]] bool is_isothermal() const { return isothermal_; }
  [[nodiscard]] double gamma() const { return gamma_; }  // 1 for isothermal
  [[nodiscard]] const State& left() const { return L_; }
  [[nodiscard]] const State& right() const { return R_; }
  /// Sound speed of a state: sqrt(gamma P/rho), or c for isothermal gas.
  [[nodiscard]] double sound_speed(const State& s) const;

  // Star region (between the left and right waves).
  [[nodiscard]] double p_star() const { return p_star_; }
  [[nodiscard]] double v_star() const { return v_star_; }
  [[nodiscard]] double rho_star_left() const { return rho_star_L_; }
  [[nodiscard]] double rho_star_right() const { return rho_star_R_; }

  // Wave structure. Left wave occupies [left_head, left_tail], right wave [right_tail, right_head].
  [[nodiscard]] Wave left_wave() const { return left_wave_; }
  [[nodiscard]] Wave right_wave() const { return right_wave_; }
  [[nodiscard]] double left_head() const { return left_head_; }
  [[nodiscard]] double left_tail() const { return left_tail_; }
  [[nodiscard]] double contact_speed() const { return v_star_; }
  [[nodiscard]] double right_tail() const { return right_tail_; }
  [[nodiscard]] double right_head() const { return right_head_; }

 private:
  ExactRiemann() = default;
  void solve_adiabatic();
  void solve_isothermal();
  void set_waves();
  [[nodiscard]] State sample_fan(double xi, bool left_side) const;

  bool isothermal_ = false;
  double gamma_ = 1.4;
  double c_iso_ = 1.0;
  State L_, R_;
  double p_star_ = 0.0, v_star_ = 0.0, rho_star_L_ = 0.0, rho_star_R_ = 0.0;
  Wave left_wave_ = Wave::kShock, right_wave_ = Wave::kShock;
  double left_head_ = 0.0, left_tail_ = 0.0, right_tail_ = 0.0, right_head_ = 0.0;
};

}  // namespace multigrain::analytic
