// What a scene asks of the solver: dimension, kernel, gas law and the optional physics. The
// solver turns this into the passes it runs; anything not asked for is never entered.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "multigrain/solver/kernels.hpp"

namespace multigrain::solver {

struct Isothermal {
  double cs = 1.0;  // P = cs^2 rho
};
struct Adiabatic {
  double gamma = 5.0 / 3.0;  // P = (gamma - 1) rho u, with the energy equation (39)
};
using GasLaw = std::variant<Isothermal, Adiabatic>;

/// Artificial viscosity (Monaghan 1997; the paper's eq. 40): v_sig = alpha cs + beta |v.r|.
struct Viscosity {
  double alpha = 1.0;
  double beta = 2.0;
};
/// Artificial conductivity (Price 2008, JCP 227, 10040; Phantom's form), adiabatic gas only:
/// v_sig^u = sqrt(|P_a - P_b| / rho_ab).
struct Conductivity {
  double alpha_u = 1.0;
};
/// External vertical gravity g = -Omega^2 z along the last axis (thin-disc column).
struct VerticalGravity {
  double omega = 1.0;
};

/// One-fluid dust in the terminal-velocity approximation, any number of species (MULTIGRAIN;
/// Hutchison, Price & Laibe 2018, MNRAS 476, 2186; the paper's eqs. 25-36), evolved as
/// theta_j = asin(sqrt(eps_j)) (the paper's eq. 36). Isothermal gas only for now: with an
/// adiabatic gas the thermal energy needs its own diffusion term (Price & Laibe 2015).
struct OneFluidDust {
  /// How the stopping times are given, per species (see physics.md, "stopping-time
  /// conventions"): kTs: the coefficient t~_s,j of eq. 28 itself (constant; for one species
  /// the t_s of eq. 7); kTau: the physical stopping time tau_j = rho_d,j / K_j (constant),
  /// t~_s,j = tau_j - sum_k eps_k tau_k (eq. 33); kK: constant drag coefficients K_j,
  /// tau_j = eps_j rho / K_j.
  enum class Law { kTs, kTau, kK };
  Law law = Law::kTs;
  std::vector<double> value;  // t~_s,j, tau_j or K_j, one per species
  [[nodiscard]] std::size_t species() const { return value.size(); }
};

struct Physics {
  int dim = 1;
  KernelKind kernel = KernelKind::kCubic;
  double hfact = 0.0;  // h = hfact (m/rho)^(1/nu); 0 = the kernel's default
  GasLaw gas = Isothermal{};
  std::optional<Viscosity> viscosity = Viscosity{};
  std::optional<Conductivity> conductivity;
  std::optional<VerticalGravity> gravity;
  std::optional<OneFluidDust> dust;
  /// Particles held fixed (no forces, no motion): only the dust variables evolve, as in the
  /// dust-diffusion test of Price & Laibe 2015, MNRAS 451, 813, §4.2.
  bool fixed_particles = false;
  double h_tolerance = 1e-4;  // relative tolerance of the h-rho Newton-Raphson iteration
  int h_max_iterations = 50;
  double courant = 0.3;       // C_cour
  double force_factor = 0.25; // C_force
  /// Dust diffusion: dt <= dust_factor / (row sum of the rate matrix); <= 1 is stable (see
  /// Sph::dust_pass).
  double dust_factor = 0.5;
  /// Verlet skins of the neighbour list, relative to the kernel support (see NeighbourList):
  /// the list is reused across steps until the skin is used up by particle motion and growth
  /// of h; pair loops visit only the core while the core margin suffices.
  double neighbour_skin = 0.1;
  double neighbour_core_skin = 0.01;
  /// Velocity gradients (the paper's eq. 47), for passes that need them (velocity reconstruction,
  /// switches). Off unless asked for: the pass is then never entered.
  bool velocity_gradients = false;
  int threads = 0;  // 0 = OpenMP default

  [[nodiscard]] bool adiabatic() const { return std::holds_alternative<Adiabatic>(gas); }
  /// Throws ParameterError naming the offending setting.
  void validate() const;
};

KernelKind kernel_from_name(const std::string& name);
std::string kernel_name(KernelKind k);
double default_hfact(KernelKind k);

}  // namespace multigrain::solver
