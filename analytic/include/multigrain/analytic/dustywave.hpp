// DUSTYWAVE: exact solution of the linearised two-fluid equations (Laibe & Price 2011, MNRAS 418,
// 1491, eqs. 1-5 linearised; physics.md §1) for a gas and N dust species, each with its own drag
// coefficient K_j, for one Fourier mode. The state X = (drho_g, dv_g, [dP_g], drho_d1, dv_d1, ...)
// obeys dX/dt = A X, so X(t) = exp(A t) X(0): exact for any initial amplitudes, any K_j >= 0,
// isothermal or adiabatic gas, with no special cases.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <span>
#include <string>
#include <vector>

#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

struct DustyWaveSetup {
  double rho_g = 1.0;              // background gas density
  std::vector<double> rho_d{1.0};  // background dust density per species (> 0)
  std::vector<double> K{1000.0};   // drag coefficient per species (>= 0)
  double cs = 1.0;                 // sound speed (isothermal, or adiabatic sqrt(gamma P/rho))
  bool adiabatic = false;
  double gamma = 5.0 / 3.0;
  double L = 1.0;      // box length; k = 2 pi mode / L
  int mode = 1;        // wavenumber index
  double amp = 1e-4;   // relative density amplitude A: rho = rho0 (1 + A sin kx), all phases
  double vfac = 1.0;   // velocity amplitude in units of A cs: v = vfac A cs sin kx, all phases
  void validate() const;  // throws ParameterError
};

class DustyWave {
 public:
  using Complex = std::complex<double>;
  explicit DustyWave(DustyWaveSetup setup);
  /// General initial condition: complex amplitudes X0 (field f = f0 + Re[X0_f e^{ikx}]) in the
  /// state order above.
  DustyWave(DustyWaveSetup setup, Eigen::VectorXcd initial_amplitudes);

  [[nodiscard]] std::size_t species() const { return setup_.rho_d.size(); }
  [[nodiscard]] double wavenumber() const { return k_; }
  [[nodiscard]] const DustyWaveSetup& setup() const { return setup_; }
  [[nodiscard]] const Eigen::MatrixXcd& matrix() const { return A_; }
  /// Complex amplitudes at time t, X(t) = exp(A t) X(0). A t where the solution cannot be
  /// evaluated (an undamped phase past double precision) or is no longer linear (a density
  /// perturbation as large as its background) is refused (ParameterError naming --t).
  [[nodiscard]] Eigen::VectorXcd amplitudes(double t) const;
  /// Mode frequencies omega (perturbations ∝ exp(i(kx - omega t))), omega = i * eig(A).
  [[nodiscard]] Eigen::VectorXcd frequencies() const;

  // Indices into the state vector.
  [[nodiscard]] int rho_g_index() const { return 0; }
  [[nodiscard]] int v_g_index() const { return 1; }
  [[nodiscard]] int P_index() const { return 2; }  // adiabatic only
  [[nodiscard]] int rho_d_index(std::size_t j) const { return gas_vars_ + 2 * int(j); }
  [[nodiscard]] int v_d_index(std::size_t j) const { return gas_vars_ + 2 * int(j) + 1; }

  /// Columns x, rho_g, v_g, rho_d[j], v_d[j] ... (and u_g last when adiabatic) at time t.
  [[nodiscard]] Table evaluate(double t, std::span<const double> x) const;
  /// The same into `table`, reusing its storage when it already has these columns and rows
  /// (repeated evaluation, e.g. every output time of a study, then allocates nothing).
  void evaluate_into(double t, std::span<const double> x, Table& table) const;
  [[nodiscard]] std::vector<std::string> column_names() const;

 private:
  /// The time after which every moving mode has decayed to round-off (infinity if one never
  /// does): the state there is the limit t -> inf.
  [[nodiscard]] double stationary_time() const;
  /// Species j, a stiff trace, at t into X: driven by the gas's modes, without backreaction.
  void trace_solution(std::size_t j, double t, Eigen::VectorXcd& X) const;
  DustyWaveSetup setup_;
  int gas_vars_ = 2;
  double k_ = 0.0;
  Eigen::MatrixXcd A_;
  Eigen::VectorXcd X0_;
  double stationary_after_ = 0.0;
  // The stiff traces solved apart (the other species are solved with the gas by exp(A t)).
  std::vector<std::size_t> trace_;
  std::vector<int> solved_rows_;  // rows of the full state vector in the solved system
  Eigen::MatrixXcd A_solved_;
  Eigen::VectorXcd X0_solved_, mode_rates_, gas_velocity_modes_;
};

/// The three roots omega of the one-species dispersion relation (Laibe & Price 2011, eq. 8 of
/// the paper): (w^2 - cs^2 k^2) + i/(ts w) (w^2 - ct^2 k^2) = 0, ct = cs (1+rho_d/rho_g)^(-1/2).
/// With w = i s the cubic ts s^3 + s^2 + ts cs^2 k^2 s + ct^2 k^2 = 0 has real coefficients;
/// it is solved with GSL's companion-matrix solver and polished by Newton's method.
std::array<std::complex<double>, 3> dustywave_dispersion_roots(double rho_g, double rho_d,
                                                               double cs, double K, double k);

}  // namespace multigrain::analytic
