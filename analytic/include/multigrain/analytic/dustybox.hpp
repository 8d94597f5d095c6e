// DUSTYBOX: exact 0-D drag relaxation of a uniform gas + N dust species mixture
// (Laibe & Price 2011, eq. 6 for one species; Benitez-Llambay, Krapp & Pessah 2019, ApJS 241, 25,
// for N species): dv_g/dt = sum_j K_j (v_dj - v_g)/rho_g, dv_dj/dt = -K_j (v_dj - v_g)/rho_dj.
// The linear system is solved exactly as v(t) = exp(M t) v(0).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

struct DustyBoxSetup {
  double rho_g = 1.0;
  std::vector<double> rho_d{1.0};  // > 0
  std::vector<double> K{0.35};     // >= 0
  double v_g = 0.0;                // initial gas velocity
  std::vector<double> v_d{1.0};    // initial dust velocities
  void validate() const;
};

class DustyBox {
 public:
  explicit DustyBox(DustyBoxSetup setup);
  /// Velocities (v_g, v_d1, ..., v_dN) at time t.
  [[nodiscard]] Eigen::VectorXd velocities(double t) const;
  /// Total kinetic energy lost to drag (heat given to the gas, per unit volume) by time t.
  [[nodiscard]] double heat(double t) const;
  /// Columns x, rho_g, v_g, rho_d[j], v_d[j] (uniform in x).
  [[nodiscard]] Table evaluate(double t, const std::vector<double>& x) const;
  [[nodiscard]] const DustyBoxSetup& setup() const { return setup_; }

 private:
  DustyBoxSetup setup_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd v0_;
};

}  // namespace multigrain::analytic
