// Dust diffusion in the terminal-velocity approximation with particles held fixed, uniform rho,
// isothermal gas and constant t_s (Price & Laibe 2015, MNRAS 451, 813, §4.3): eq. (23) becomes
// d eps/dt = eta div(eps grad eps), eta = t_s cs^2, a porous-medium equation whose compactly
// supported self-similar (Barenblatt) solution in nu dimensions is
//   eps(r,t) = eps0 (tau0/tau)^(nu/(nu+2)) [1 - (r/rc)^2 (tau0/tau)^(2/(nu+2))]_+,
//   tau0 = rc^2/(4(nu+2) eps0), tau = tau0 + eta t/2   (physics.md §6).
#pragma once

#include <vector>

#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

struct DiffusionSetup {
  int dim = 3;
  double eps0 = 0.1;
  double rc = 0.25;
  double ts = 0.1;
  double cs = 1.0;
  void validate() const;
};

class DustDiffusion {
 public:
  explicit DustDiffusion(DiffusionSetup setup);
  [[nodiscard]] double eps(double t, double r) const;
  /// Radius of the support at time t.
  [[nodiscard]] double front(double t) const;
  [[nodiscard]] double eta() const { return setup_.ts * setup_.cs * setup_.cs; }
  /// Columns x (distance from the centre), eps.
  [[nodiscard]] Table evaluate(double t, const std::vector<double>& x) const;

 private:
  DiffusionSetup setup_;
  double tau0_;
};

}  // namespace multigrain::analytic
