// Dust settling in a vertical column of a protoplanetary disc: the settling-front ODE of single
// grains and the 1D multi-species terminal-velocity (TVA) PDE with backreaction.
// References: Price & Laibe 2015, MNRAS 451, 813 (settling test, §4.5); Hutchison, Price & Laibe
// 2018, MNRAS 476, 2186 (MULTIGRAIN, eqs. 28 and 33, settling test §4.2); physics.md §4 and §6.
//
// Disc column (cgs throughout): vertical gravity g = -Omega^2 z with Omega = sqrt(G M / R^3),
// isothermal gas in hydrostatic equilibrium rho_g(z) = rho_g0 exp(-z^2 / (2 H^2)), H = cs/Omega,
// P = cs^2 rho_g. Epstein drag on spheres of radius s_j and material density rho_grain:
//   tau_j = rho_grain s_j / (rho v_th),  v_th = sqrt(8/(pi gamma)) cs, gamma = 1 (isothermal)
// (physics.md §4 "Stopping-time conventions"; tau_j is the per-species stopping time of a grain).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "multigrain/common/params.hpp"
#include "multigrain/common/table.hpp"

namespace multigrain::analytic {

namespace settling_units {
inline constexpr double kGMsun = 1.3271244e26;  // cm^3 s^-2 (IAU 2015 nominal GM_sun)
inline constexpr double kAu = 1.495978707e13;   // cm (IAU 2012)
inline constexpr double kMicron = 1e-4;         // cm
}  // namespace settling_units

/// Grain radii s_j (same unit as smin, smax), n values log-spaced from smin to smax (both
/// included; n = 1 gives smin).
std::vector<double> log_spaced_sizes(double smin, double smax, std::size_t n);

/// Splits a total dust-to-gas ratio between species by the MRN distribution (Mathis, Rumpl &
/// Nordsieck 1977): number density dn/ds ∝ s^-3.5, so the mass per logarithmic size interval is
/// ∝ s^4 dn/ds ∝ s^0.5, and species j (a bin of equal width in ln s centred on s_j) gets
/// dtg_j = dtg_total s_j^0.5 / sum_k s_k^0.5. For log-spaced sizes this equals the exact integral
/// of s^3 dn/ds over the bin. Sizes need not be log-spaced (then it is the bin-centre rule).
std::vector<double> mrn_dust_to_gas(const std::vector<double>& sizes, double dtg_total);

/// The disc column and its dust species. Defaults: Hutchison, Price & Laibe (2018) §4.2.
struct SettlingDisc {
  double mstar = 1.0;       // stellar mass, in solar masses
  double radius_au = 50.0;  // cylindrical radius R of the column, au
  double h_over_r = 0.05;   // aspect ratio H/R
  double rho_g0 = 6e-13;    // midplane gas density, g cm^-3
  double rho_grain = 3.0;   // grain material density, g cm^-3 (stated: 3, silicate-like)
  double zmax = 3.0;        // top of the column, in units of H
  std::vector<double> sizes_cm = log_spaced_sizes(1e-5, 0.1, 10);  // grain radii s_j, cm
  // Initial rho_dj / rho_g per species (uniform in z): total 0.01 split by MRN.
  std::vector<double> dtg = mrn_dust_to_gas(log_spaced_sizes(1e-5, 0.1, 10), 0.01);
  /// If non-empty: constant stopping times tau_j (s), one per species, replacing Epstein drag
  /// (for tests against z = z0 exp(-tau Omega^2 t)). Not exposed on the command line.
  std::vector<double> tau_const;
  void validate() const;  // throws ParameterError naming the parameter

  [[nodiscard]] std::size_t species() const { return sizes_cm.size(); }
  [[nodiscard]] double radius() const;         // R, cm
  [[nodiscard]] double omega() const;          // Keplerian Omega at R, s^-1
  [[nodiscard]] double orbit_time() const;     // 2 pi / Omega, s
  [[nodiscard]] double scale_height() const;   // H = (H/R) R, cm
  [[nodiscard]] double sound_speed() const;    // cs = H Omega, cm/s
  [[nodiscard]] double thermal_speed() const;  // v_th = sqrt(8/pi) cs (gamma = 1), cm/s
  [[nodiscard]] double top() const { return zmax * scale_height(); }  // cm
  [[nodiscard]] double rho_gas(double z) const;  // hydrostatic rho_g(z), g cm^-3
  /// Stopping time tau_j (s) of species j in a medium of density rho (Epstein, or tau_const).
  [[nodiscard]] double stopping_time(std::size_t j, double rho) const;
  /// Species j's initial dust fraction eps_j = dtg_j / (1 + sum_k dtg_k).
  [[nodiscard]] double initial_fraction(std::size_t j) const;
};

/// (1) Settling of single grains in the test-particle limit: each grain moves at its terminal
/// velocity dz/dt = -tau_j(z) Omega^2 z (Price & Laibe 2015, §4.5; physics.md §6 (a)), with
/// tau_j evaluated with the GAS density rho_g(z) only (no backreaction, dust mass neglected).
/// With w = z^2/2H^2 the Epstein tau_j = tau0 e^w integrates in closed form, E1(w(t)) = E1(w0)
/// + 2 tau0 Omega^2 t (GSL's E1, inverted by safeguarded Newton in ln w), and a constant tau_j to
/// z0 exp(-tau Omega^2 t): exact at every t. The motion is symmetric about the midplane.
class SettlingFront {
 public:
  explicit SettlingFront(SettlingDisc disc);
  /// Height (cm) at time t (s) of a grain of species j that started at z0 (cm).
  [[nodiscard]] double height(std::size_t j, double z0, double t) const;
  /// The settling front of species j: the grain that started at the top of the column, zmax H.
  [[nodiscard]] double front_height(std::size_t j, double t) const;
  /// Columns x (starting height, au), z (one species) or z1..zN (height at t, au); t in orbits
  /// at R (the command-line units).
  [[nodiscard]] Table evaluate(double t_orbits, const std::vector<double>& x_au) const;
  [[nodiscard]] const SettlingDisc& disc() const { return disc_; }

 private:
  SettlingDisc disc_;
};

enum class SlopeLimiter { kNone, kMinmod, kVanLeer, kMC };

struct SettlingColumnSetup {
  SettlingDisc disc;
  std::size_t nz = 400;  // finite-volume cells on [0, zmax H]
  SlopeLimiter limiter = SlopeLimiter::kVanLeer;
  double cfl = 0.5;  // step cap C dz / max|w|
  // GSL tolerances. At the defaults the steps are set by the CFL cap almost everywhere and the
  // time-integration error (10 species, nz = 400, 15 orbits: relative L1 ~2e-6 against
  // rtol = 1e-10) is three orders of magnitude below the spatial error.
  double rtol = 1e-6;  // relative
  double atol = 1e-8;  // absolute, in units of each species' initial
                       // midplane density
  void validate() const;
};

/// (2) The 1D multi-species TVA PDE with backreaction (Hutchison, Price & Laibe 2018, eq. 28
/// with t~_s,j = tau_j - sum_k eps_k tau_k, eq. 33 in the form of physics.md §4), gas kept
/// hydrostatic (rho_g(z) fixed, P = cs^2 rho_g(z)), in conservative form for each species:
///   d rho_dj/dt = -dF_j/dz,  F_j = eps_j t~_s,j dP/dz = rho_dj w_j,  w_j = t~_s,j (dP/dz)/rho,
/// eps_j = rho_dj/rho, rho = rho_g + sum_k rho_dk, and tau_j from Epstein with the TOTAL density
/// rho (as Phantom does). Zero flux through z = 0 (midplane symmetry) and z = zmax H (nothing
/// enters from above, nothing leaves).
///
/// Method of lines on nz equal cells: cell averages of rho_dj (the gas cell averages are exact,
/// from erf), face fluxes upwinded by the sign of w_j at the face with a slope-limited (van Leer
/// by default) reconstruction of rho_dj from the upwind cell; the face velocity uses the exact
/// dP/dz at the face and the mean of the two neighbouring cells' rho and eps_k. Time integration
/// with GSL odeiv2 rkf45 (explicit, adaptive), each step capped at cfl * dz / max|w_j| over faces
/// next to a cell that holds dust of species j (more than 1e-13 of its initial midplane density;
/// outflow from cells below that level is switched off, which keeps them non-negative and costs
/// at most that much mass-weighted error, while fluxes stay in conservation form).
class SettlingColumn {
 public:
  explicit SettlingColumn(SettlingColumnSetup setup);
  /// Integrates from the current time to t (s, t >= time()).
  void advance(double t);
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] std::size_t steps() const { return steps_; }
  [[nodiscard]] std::size_t cells() const { return setup_.nz; }
  [[nodiscard]] std::size_t species() const { return n_; }
  [[nodiscard]] double dz() const { return dz_; }
  /// Cell centres (cm).
  [[nodiscard]] const std::vector<double>& centres() const { return zc_; }
  /// Exact cell averages of the gas density (g cm^-3).
  [[nodiscard]] const std::vector<double>& rho_gas() const { return rho_g_; }
  /// Cell averages of rho_dj (g cm^-3) at the current time.
  [[nodiscard]] std::vector<double> rho_dust(std::size_t j) const;
  /// eps_j = rho_dj / rho in cell i.
  [[nodiscard]] double eps_cell(std::size_t j, std::size_t i) const;
  /// eps_j at height z (cm, |z| <= zmax H; even in z): linear between cell centres, constant
  /// in the half cells next to the midplane and the top.
  [[nodiscard]] double eps(std::size_t j, double z) const;
  /// Initial (uniform) eps_j = dtg_j / (1 + sum_k dtg_k).
  [[nodiscard]] double eps_initial(std::size_t j) const;
  /// Dust column mass of species j on [0, zmax H]: sum_i rho_dj,i dz (g cm^-2).
  [[nodiscard]] double dust_mass(std::size_t j) const;
  /// Settling front of species j: scanning down from the top, the highest height where eps_j
  /// reaches `fraction` (default one half) of its initial value, linear between cell centres;
  /// zmax H if the top cell still holds that much, 0 if no cell does. Above the front the column
  /// is (numerically) free of species j. With Epstein drag the dust just behind the front is
  /// concentrated (eps_j above its initial value), so one half is safe; with a constant stopping
  /// time the dust behind the front can be diluted in eps (it has moved into denser gas) below
  /// half its initial value: then pass half the height of the jump (as the tests do).
  [[nodiscard]] double front(std::size_t j, double fraction = 0.5) const;
  /// Columns x (height, au), eps (one species) or eps1..epsN; t in orbits at R. Advances to t.
  [[nodiscard]] Table evaluate(double t_orbits, const std::vector<double>& x_au);
  [[nodiscard]] const SettlingColumnSetup& setup() const { return setup_; }

  /// dy/dt of the method of lines (y[j*nz + i] = rho_dj,i); public for the GSL callback.
  void rhs(const double* y, double* dydt);

 private:
  /// Face velocities w_j at the interior faces for state y into w_ (species-major).
  void face_velocities(const double* y);
  [[nodiscard]] double step_cap(const double* y);

  SettlingColumnSetup setup_;
  std::size_t n_ = 0;
  double dz_ = 0, t_ = 0;
  std::size_t steps_ = 0;
  std::vector<double> zc_, rho_g_, dpdz_face_, y_, threshold_, a_;
  std::vector<double> rho_, w_, rec_;  // scratch
};

/// (3) The same TVA PDE with the column kept in the MIXTURE's hydrostatic equilibrium: the gas
/// bears the dust's weight as well as its own (dP/dz = -rho Omega^2 z, rho = rho_g + sum_k
/// rho_dk), which is the balance an SPH one-fluid mixture settles into and the one the drag
/// transmits: in the TVA the dust moves relative to the GAS at v_dj - v_g = tau_j dP/dz / rho
/// (Hutchison et al. 2018, eqs. 28 and 33: with t~_s,j = tau_j - sum_k eps_k tau_k the barycentric
/// drift and the gas's counter-drift add up to tau_j; in hydrostatic balance that is the test
/// grain's -tau_j Omega^2 z), while the column readjusts as the dust's weight moves down (the gas
/// is pushed up; the quasi-static limit: the settling time, > 10^3 / Omega here, is long against
/// the sound-crossing time H / cs = 1 / Omega). (2) keeps dP/dz = -rho_g Omega^2 z, an
/// equilibrium of the gas alone, which makes the dust drift slower by the factor rho_g / rho
/// (1 % at the default dust-to-gas ratio) and differs from a mixture column by as much.
///
/// Gas-mass (Lagrangian) coordinate mu = integral of rho_g dz from the midplane: nz cells whose
/// gas masses are those of the gas Gaussian rho_g0 exp(-z^2/2H^2) between equal heights on
/// [0, zmax H] at t = 0, with the Gaussian's mass above zmax H as a dust-free isothermal tail
/// to infinity. The state is each cell's dust-to-gas ratio sigma_j (initially dtg_j, uniform):
///   d sigma_j/dt = -dG_j/dmu,  G_j = sigma_j rho_g (v_dj - v_g) = -sigma_j rho_g tau_j(rho)
///   Omega^2 z,
/// upwinded from the cell above (the dust always moves down) with the slope-limited
/// reconstruction of (2), tau_j with the TOTAL density as in (2). The heights follow from the
/// state at every evaluation: with sigma = sum_k sigma_k uniform in a cell, dP/dz = -(1 + sigma)
/// P Omega^2 z / cs^2 there, so P is an exact Gaussian piece in each cell; the cells are stacked
/// down from the top (whose pressure is set by the tail's weight), each cell's bottom solved so
/// that it holds its gas mass (Newton), and the top's height found by Newton so that the bottom
/// cell ends at z = 0 (the derivative carried along the sweep). At t = 0 this is the mixture's
/// equilibrium with uniform dust below the dust top, a Gaussian of scale height H / sqrt(1 +
/// dtg) there: the initial state of the SPH settling scene.
class SettlingMixtureColumn {
 public:
  explicit SettlingMixtureColumn(SettlingColumnSetup setup);
  /// Integrates from the current time to t (s, t >= time()).
  void advance(double t);
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] std::size_t steps() const { return steps_; }
  [[nodiscard]] std::size_t cells() const { return setup_.nz; }
  [[nodiscard]] std::size_t species() const { return n_; }
  /// Face heights z_0 = 0 < z_1 < ... < z_nz (cm) at the current time; z_nz is the dust top.
  [[nodiscard]] const std::vector<double>& faces() const { return zf_; }
  /// Gas pressure over cs^2 (the gas density, g cm^-3) at the faces.
  [[nodiscard]] const std::vector<double>& gas_density_faces() const { return pf_; }
  /// Gas column mass of each cell (g cm^-2) and of the dust-free tail above the top face.
  [[nodiscard]] const std::vector<double>& gas_mass() const { return dmu_; }
  [[nodiscard]] double tail_gas_mass() const { return mtail_; }
  /// eps_j = sigma_j / (1 + sigma) in cell i.
  [[nodiscard]] double eps_cell(std::size_t j, std::size_t i) const;
  /// eps_j at height z (cm, even in z): linear between cell centres, constant in the half cells
  /// next to the midplane and the dust top, zero above the dust top.
  [[nodiscard]] double eps(std::size_t j, double z) const;
  /// Gas and mixture densities (g cm^-3) at height z (cm, even in z), exact within each cell;
  /// above the dust top the isothermal gas tail.
  [[nodiscard]] double gas_density(double z) const;
  [[nodiscard]] double mixture_density(double z) const;
  /// Mixture column mass (g cm^-2) between the midplane and |z|.
  [[nodiscard]] double mixture_mass_below(double z) const;
  /// Initial (uniform) eps_j = dtg_j / (1 + sum_k dtg_k).
  [[nodiscard]] double eps_initial(std::size_t j) const;
  /// Dust column mass of species j (g cm^-2): sum_i sigma_j,i dmu_i.
  [[nodiscard]] double dust_mass(std::size_t j) const;
  /// Settling front of species j at the current time: scanning down from the dust top, the
  /// highest height where eps_j reaches half the value it has `behind` (cm) below that height
  /// (found by fixed-point iteration from `guess`, cm), linear between cell centres. The
  /// dust behind an Epstein front is concentrated, so half its own height marks the jump's middle
  /// whatever the concentration.
  [[nodiscard]] double front(std::size_t j, double guess, double behind) const;
  /// eps_j, going down from the dust top, first reaching `level`: the height (cm), linear
  /// between cell centres; the dust top if the top cell holds that much, 0 if no cell does.
  [[nodiscard]] double crossing(std::size_t j, double level) const;
  /// Columns x (height, au), eps (one species) or eps1..epsN; t in orbits at R. Advances to t.
  [[nodiscard]] Table evaluate(double t_orbits, const std::vector<double>& x_au);
  [[nodiscard]] const SettlingColumnSetup& setup() const { return setup_; }

  /// dy/dt of the method of lines (y[j*nz + i] = sigma_j,i); public for the GSL callback.
  void rhs(const double* y, double* dydt);

 private:
  /// Heights and pressures of the faces for the state y (code units, into zf_c_, pf_c_).
  void hydrostatic(const double* y);
  [[nodiscard]] double step_cap(const double* y);
  [[nodiscard]] std::size_t cell_of(double z_code) const;
  /// The cgs copies of the faces' heights and gas densities, for the accessors.
  void publish_faces();

  SettlingColumnSetup setup_;
  std::size_t n_ = 0;
  double t_ = 0, H_ = 0, omega_ = 0, mtail_ = 0, mtail_c_ = 0;
  std::size_t steps_ = 0;
  // Code units inside: length H, time 1/Omega, density rho_g0 (so cs = 1 and P = rho_g).
  std::vector<double> dmu_c_, y_, threshold_, zf_c_, pf_c_, k_c_;
  std::vector<double> zf_, pf_, dmu_;  // cgs copies for the accessors
  std::vector<double> rec_, g_, face_, sigma_face_;  // scratch of rhs
  double ztop_guess_ = 0;
};

/// The disc column's command-line parameters (--mstar, --R, --HR, --rhog0, --rhograin, --zmax,
/// --smin, --smax, --species, --sizes, --dtg), shared with the SPH settling scene.
std::vector<ParamSpec> settling_disc_param_specs();
/// The disc from validated values (sizes in µm on the command line, cm in SettlingDisc).
SettlingDisc settling_disc_from(const ParamValues& values);

}  // namespace multigrain::analytic
