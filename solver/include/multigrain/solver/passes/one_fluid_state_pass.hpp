// One-fluid dust state per particle, before the pair loops: eps = sum_j eps_j, sqrt(eps_j) (= sin
// theta_j, whichever variable is evolved: dust_variables.hpp), and the diffusion coefficients
// t~_s,j of the stopping-time law (eq. 33), evaluated once per particle so the pair loop never sees
// the law. Also the run's guard on the dust variables: stops with a message naming the particle
// when the dust fractions leave [0, 1), theta wanders far outside [0, pi/2], or a species' dust
// mass drifts beyond its tolerance.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "multigrain/solver/dust_variables.hpp"
#include "multigrain/solver/fault_injection.hpp"
#include "multigrain/solver/passes/pass.hpp"
#include "multigrain/solver/physics.hpp"
#include "multigrain/solver/sets/particle_set.hpp"

namespace multigrain::solver {

template <int Dim>
class OneFluidStatePass {
 public:
  static PassInfo info() {
    return {"dust_state",
            {"theta", "rho", "m"},
            {"one_fluid.eps", "one_fluid.sin_theta", "one_fluid.tts"}};
  }

  /// gas: the gas law, for the gas sound speed (Epstein drag's thermal speed, the flux cap).
  OneFluidStatePass(OneFluid model, double mass_tolerance, double theta_margin, GasLaw gas)
      : model_(std::move(model)),
        mass_tolerance_(mass_tolerance),
        theta_margin_(theta_margin),
        gas_(gas) {}

  /// accepted: the state is one the integrator keeps (not an intermediate predictor), so the
  /// dust-mass tolerance applies to it.
  double run(const ParticleSet<Dim>& p, bool accepted, PassTimer& timer) {
    PassTimer::Scope s(timer, "dust_state");
    const std::size_t n = p.size(), ns = model_.species();
    const DustVariable variable = model_.variable;
    const Field& field = p.field(dust_variable::field_name(variable));
    stride = species_stride(ns);
    eps.resize(n);
    // Padding lanes are zero from the first sizing on and never written: they add nothing to
    // the dust pass's species sums.
    sin_theta.resize(n * stride, 0.0);
    tts.resize(n * stride, 0.0);
    long bad = -1, wandering = -1;
    // theta may overshoot [0, pi/2] a little near eps = 0 or 1, not by theta_margin; S and s are
    // held >= 0 by the integrators and have no upper end.
    const bool angle = variable == DustVariable::kTheta;
    const double theta_lo = -theta_margin_, theta_hi = 0.5 * std::numbers::pi + theta_margin_;
#pragma omp parallel for schedule(static) reduction(max : bad, wandering) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double* value = field.of(a);
      const double e =
          dust_variable::fractions(variable, value, ns, p.rho[a], sin_theta.data() + a * stride);
      if (angle)
        for (std::size_t j = 0; j < ns; ++j)
          if (!(value[j] >= theta_lo && value[j] <= theta_hi))
            wandering = std::max(wandering, long(a));
      if (!(e < 1.0)) bad = std::max(bad, long(a));
      eps[a] = e;
    }
    if (bad >= 0)
      throw std::runtime_error(fmt::format(
          "dust: the total dust fraction of particle {} left [0, 1) (eps = {:.6g}, evolved as "
          "{})",
          p.id[std::size_t(bad)], eps[std::size_t(bad)], dust_variable::option_name(variable)));
    if (wandering >= 0) {
      const auto a = std::size_t(wandering);
      std::size_t j = 0;
      while (j + 1 < ns && field.of(a)[j] >= theta_lo && field.of(a)[j] <= theta_hi) ++j;
      throw std::runtime_error(fmt::format(
          "dust: theta of species {} at particle {} is {:.6g}, outside [{:.3g}, {:.3g}] (theta = "
          "asin sqrt(eps) lies in [0, pi/2]): the dust update is unstable (time step above its "
          "bound?)",
          j + 1, p.id[a], field.of(a)[j], theta_lo, theta_hi));
    }
    const auto* adiabatic = std::get_if<Adiabatic>(&gas_);
    u_tilde_ = adiabatic ? p.field(kThermalEnergy).value.data() : nullptr;
    gamma_ = adiabatic ? adiabatic->gamma : 1.0;
    cs_ = adiabatic ? 0.0 : std::get<Isothermal>(gas_).cs;
    std::visit([&](const auto& law) { stopping_times(p, law); }, model_.law);
    if (accepted) check_dust_mass(p);
    return kNoBound;
  }

  /// The species stride of sin_theta and tts: the species count, rounded up to the dust
  /// pass's vector width (kSpeciesLanes) beyond one species, so that its species sums are
  /// whole vectors with no remainder.
  static constexpr std::size_t kSpeciesLanes = 4;
  static constexpr std::size_t species_stride(std::size_t ns) {
    return ns == 1 ? 1 : (ns + kSpeciesLanes - 1) / kSpeciesLanes * kSpeciesLanes;
  }

  // Outputs, read by the EOS and dust passes.
  std::vector<double> eps;        // total dust fraction per particle
  std::vector<double>
      sin_theta;  // sqrt(eps_j) = sin theta_j, particle-major, `stride` per particle
  std::vector<double> tts;        // t~_s,j, particle-major, `stride` per particle
  std::size_t stride = 1;

 private:
  // Stopping times (physics.md, "stopping-time conventions"; eq. 33 in the tau form).
  void stopping_times(const ParticleSet<Dim>& p, const ConstTs& law) {
    const std::size_t n = p.size(), ns = law.value.size();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double cap = flux_cap(p, a);
      for (std::size_t j = 0; j < ns; ++j) tts[a * stride + j] = std::min(law.value[j], cap);
    }
  }
  /// The gas sound speed at particle a: the isothermal c_s, or sqrt(gamma (gamma - 1) u_g) with
  /// u_g = u~/(1 - eps) the gas's own thermal energy (eq. 24).
  [[nodiscard]] double gas_sound_speed(std::size_t a) const {
    return u_tilde_ ? std::sqrt(gamma_ * (gamma_ - 1.0) * u_tilde_[a] / (1.0 - eps[a])) : cs_;
  }
  /// The largest stopping time the dust-flux limiter allows at particle a (OneFluid::
  /// limit_flux; Ballabio et al. 2018): h_a/c_s, or no cap; and OneFluid::stopping_time_cap.
  [[nodiscard]] double flux_cap(const ParticleSet<Dim>& p, std::size_t a) const {
    return std::min(
        model_.limit_flux ? p.h[a] / gas_sound_speed(a) : std::numeric_limits<double>::infinity(),
        model_.stopping_time_cap);
  }
  void stopping_times(const ParticleSet<Dim>& p, const ConstTau& law) {
    tau_law(p, law.value, [&](std::size_t, std::size_t j, double) { return law.value[j]; });
  }
  void stopping_times(const ParticleSet<Dim>& p, const ConstK& law) {
    // tau_j = rho_d,j / K_j = eps_j rho / K_j (eq. 32: t_j = rho/K_j, tau_j = eps_j t_j).
    tau_law(p, law.value, [&](std::size_t a, std::size_t j, double eps_j) {
      return eps_j * p.rho[a] / law.value[j];
    });
  }
  void stopping_times(const ParticleSet<Dim>& p, const Epstein& law) {
    // tau_j = rho_grain s_j/(rho v_th) with the total density rho (physics.md §4, as Phantom and
    // the analytic settling reference), v_th = sqrt(8/(pi gamma)) c_s (gamma = 1 isothermal).
    const double v_th_over_cs = std::sqrt(8.0 / (std::numbers::pi * gamma_));
    tau_law(p, law.value, [&](std::size_t a, std::size_t j, double) {
      return law.grain_density * law.value[j] / (p.rho[a] * v_th_over_cs * gas_sound_speed(a));
    });
  }
  /// t~_s,j = tau_j - sum_k eps_k tau_k.
  template <class Tau>
  void tau_law(const ParticleSet<Dim>& p, const std::vector<double>& values, Tau tau) {
    const std::size_t n = p.size(), ns = values.size();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double* sn = sin_theta.data() + a * stride;
      double* tt = tts.data() + a * stride;
      const double cap = flux_cap(p, a);
      double mean_tau = 0.0;  // sum_k eps_k tau_k
      for (std::size_t j = 0; j < ns; ++j) {
        const double eps_j = sn[j] * sn[j];
        tt[j] = std::min(tau(a, j, eps_j), cap);
        if (j == 0 || !fault::kBackreactionFirstOnly) mean_tau += eps_j * tt[j];
      }
      for (std::size_t j = 0; j < ns; ++j) tt[j] -= mean_tau;
    }
  }

 public:
  /// The dust mass per species the guard compares against (empty before the first accepted
  /// evaluation), and its restoration when a checkpointed run resumes.
  [[nodiscard]] const std::vector<double>& initial_mass() const {
    return initial_mass_;
  }
  void set_initial_mass(std::vector<double> mass) {
    initial_mass_ = std::move(mass);
  }

 private:
  /// Sum of m eps_j per species against its value at the first accepted evaluation.
  void check_dust_mass(const ParticleSet<Dim>& p) {
    const std::size_t n = p.size(), ns = model_.species();
    std::vector<double> mass(ns, 0.0);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t j = 0; j < ns; ++j) {
        const double sn = sin_theta[a * stride + j];
        mass[j] += p.m[a] * (sn * sn);
      }
    if (initial_mass_.empty()) {
      initial_mass_ = mass;
      return;
    }
    for (std::size_t j = 0; j < ns; ++j) {
      const double scale = initial_mass_[j] > 0 ? initial_mass_[j] : 1.0;
      const double drift = std::abs(mass[j] - initial_mass_[j]) / scale;
      if (!(drift <= mass_tolerance_)) {
        // Name the particle whose eps_j is largest: where a runaway shows first.
        std::size_t worst = 0;
        const auto eps_j = [&](std::size_t a) {
          return sin_theta[a * stride + j] * sin_theta[a * stride + j];
        };
        for (std::size_t a = 1; a < n; ++a)
          if (eps_j(a) > eps_j(worst)) worst = a;
        throw std::runtime_error(fmt::format(
            "dust: the dust mass of species {} drifted by {:.3g} (relative; the tolerance is "
            "{:.3g}); largest eps_{} = {:.6g} at particle {}",
            j + 1, drift, mass_tolerance_, j + 1, eps_j(worst), p.id[worst]));
      }
    }
  }

  OneFluid model_;
  double mass_tolerance_, theta_margin_;
  GasLaw gas_;
  // Of the current run(): the isothermal c_s, or the thermal energies u~ and gamma.
  double cs_ = 0.0, gamma_ = 1.0;
  const double* u_tilde_ = nullptr;
  std::vector<double> initial_mass_;
};

}  // namespace multigrain::solver
