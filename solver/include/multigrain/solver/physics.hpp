// What a scene asks of the solver: dimension, kernel, gas law and the optional physics. The
// solver turns this into the passes it runs; anything not asked for is never entered.
#pragma once

#include <optional>
#include <string>
#include <variant>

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

struct Physics {
  int dim = 1;
  KernelKind kernel = KernelKind::kCubic;
  double hfact = 0.0;  // h = hfact (m/rho)^(1/nu); 0 = the kernel's default
  GasLaw gas = Isothermal{};
  std::optional<Viscosity> viscosity = Viscosity{};
  std::optional<Conductivity> conductivity;
  std::optional<VerticalGravity> gravity;
  double h_tolerance = 1e-4;  // relative tolerance of the h-rho Newton-Raphson iteration
  int h_max_iterations = 50;
  double courant = 0.3;       // C_cour
  double force_factor = 0.25; // C_force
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
