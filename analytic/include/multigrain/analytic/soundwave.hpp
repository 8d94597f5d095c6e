// Linear gas sound wave (isothermal or adiabatic): a right-going wave
// rho = rho0 (1 + A sin(k(x - cs t))), v = A cs sin(k(x - cs t)), the exact solution of the
// linearised Euler equations (e.g. Landau & Lifshitz, Fluid Mechanics §64).
#pragma once

#include <vector>

#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

struct SoundWaveSetup {
  double rho = 1.0;
  double cs = 1.0;  // isothermal cs, or adiabatic sqrt(gamma P0/rho0)
  bool adiabatic = false;
  double gamma = 5.0 / 3.0;
  double L = 1.0;
  int mode = 1;
  double amp = 1e-4;
  void validate() const;
};

class SoundWave {
 public:
  explicit SoundWave(SoundWaveSetup setup);
  [[nodiscard]] double wavenumber() const { return k_; }
  /// Columns x, rho_g, v_g (and u_g when adiabatic).
  [[nodiscard]] Table evaluate(double t, const std::vector<double>& x) const;
  [[nodiscard]] const SoundWaveSetup& setup() const { return setup_; }

 private:
  SoundWaveSetup setup_;
  double k_;
};

}  // namespace multigrain::analytic
