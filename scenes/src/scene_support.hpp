// Internal to the scenes library: what the scenes share, defined by purpose in
// scene_params.cpp (parameters), scene_placement.cpp (lattices, tubes, columns),
// drag_models.cpp (the two-fluid drag model) and comparisons.cpp (error norms); and the scene
// builders the registry lists (one file per family of scenes).
#pragma once

#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "multigrain/scenes/scenes.hpp"
#include "multigrain/solver/lattice.hpp"

namespace multigrain::scenes::detail {

inline constexpr double kPi = std::numbers::pi;

/// Parameters every scene shares (numerics, not physics), with the scene's default viscosity.
std::vector<ParamSpec> numerics_params(const std::string& default_alpha,
                                       const std::string& default_beta);
void apply_numerics(const ParamValues& v, solver::Physics& phys);
/// The numerics of the dust method phys.dust holds, read only where they apply (so that one
/// given where it does not is refused): --cdrag with explicit two-fluid drag, --cdust and
/// --dust-mass-tol with one-fluid dust. Call once phys.dust is set.
void apply_dust_numerics(const ParamValues& v, solver::Physics& phys);
/// --dust-flux-limit on|off of the one-fluid scenes (solver::OneFluid::limit_flux), with the
/// scene's default; with_tva adds tva (solver::OneFluid::stopping_time_cap at 1/Omega) for a
/// scene that has an Omega, and auto (the scene picks by dimension).
ParamSpec dust_flux_limit_param(const std::string& default_value, bool with_tva = false);
/// --visc-eps-factor on|off of the one-fluid scenes (solver::OneFluid::viscosity_gas_fraction).
ParamSpec visc_eps_factor_param();
/// --dust-energy-flux enthalpy|energy of the adiabatic one-fluid scenes
/// (solver::OneFluid::energy_flux_enthalpy).
ParamSpec dust_energy_flux_param();
/// --dust-moment plain|normalised of the one-fluid scenes (solver::OneFluid::normalise_moment),
/// with the scene's default.
ParamSpec dust_moment_param(const char* fallback = "plain");
/// --variable theta|sqrt-eps-rho|sqrt-dtg|eps of the one-fluid scenes (solver::OneFluid::variable),
/// and the variable it names.
ParamSpec dust_variable_param(const char* fallback = "theta");
solver::DustVariable dust_variable_of(const ParamValues& v);
/// Throws ParameterError for the first of `names` that was given a value other than its
/// default (read from the scene's `specs`, so that it cannot drift), saying it applies to
/// `method` only. A snapshot's or checkpoint's parameters carry every value, defaults
/// included, as given: those must pass.
void refuse_other_method_params(const ParamValues& v, const std::vector<ParamSpec>& specs,
                                const std::vector<const char*>& names, const char* method,
                                const char* why);
/// --cdrag, the explicit drag's time-step factor (dt <= cdrag min t_s), as every two-fluid
/// scene takes it.
ParamSpec cdrag_spec(const char* help = "explicit drag: dt <= cdrag min t_s");
void append(std::vector<ParamSpec>& to, std::vector<ParamSpec> from);
/// --dim of a scene built in 1D and 3D; ParameterError naming the scene for 2.
int dimension_1_or_3(const ParamValues& v, const char* scene);
/// The periodic lattice of a wave scene: n per wavelength of spacing dx along x and, in 3D,
/// --ny rows and layers across (--lattice cubic, or close-packed: even --ny, layers stacked ABC
/// in a multiple of 3).
solver::LatticePoints wave_lattice(const ParamValues& v, int dim, int n, double dx);
/// h = hfact (m/rho)^(1/dim) for the physics' kernel.
double initial_h(const solver::Physics& phys, double m, double rho);

/// A hydrostatic isothermal column rho = rho0 exp(-z^2/2H^2) on [-zmax, zmax] in st: in 1D n
/// equal-mass particles placed by the mass coordinate (open ends); in 3D layers of a stratified
/// lattice, n across the periodic Lxy x Lxy box at the midplane; masses, zero velocities, h.
/// Returns the vertical axis.
int gaussian_column(const solver::Physics& phys, int n, double rho0, double H, double zmax,
                    double Lxy, InitialState& st);
/// The same for any column even in z on [-zmax, zmax]: `mass_below(z)`, the column mass from
/// the midplane to |z| (per unit area), and `density(z)`.
/// `phantom_lattice` (3D): Phantom's column instead (solver::make_phantom_column), Lxy wide in x
/// and as deep in y as its 24 layers make it (st.hi[1]).
int stratified_column(const solver::Physics& phys, int n,
                      const std::function<double(double)>& mass_below,
                      const std::function<double(double)>& density, double zmax, double Lxy,
                      InitialState& st, bool phantom_lattice = false);
/// The periodic pair of shock tubes of the sod and dustyshock scenes on [-1, 1): equal-mass
/// particles (mass rhoL/n) on [-1, 0) at the left density and on [0, 1) at the right, at (i +
/// 1/2 + shift) spacings, the last of each state at i + 1/2 so that none crosses an interface.
/// Throws ParameterError when n gives no whole number of right-state particles.
/// What a shock's numerical dissipation and limiters exist to remove: each velocity field's
/// overshoot above the exact profile's maximum and its total variation beyond the exact one's,
/// along the compared coordinate, in units of that maximum ("shock_overshoot",
/// "shock_tv_excess", one entry per field). A monotone profile has neither.
std::map<std::string, std::vector<double>> velocity_oscillations(
    const Comparisons& compared, const std::vector<std::string>& fields);

std::vector<double> shock_tube_positions(int n, double rhoL, double rhoR, double shift);
/// The tube's gas at rest in st (box, positions, mass, h and u of each state), from --n,
/// --rhoL, --rhoR, --PL, --PR and --gamma.
void shock_tube_gas(const ParamValues& v, const solver::Physics& phys, InitialState& st);
/// --tmax of a tube: at most 0.28 (for gamma 1.4), before the periodic image's waves reach
/// |x| < 0.5.
void check_shock_tube_tmax(double tmax, double gamma);
/// A tube's physics and end time, as sod and dustyshock share them: 1D, the numerics, the
/// adiabatic gas of --gamma with --alphau's conductivity, and --tmax checked (the tube's
/// tmax).
double shock_tube_physics(const ParamValues& v, solver::Physics& phys);
/// The smallest mixture stopping time (eq. 7) over dust phases of densities rho_d and drags K.
double min_stopping_time(double rho_g, const std::vector<double>& rho_d,
                         const std::vector<double>& K);
/// The number of dust phases (or species): --species when given (> 0), each per-phase list then
/// of that length or one value; else the length of the longest per-phase list.
std::size_t phase_count(const ParamValues& v, const std::vector<std::string>& lists);
/// Numbers as a comma list at full precision (a per-species parameter's text).
std::string join_numbers(const std::vector<double>& values);
/// The two-fluid model of a scene: constant-K drag per phase, --drag and (where the scene has
/// it) --reconstruct.
solver::TwoFluid two_fluid_model(const ParamValues& v, std::vector<double> K);
/// The drag law the scene was given: constant tau_j with --tau, constant t_s with --ts, else
/// constant K_j (K: the coefficients of the exact solution, from the background densities).
solver::StoppingLaw given_drag_law(const ParamValues& v, const std::vector<double>& K);
/// The same with any stopping-time law per phase.
solver::TwoFluid two_fluid_model(const ParamValues& v, solver::StoppingLaw law);
/// Refuses an explicit-drag run whose drag-limited steps (dt <= cdrag t_s_min) would exceed a
/// million before tmax, with a message naming --drag.
void refuse_endless_explicit_drag(const solver::Physics& phys, double ts_min, double tmax);
/// The mixture stopping time of eq. 7 for gas density rho_g, dust density rho_d and drag K.
inline double mixture_stopping_time(double rho_g, double rho_d, double K) {
  return rho_g * rho_d / (K * (rho_g + rho_d));
}

SceneSetup soundwave(const ParamValues& v);
std::vector<ParamSpec> soundwave_params();
SceneSetup sod(const ParamValues& v);
std::vector<ParamSpec> sod_params();
SceneSetup settling_gas(const ParamValues& v);
std::vector<ParamSpec> settling_gas_params();
SceneSetup diffusion(const ParamValues& v);
SceneSetup dustybox(const ParamValues& v);
std::vector<ParamSpec> dustybox_params();
SceneSetup dustywave(const ParamValues& v);
std::vector<ParamSpec> dustywave_params();
SceneSetup dustyshock(const ParamValues& v);
std::vector<ParamSpec> dustyshock_params();
SceneSetup dustyshock_steady(const ParamValues& v);
std::vector<ParamSpec> dustyshock_steady_params();
std::vector<ParamSpec> diffusion_params();
SceneSetup settling(const ParamValues& v);
std::vector<ParamSpec> settling_params();

}  // namespace multigrain::scenes::detail
