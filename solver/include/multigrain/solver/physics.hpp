// What a scene asks of the solver: dimension, kernel, gas law and the optional physics, each a
// small struct with its own parameters. The solver turns this into the passes it runs; anything
// not asked for is never entered.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "multigrain/solver/kernels.hpp"

namespace multigrain::solver {

struct Isothermal {
  double cs = 1.0;  // P = cs^2 rho_g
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

// ---- stopping-time laws (physics.md, "stopping-time conventions"), one value per species ----
// A runtime choice evaluated per particle before the pair loops (OneFluidStatePass), so the laws
// never multiply template instantiations.

/// The coefficient t~_s,j of eq. 28 itself, constant (for one species the t_s of eq. 7).
struct ConstTs {
  std::vector<double> value;
  /// Whether a pair's drag depends on its projected velocity difference u (drag passes gather
  /// u for the rates only then).
  static constexpr bool kDependsOnPairVelocity = false;
};
/// The physical stopping time tau_j = rho_d,j / K_j, constant; t~_s,j = tau_j - sum_k eps_k
/// tau_k (eq. 33 in the tau form).
struct ConstTau {
  std::vector<double> value;
  static constexpr bool kDependsOnPairVelocity = false;  // as ConstTs
};
/// Constant drag coefficients K_j: tau_j = eps_j rho / K_j (eq. 32-33).
struct ConstK {
  std::vector<double> value;
  static constexpr bool kDependsOnPairVelocity = false;  // as ConstTs
};
/// Epstein drag on spheres of radius s_j (the values; the paper's eq. 35) and intrinsic density
/// grain_density: tau_j = rho_grain s_j / (rho v_th), v_th = sqrt(8/(pi gamma)) c_s (gamma = 1
/// for an isothermal gas). Which rho: the two-fluid pair uses the gas density of the pair (the
/// grain's own momentum equation; Laibe & Price 2012b, MNRAS 420, 2365), the one-fluid mixture
/// the total density (as Phantom and the analytic settling reference do). Two-fluid pairs also
/// take the supersonic correction of Kwok 1975 (ApJ 198, 583) when `supersonic`: the drag is
/// multiplied by sqrt(1 + 9 pi/128 u^2/c_s^2), u the pair's projected velocity difference.
struct Epstein {
  std::vector<double> value;  // grain radius per species
  double grain_density = 3.0;
  bool supersonic = true;
  static constexpr bool kDependsOnPairVelocity = true;  // Kwok's supersonic correction
};
using StoppingLaw = std::variant<ConstTs, ConstTau, ConstK, Epstein>;

/// Values of a law (one per species or phase).
const std::vector<double>& law_values(const StoppingLaw& law);
/// "ts", "tau", "K" or "sizes": the command-line name of the law's parameter.
const char* law_parameter(const StoppingLaw& law);

// ---- the dust model: one choice per run ---------------------------------------------------

struct NoDust {
  void validate() const {}
};

/// The evolved one-fluid dust variable (physics.md §4, "positivity"), one per species j:
/// theta_j = asin sqrt(eps_j) (the paper's eq. 36), S_j = sqrt(eps_j rho) (Price & Laibe 2015,
/// MNRAS 451, 813), or s_j = sqrt(rho_d,j/rho_g) = sqrt(eps_j/(1 - eps)) (Ballabio et al. 2018,
/// MNRAS 477, 2766, whose one-species s = sqrt(eps/(1 - eps)) this is; for several species we
/// take the total eps in 1 - eps, which bounds the total below 1, where Phantom's multigrain
/// takes sqrt(eps_j/(1 - eps_j)), which bounds each eps_j only). Each is >= 0, so each eps_j >=
/// 0. Or eps_j itself (kEps), with its own pair flux: the arithmetic mean of eps t~_s in place
/// of eq. 41's geometric one, capped by the donor's share so that eps_j stays >= 0 under a
/// time-step bound of its own. See dust_variables.hpp for the updates.
enum class DustVariable { kTheta, kSqrtEpsRho, kSqrtDustToGas, kEps };
/// The eps variable's pair flux (OneFluid::dust_flux).
enum class DustFlux { kMean, kDonor, kLimited };

/// One-fluid dust in the terminal-velocity approximation, any number of species (MULTIGRAIN;
/// Hutchison, Price & Laibe 2018, MNRAS 476, 2186; the paper's eqs. 25-36), evolved as
/// theta_j = asin(sqrt(eps_j)) (the paper's eq. 36) or another DustVariable. With an adiabatic gas
/// the thermal-energy field holds u~ = (1 - eps) u_g (eq. 24: P = (gamma - 1) rho u~), evolved by
/// eq. 39 plus the dust-diffusion term of Price & Laibe 2015 (see OneFluidDustPass).
struct OneFluid {
  StoppingLaw law = ConstTs{};
  /// The dust-flux limiter of Ballabio et al. 2018 (MNRAS 477, 2766, §2.3; Phantom's
  /// ilimitdustflux): every stopping time capped at the local sound-crossing time of the kernel,
  /// tau_j <= h/c_s (t~_s,j <= h/c_s for the --ts law), before t~_s,j is formed. Where tau_j
  /// exceeds h/c_s the grain is not in the terminal-velocity regime on the scale of the
  /// kernel anyway, and the cap keeps the parabolic dust step, ~h^2/(eps t~ c_s^2), at least
  /// ~h/(eps c_s), no shorter than the Courant step: at the top of a disc column, where tau ~
  /// 1/rho grows, the step otherwise collapses. It reduces the dust flux only where it acts.
  bool limit_flux = false;
  /// Artificial viscosity multiplied by the gas fraction (1 - eps_a), as the paper writes q
  /// (Hutchison et al. 2018, eq. 40); whether it belongs is open upstream (Phantom issue 857).
  bool viscosity_gas_fraction = false;
  /// Adiabatic: what the gas carries as it moves against the dust relative to the barycentre
  /// (OneFluidDustPass): its enthalpy u + P/rho_g = gamma u (true), which includes the pressure
  /// work of that motion and the drag heating, or its internal energy u alone (Price & Laibe
  /// 2015, as Phantom), which drops them: an error of first order in t_s.
  bool energy_flux_enthalpy = true;
  /// The dust operator divided, pair by pair, by the mean second moment of the kernel gradient
  /// of the two particles (OneFluidDustPass): removes the lattice bias of the plain operator
  /// (2 % in 1D at hfact 1.2).
  bool normalise_moment = false;
  DustVariable variable = DustVariable::kTheta;
  /// The eps variable only: its pair flux, the capped arithmetic mean (pairs::
  /// dust_mean_diffusivity), the donor cell (pairs::dust_donor_diffusivity: upwind, first order)
  /// or the donor cell with a limited reconstruction (pairs::dust_limited_diffusivity).
  DustFlux dust_flux = DustFlux::kMean;
  [[nodiscard]] std::size_t species() const { return law_values(law).size(); }
  /// Throws ParameterError naming the offending setting.
  void validate() const;
  /// A fixed cap on every stopping time tau_j, in code units, applied as limit_flux's (the
  /// smaller of the two acts). The settling scene's --dust-flux-limit tva sets it to 1/Omega:
  /// where tau_j Omega > 1 the terminal-velocity approximation, which needs the stopping time
  /// short against the dynamical time (Price & Laibe 2015, MNRAS 451, 813), no longer holds, so
  /// the cap changes only what the method cannot represent, and unlike h/c_s it does not
  /// tighten as the resolution grows.
  double stopping_time_cap = std::numeric_limits<double>::infinity();
};

enum class Reconstruction { kOff, kLinear, kMc };
enum class DragIntegration { kExplicit, kImplicit };

/// Two-fluid dust: gas and one particle set per dust phase, coupled by drag (the paper's eqs.
/// 9-12, with the velocity reconstruction 44-47 of Price & Laibe 2020). Parameters only: the
/// drag pass that uses them comes with the two-fluid issue; a run asking for it is refused.
struct TwoFluid {
  StoppingLaw drag = ConstK{{1.0}};  // one value per dust phase
  Reconstruction reconstruct = Reconstruction::kMc;
  DragIntegration integration = DragIntegration::kImplicit;
  [[nodiscard]] std::size_t phases() const { return law_values(drag).size(); }
  void validate() const;
};

using DustModel = std::variant<NoDust, OneFluid, TwoFluid>;

struct Physics {
  int dim = 1;
  KernelKind kernel = KernelKind::kCubic;
  double hfact = 0.0;  // h = hfact (m/rho)^(1/nu); 0 = the kernel's default
  GasLaw gas = Isothermal{};
  std::optional<Viscosity> viscosity = Viscosity{};
  std::optional<Conductivity> conductivity;
  std::optional<VerticalGravity> gravity;
  DustModel dust = NoDust{};
  /// Particles held fixed (no forces, no motion): only the dust variables evolve, as in the
  /// dust-diffusion test of Price & Laibe 2015, MNRAS 451, 813, §4.2.
  bool fixed_particles = false;
  double h_tolerance = 1e-4;  // relative tolerance of the h-rho Newton-Raphson iteration
  int h_max_iterations = 50;
  double courant = 0.3;        // C_cour
  double force_factor = 0.25;  // C_force
  /// Dust diffusion: the fraction of the integrator's stability limit used by the time step
  /// (see OneFluidDustPass); 1 is the limit itself.
  double dust_factor = 0.5;
  /// Explicit two-fluid drag: dt <= drag_factor min t_s (Phantom's 0.9).
  double drag_factor = 0.9;
  /// Verlet skins of the neighbour list, relative to the kernel support (see NeighbourList):
  /// the list is reused across steps until the skin is used up by particle motion and growth
  /// of h; pair loops visit only the core while the core margin suffices.
  double neighbour_skin = 0.1;
  double neighbour_core_skin = 0.01;
  /// Velocity gradients (the paper's eq. 47), for passes that need them (velocity reconstruction,
  /// switches). Off unless asked for: the pass is then never entered.
  bool velocity_gradients = false;
  /// Bounds on the dust state that stop a run with a message (see OneFluidStatePass): the
  /// relative drift of any species' dust mass, and the angle theta_j may reach before it is
  /// taken as wandering (theta = asin sqrt(eps) lies in [0, pi/2]; the update may overshoot a
  /// little near eps = 0 or 1, but not by this much).
  double dust_mass_tolerance = 1e-3;
  double theta_margin = 0.5;
  int threads = 0;  // 0 = OpenMP default

  [[nodiscard]] bool adiabatic() const { return std::holds_alternative<Adiabatic>(gas); }
  [[nodiscard]] const OneFluid* one_fluid() const { return std::get_if<OneFluid>(&dust); }
  [[nodiscard]] std::size_t dust_species() const {
    return one_fluid() ? one_fluid()->species() : 0;
  }
  /// Throws ParameterError naming the offending setting.
  void validate() const;
};

KernelKind kernel_from_name(const std::string& name);
std::string kernel_name(KernelKind k);
double default_hfact(KernelKind k);

}  // namespace multigrain::solver
