// Equation of state: pressure and sound speed per particle, and the per-particle factors the
// pair loops gather. The gas law is a policy chosen once per pass (one std::visit), so the loop
// carries no branch on it. With one-fluid dust the pressure is that of the gas fraction.
#pragma once

#include <cmath>
#include <variant>
#include <vector>

#include "multigrain/solver/fault_injection.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class EosPass {
 public:
  using K = Kernel<Shape, Dim>;
  static PassInfo info() {
    return {"eos",
            {"rho", "omega", "h", "u", "one_fluid.eps"},
            {"eos.P", "eos.cs", "eos.pfac", "eos.qfac", "eos.inv_h", "eos.gnorm"}};
  }

  /// viscosity_gas_fraction: q scaled by (1 - eps_a) (OneFluid::viscosity_gas_fraction).
  explicit EosPass(GasLaw gas, bool viscosity_gas_fraction = false)
      : gas_(gas), viscosity_gas_fraction_(viscosity_gas_fraction) {}

  /// eps: the dust fraction per particle (one-fluid dust), or nullptr for pure gas.
  double run(const ParticleSet<Dim>& p, const double* eps, PassTimer& timer) {
    PassTimer::Scope s(timer, "eos");
    const std::size_t n = p.size();
    P.resize(n);
    cs.resize(n);
    pfac.resize(n);
    qfac.resize(n);
    inv_h.resize(n);
    gnorm.resize(n);
    std::visit([&](const auto& law) { loop(p, eps, law); }, gas_);
    return kNoBound;
  }

  // Outputs, read by the force and dust passes.
  std::vector<double> P, cs;
  std::vector<double> pfac;   // P/(Omega rho^2), the pressure factor of eq. 38
  std::vector<double> qfac;   // 1/(Omega rho), the viscosity factor of eq. 38 with eq. 40
  std::vector<double> inv_h;  // 1/h
  std::vector<double> gnorm;  // C/h^(nu+1), the kernel-gradient factor at h

 private:
  void loop(const ParticleSet<Dim>& p, const double* eps, const Isothermal& iso) {
    const std::size_t n = p.size();
    const double cs_iso = iso.cs;
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double rho = p.rho[a];
      // With dust, P = c_s^2 rho_g = c_s^2 (1 - eps) rho (the paper's eq. 24, isothermal).
      const double gas_fraction = eps ? 1.0 - eps[a] : 1.0;
      P[a] = fault::kPressure * cs_iso * cs_iso * gas_fraction * rho;
      cs[a] = cs_iso;
      factors(p, a, rho, viscosity_gas_fraction_ ? gas_fraction : 1.0);
    }
  }
  /// With one-fluid dust u holds u~ = (1 - eps) u_g, so P = (gamma - 1) rho u~ (eq. 24) and the
  /// sound speed sqrt(gamma P/rho) is the mixture's, c~_s = sqrt(1 - eps) c_s, the speed of its
  /// waves in the terminal-velocity limit: the Courant condition and the viscosity use it.
  void loop(const ParticleSet<Dim>& p, const double* eps, const Adiabatic& ad) {
    const std::size_t n = p.size();
    const double gamma = ad.gamma;
    const double* u = p.field(kThermalEnergy).value.data();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double rho = p.rho[a];
      P[a] = fault::kPressure * (gamma - 1.0) * rho * u[a];  // eq. 24
      cs[a] = std::sqrt(gamma * P[a] / rho);
      factors(p, a, rho, viscosity_gas_fraction_ && eps ? 1.0 - eps[a] : 1.0);
    }
  }
  void factors(const ParticleSet<Dim>& p, std::size_t a, double rho, double q_scale) {
    pfac[a] = P[a] / (p.omega[a] * rho * rho);
    qfac[a] = q_scale / (p.omega[a] * rho);
    inv_h[a] = 1.0 / p.h[a];
    gnorm[a] = fault::kKernelGradient * K::norm() / (K::h_power(p.h[a]) * p.h[a]);
  }

  GasLaw gas_;
  bool viscosity_gas_fraction_;
};

}  // namespace multigrain::solver
