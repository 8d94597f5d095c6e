// Disc column of the settling test and the single-grain settling-front ODE (see settling.hpp).
// References: Price & Laibe 2015, MNRAS 451, 813, §4.5 (terminal-velocity settling
// dz/dt = -t_s Omega^2 z); Hutchison, Price & Laibe 2018, MNRAS 476, 2186, §4.2 (disc parameters);
// Mathis, Rumpl & Nordsieck 1977, ApJ 217, 425 (MRN size distribution).
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_expint.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "gsl_errors.hpp"
#include "multigrain/analytic/settling.hpp"
#include "multigrain/common/mutants.hpp"
#include "multigrain/common/params.hpp"
#include "problems.hpp"
#include "settling_params.hpp"

namespace multigrain::analytic {

std::vector<double> log_spaced_sizes(double smin, double smax, std::size_t n) {
  if (!(smin > 0) || !(smax >= smin) || n < 1)
    throw ParameterError(
        fmt::format("grain sizes: need 0 < --smin <= --smax and --species >= 1 (got {}, {}, {})",
                    smin, smax, n));
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i)
    s[i] = n == 1
               ? smin
               : smin * std::pow(smax / smin, static_cast<double>(i) / static_cast<double>(n - 1));
  return s;
}

std::vector<double> mrn_dust_to_gas(const std::vector<double>& sizes, double dtg_total) {
  double sum = 0;
  for (double s : sizes) sum += std::sqrt(s);
  std::vector<double> dtg(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) dtg[i] = dtg_total * std::sqrt(sizes[i]) / sum;
  return dtg;
}

void SettlingDisc::validate() const {
  auto positive_finite = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive_finite(mstar)) throw ParameterError("parameter --mstar must be in (0, inf)");
  if (!positive_finite(radius_au)) throw ParameterError("parameter --R must be in (0, inf)");
  if (!(h_over_r > 0 && h_over_r < 1)) throw ParameterError("parameter --HR must be in (0, 1)");
  if (!positive_finite(rho_g0)) throw ParameterError("parameter --rhog0 must be in (0, inf)");
  if (!positive_finite(rho_grain)) throw ParameterError("parameter --rhograin must be in (0, inf)");
  if (!(zmax > 0 && zmax <= 6)) throw ParameterError("parameter --zmax must be in (0, 6]");
  if (sizes_cm.empty()) throw ParameterError("parameter --sizes: need at least one grain size");
  for (double s : sizes_cm)
    if (!positive_finite(s)) throw ParameterError("parameter --sizes must be in (0, inf)");
  if (dtg.size() != sizes_cm.size())
    throw ParameterError(fmt::format(
        "parameter --dtg: {} values for {} species (give one total, or one per species)",
        dtg.size(), sizes_cm.size()));
  for (double d : dtg)
    if (!positive_finite(d)) throw ParameterError("parameter --dtg must be in (0, 100]");
  if (!tau_const.empty()) {
    if (tau_const.size() != sizes_cm.size())
      throw ParameterError("tau_const: need one constant stopping time per species");
    for (double t : tau_const)
      if (!positive_finite(t)) throw ParameterError("tau_const must be in (0, inf)");
  }
}

double SettlingDisc::radius() const {
  return radius_au * settling_units::kAu;
}

double SettlingDisc::omega() const {
  const double r = radius();
  return std::sqrt(settling_units::kGMsun * mstar / (r * r * r));
}

double SettlingDisc::orbit_time() const {
  return 2 * std::numbers::pi / omega();
}

double SettlingDisc::scale_height() const {
  return h_over_r * radius();
}

double SettlingDisc::sound_speed() const {
  return scale_height() * omega();
}

double SettlingDisc::thermal_speed() const {
  // v_th = sqrt(8/(pi gamma)) cs with gamma = 1 for the isothermal gas (physics.md §4).
  return std::sqrt(8.0 / std::numbers::pi) * sound_speed();
}

double SettlingDisc::rho_gas(double z) const {
  const double u = z / scale_height();
  return rho_g0 * std::exp(-0.5 * u * u);  // Hutchison et al. 2018, eq. (43)
}

double SettlingDisc::initial_fraction(std::size_t j) const {
  double total = 0;
  for (double v : dtg) total += v;
  return dtg[j] / (1 + total);
}

double SettlingDisc::stopping_time(std::size_t j, double rho) const {
#if defined(MULTIGRAIN_MUTANTS)
  // The reference-settling mutant (common/mutants.hpp): every stopping time 5 % long.
  const double wrong = mutants::factor("reference-settling", 1.05);
#else
  constexpr double wrong = 1.0;
#endif
  if (!tau_const.empty()) return wrong * tau_const[j];
  // Epstein drag: tau_j = rho_grain s_j / (rho v_th) (physics.md §4, "Stopping-time conventions").
  return wrong * rho_grain * sizes_cm[j] / (rho * thermal_speed());
}

SettlingFront::SettlingFront(SettlingDisc disc) : disc_(std::move(disc)) {
  disc_.validate();
}

namespace {

/// E1(w) for w > 0, 0 where it underflows (w > ~700: a grain so high that it falls at once).
double exponential_integral_e1(double w) {
  if (w > 750.0) return 0.0;  // e^{-w}/w below the smallest double (and w may be infinite)
  gsl_sf_result r;
  const int status = gsl_sf_expint_E1_e(w, &r);
  if (status == GSL_EUNDRFLW) return 0.0;
  if (status != GSL_SUCCESS)
    throw std::runtime_error(
        fmt::format("settling front: E1({}) failed: {}", w, detail::gsl_last_error()));
  return r.val;
}

}  // namespace

double SettlingFront::height(std::size_t j, double z0, double t) const {
  if (j >= disc_.species()) throw std::out_of_range("SettlingFront::height: species index");
  if (!(t >= 0)) throw ParameterError(fmt::format("parameter --t: {} must be >= 0", t));
  if (!std::isfinite(z0))
    throw ParameterError(
        fmt::format("parameter --x: a starting height of {} cm is not finite", z0));
  if (z0 == 0 || t == 0) return z0;
  detail::gsl_errors_as_status();
  const double omega2 = disc_.omega() * disc_.omega(), H = disc_.scale_height();
  // tau_j = tau0 exp(z^2/2H^2) (Epstein, tau ~ 1/rho_g), or a constant tau_j: with w = z^2/2H^2,
  // dz/dt = -tau Omega^2 z integrates to E1(w(t)) = E1(w0) + 2 tau0 Omega^2 t, and to
  // z = z0 exp(-tau Omega^2 t) when tau is constant. Closed forms hold at every t: the ODE they
  // replace had run out of steps at t = 1e300 or a size of 1e300 um.
  const double tau0 = disc_.stopping_time(j, disc_.rho_g0);
  if (!disc_.tau_const.empty()) return z0 * std::exp(-tau0 * omega2 * t);
  const double w0 = 0.5 * (z0 / H) * (z0 / H);
  // Near the midplane tau = tau0 (1 + w): below w0 = 1e-17 the correction is below round-off.
  if (w0 < 1e-17) return z0 * std::exp(-tau0 * omega2 * t);
  const double target = exponential_integral_e1(w0) + 2.0 * tau0 * omega2 * t;
  if (!std::isfinite(target)) return std::copysign(0.0, z0);
  // Solve E1(e^l) = target for l = ln w, decreasing in l: bracketed by ln w0 (E1 <= target)
  // and -gamma - target - 1 (E1(w) ~ -gamma - ln w for small w, so E1 >= target there).
  constexpr double kEulerGamma = 0.57721566490153286;
  // ln w0 from z0 itself: w0 overflows for a start above ~1e154 H, its logarithm does not.
  double hi = 2.0 * std::log(std::abs(z0) / H) - std::log(2.0),
         lo = std::min(hi, -kEulerGamma - target - 1.0);
  if (lo < -1500.0) return std::copysign(0.0, z0);  // z ~ e^{-750} H: below the smallest double
  double l = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    // Below w = e^{-40} the series E1 = -gamma - ln w + w - ... is exact to round-off (and
    // takes l itself: e^l underflows to 0 below -745, where E1(0) is GSL's domain error).
    const double w = std::exp(l);
    const double e1 = l < -40.0 ? -kEulerGamma - l + w : exponential_integral_e1(w);
    const double excess = e1 - target;
    (excess > 0 ? lo : hi) = l;
    // Newton in l (dE1/dl = -e^{-w}), kept inside the bracket; else bisection.
    const double newton = l + excess / std::exp(-w);
    const double next = newton > lo && newton < hi ? newton : 0.5 * (lo + hi);
    if (std::abs(next - l) <= 1e-15 * std::max(1.0, std::abs(l))) {
      l = next;
      break;
    }
    l = next;
  }
  return std::copysign(H * std::sqrt(2.0) * std::exp(0.5 * l), z0);
}

double SettlingFront::front_height(std::size_t j, double t) const {
  return height(j, disc_.top(), t);
}

Table SettlingFront::evaluate(double t_orbits, const std::vector<double>& x_au) const {
  const double t = t_orbits * disc_.orbit_time();
  const std::size_t m = x_au.size(), n = disc_.species();
  Table table;
  table.add("x", m) = x_au;
  for (std::size_t j = 0; j < n; ++j) {
    auto& z = table.add(species_column("z", j, n), m);
    for (std::size_t i = 0; i < m; ++i)
      z[i] = height(j, x_au[i] * settling_units::kAu, t) / settling_units::kAu;
  }
  return table;
}

std::vector<ParamSpec> settling_disc_param_specs() {
  return {
      positive("mstar", "1", "Msun", "stellar mass"),
      positive("R", "50", "au", "cylindrical radius of the column (sets Omega and t_orb)"),
      number("HR", "0.05", "", "aspect ratio H/R (H = cs/Omega)", 0, 1, true, true),
      positive("rhog0", "6e-13", "g/cm^3", "midplane gas density"),
      positive("rhograin", "3", "g/cm^3", "grain material density"),
      number("zmax", "3", "H", "top of the column, in gas scale heights", 0, 6, true, false),
      positive("smin", "0.1", "um", "smallest grain radius (sizes log-spaced to --smax)"),
      positive("smax", "1000", "um", "largest grain radius"),
      integer("species", "10", "number of grain sizes between --smin and --smax", 1, 100),
      list(positive("sizes", "", "um",
                    "grain radius per species (instead of --smin/--smax/--species)")),
      list(number("dtg", "0.01", "",
                  "initial dust-to-gas ratio: one total value split by MRN (mass per species "
                  "proportional to s^0.5), or one value per species",
                  0, 100, true, false)),
  };
}

SettlingDisc settling_disc_from(const ParamValues& values) {
  SettlingDisc d;
  d.mstar = values.number("mstar");
  d.radius_au = values.number("R");
  d.h_over_r = values.number("HR");
  d.rho_g0 = values.number("rhog0");
  d.rho_grain = values.number("rhograin");
  d.zmax = values.number("zmax");
  if (values.was_given("sizes")) {
    for (const char* p : {"smin", "smax", "species"})
      if (values.was_given(p))
        throw ParameterError(
            fmt::format("give either --sizes or --smin/--smax/--species, not both (--{})", p));
    d.sizes_cm = values.list("sizes");
    for (double& s : d.sizes_cm) s *= settling_units::kMicron;
  } else {
    const double smin = values.number("smin"), smax = values.number("smax");
    if (smax < smin)
      throw ParameterError(fmt::format(
          "parameter --smax: {} must be >= --smin ({}) (allowed: [smin, inf))", smax, smin));
    d.sizes_cm = log_spaced_sizes(smin * settling_units::kMicron, smax * settling_units::kMicron,
                                  static_cast<std::size_t>(values.integer("species")));
  }
  const auto& dtg = values.list("dtg");
  if (dtg.size() == 1) {
    d.dtg = mrn_dust_to_gas(d.sizes_cm, dtg.front());
  } else if (dtg.size() == d.sizes_cm.size()) {
    d.dtg = dtg;
  } else {
    throw ParameterError(fmt::format(
        "parameter --dtg has {} values, expected 1 (total, split by MRN) or {} (one per species)",
        dtg.size(), d.sizes_cm.size()));
  }
  d.validate();
  return d;
}

ProblemInfo settling_front_problem() {
  ProblemInfo p;
  p.name = "settling-front";
  p.summary =
      "dust settling, single-grain terminal-velocity ODE per species (x = starting height z0 in "
      "au, t in orbits at R; columns: height at t in au)";
  p.params = settling_disc_param_specs();
  p.default_t = "15";
  p.default_x = "0:7.5:6";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    return SettlingFront(settling_disc_from(v)).evaluate(t, x);
  };
  return p;
}

}  // namespace multigrain::analytic
