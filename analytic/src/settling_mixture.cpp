// The 1D multi-species TVA settling PDE in the mixture's hydrostatic balance, in gas-mass
// coordinates (see settling.hpp, SettlingMixtureColumn).
// References: Hutchison, Price & Laibe 2018, MNRAS 476, 2186, eqs. (28) and (33) (with the
// t~_s,j = tau_j - sum_k eps_k tau_k form of physics.md §4) and §4.2; Price & Laibe 2015, MNRAS
// 451, 813, §4.5; van Leer 1974, JCP 14, 361 (limiter); GSL odeiv2 (rkf45, scaled control).
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "column_profile.hpp"
#include "multigrain/analytic/settling.hpp"
#include "multigrain/common/params.hpp"
#include "problems.hpp"
#include "settling_numerics.hpp"
#include "settling_params.hpp"

namespace multigrain::analytic {
namespace {

using detail::integrate_capped;
using detail::kDryFraction;
using detail::limited_slopes;

// 8-point Gauss-Legendre rule on [0, 1] (nodes and weights from the Legendre polynomial P_8).
constexpr std::array<double, 8> kNodes = {
    0.019855071751231856, 0.10166676129318664, 0.2372337950418355, 0.4082826787521751,
    0.5917173212478249,   0.7627662049581645,  0.8983332387068134, 0.9801449282487681};
constexpr std::array<double, 8> kWeights = {
    0.05061426814518813, 0.11119051722668724, 0.15685332293894363, 0.18134189168918100,
    0.18134189168918100, 0.15685332293894363, 0.11119051722668724, 0.05061426814518813};

/// J(a, b) = integral from a to b of exp(r2 (b^2 - z^2)) dz, the gas mass per unit pressure at
/// b of a cell on [a, b] whose pressure falls as exp(-r2 z^2). Gauss-Legendre on pieces across
/// which the exponent changes by at most one (an integrand that is then a gentle exponential:
/// 8 points integrate it to round-off).
double cell_integral(double a, double b, double r2) {
  const double span = r2 * (a < 0 ? b * b : b * b - a * a);
  const double width0 = b - a;
  if (span < 0.1) {
    // A thin cell (the usual case, span ~0.02): 4 points, error ~span^8/8! ~ 1e-13 at most.
    constexpr std::array<double, 2> x4 = {0.06943184420297371, 0.33000947820757187};
    constexpr std::array<double, 2> w4 = {0.17392742256872692, 0.32607257743127307};
    double sum = 0;
    for (std::size_t q = 0; q < 2; ++q)
      for (const double z : {a + width0 * x4[q], b - width0 * x4[q]})
        sum += w4[q] * std::exp(r2 * (b - z) * (b + z));
    return sum * width0;
  }
  const int pieces = 1 + static_cast<int>(std::min(span, 1e4));
  const double width = width0 / pieces;
  double sum = 0;
  for (int p = 0; p < pieces; ++p) {
    const double lo = a + width * p;
    for (std::size_t q = 0; q < kNodes.size(); ++q) {
      const double z = lo + width * kNodes[q];
      sum += kWeights[q] * std::exp(r2 * (b - z) * (b + z));
    }
  }
  return sum * width;
}

/// The isothermal gas tail above height z (code units) per unit pressure at z:
/// I(z) = integral from z to infinity of exp((z^2 - s^2)/2) ds = sqrt(pi/2) e^{z^2/2} erfc(z/√2).
double tail_integral(double z) {
  return std::sqrt(0.5 * std::numbers::pi) * std::exp(0.5 * z * z) *
         std::erfc(z / std::numbers::sqrt2);
}

int mixture_rhs(double /*t*/, const double y[], double dydt[], void* params) {
  try {
    static_cast<SettlingMixtureColumn*>(params)->rhs(y, dydt);
  } catch (const std::runtime_error&) {
    return GSL_EBADFUNC;  // the heights of a trial state could not be found: GSL shrinks the step
  }
  return GSL_SUCCESS;
}

}  // namespace

SettlingMixtureColumn::SettlingMixtureColumn(SettlingColumnSetup setup) : setup_(std::move(setup)) {
  setup_.validate();
  const SettlingDisc& d = setup_.disc;
  const std::size_t nz = setup_.nz;
  n_ = d.species();
  H_ = d.scale_height();
  omega_ = d.omega();
  // Gas masses of the cells: the gas Gaussian between equal heights on [0, zmax] (code units).
  dmu_c_.resize(nz);
  const double root_half_pi = std::sqrt(0.5 * std::numbers::pi);
  auto mass_below = [&](double z) { return root_half_pi * std::erf(z / std::numbers::sqrt2); };
  for (std::size_t i = 0; i < nz; ++i) {
    const double za = d.zmax * double(i) / double(nz), zb = d.zmax * double(i + 1) / double(nz);
    dmu_c_[i] = mass_below(zb) - mass_below(za);
  }
  mtail_c_ = root_half_pi * std::erfc(d.zmax / std::numbers::sqrt2);
  y_.resize(n_ * nz);
  threshold_.resize(n_);
  for (std::size_t j = 0; j < n_; ++j) {
    std::fill_n(y_.begin() + std::ptrdiff_t(j * nz), nz, d.dtg[j]);
    threshold_[j] = kDryFraction * d.dtg[j];
  }
  zf_c_.assign(nz + 1, 0.0);
  pf_c_.assign(nz + 1, 0.0);
  k_c_.assign(nz, 1.0);
  rec_.resize(nz);
  g_.resize(nz + 1);
  face_.resize(n_ * (nz + 1));
  sigma_face_.resize(nz + 1);
  // A uniform mixture is a Gaussian of scale height H/sqrt(1 + dtg) below its top.
  double dtg_total = 0;
  for (double v : d.dtg) dtg_total += v;
  ztop_guess_ = d.zmax / std::sqrt(1 + dtg_total);
  hydrostatic(y_.data());
  mtail_ = mtail_c_ * d.rho_g0 * H_;
  dmu_.resize(nz);
  for (std::size_t i = 0; i < nz; ++i) dmu_[i] = dmu_c_[i] * d.rho_g0 * H_;
  publish_faces();
}

void SettlingMixtureColumn::hydrostatic(const double* y) {
  const std::size_t nz = setup_.nz;
  for (std::size_t i = 0; i < nz; ++i) {
    double sigma = 0;
    for (std::size_t j = 0; j < n_; ++j) sigma += y[j * nz + i];
    k_c_[i] = 1 + sigma;
  }
  // One sweep down from a trial top height Z: the bottom face's height and its derivative with
  // respect to Z (implicit differentiation of each cell's mass condition), or nothing if the
  // cells ran below the midplane before the last one (Z too low).
  struct Bottom {
    double z, dz;
    bool reached;
  };
  auto sweep = [&](double Z) -> Bottom {
    const double tail = tail_integral(Z);
    double b = Z, P = mtail_c_ / tail;
    double db = 1, dP = -P * (Z * tail - 1) / tail;  // I'(z) = z I(z) - 1
    zf_c_[nz] = b;
    pf_c_[nz] = P;
    for (std::size_t i = nz; i-- > 0;) {
      const double r2 = 0.5 * k_c_[i], target = dmu_c_[i] / P;
      // P J(a, b) = dmu: J falls and is convex in a (for a >= 0), so Newton from the
      // left-hand guess a = b - dmu/P (J >= b - a) rises monotonically to the root.
      double a = b - target;
      if (a < 0 && i > 0) return {a, 0.0, false};
      for (int it = 0;; ++it) {
        const double step = (cell_integral(a, b, r2) - target) / std::exp(r2 * (b - a) * (b + a));
        a += step;
        if (std::abs(step) <= 1e-15 * std::max(1.0, std::abs(b))) break;
        if (it == 100 || !std::isfinite(a)) return {-b, 0.0, false};
      }
      if (a < 0 && i > 0) return {a, 0.0, false};
      const double E = std::exp(r2 * (b - a) * (b + a));
      const double Jb = 1 + 2 * r2 * b * target;
      const double da = (Jb * db + target / P * dP) / E;
      const double P_low = P * E;
      dP = E * dP + P_low * 2 * r2 * (b * db - a * da);
      P = P_low;
      b = a;
      db = da;
      zf_c_[i] = a;
      pf_c_[i] = P;
    }
    return {b, db, true};
  };
  // Newton on Z inside a bracket that every evaluation narrows (z_0 rises with Z: a higher top
  // needs a higher pressure there to hold the same tail, and the cells below it are shorter),
  // bisecting when a step would leave it.
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  double Z = ztop_guess_;
  // Converged at 1e-14 H, or where round-off in the sweep (~1e-16 per cell) stalls Newton
  // above that: three more tries once within 1e-11 H.
  for (int it = 0, close = 0;; ++it) {
    const Bottom r = sweep(Z);
    if (r.reached && std::abs(r.z) <= 1e-11 * Z) ++close;
    if (r.reached && (std::abs(r.z) <= 1e-14 * Z || close > 3)) break;
    if (it == 200 || !std::isfinite(Z))
      throw std::runtime_error(
          fmt::format("settling mixture column: the dust top's height did not converge ({})", r.z));
    (r.z < 0 ? lo : hi) = Z;
    // No NaN for "no Newton step": an ordered comparison with one raises FE_INVALID (the
    // debug build's floating-point traps stopped here when a sweep missed the midplane).
    const bool newton = r.reached && r.dz > 0;
    double next = newton ? Z - r.z / r.dz : 0.0;
    if (!newton || !(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2 * Z;
    Z = next;
  }
  zf_c_[0] = 0.0;
  ztop_guess_ = Z;
}

double SettlingMixtureColumn::step_cap(const double* y) {
  hydrostatic(y);
  const std::size_t nz = setup_.nz;
  const SettlingDisc& d = setup_.disc;
  double rate = 0;  // max over wet upwind cells of (dmu/dt of the dust) / (cell's gas mass)
  for (std::size_t f = 1; f < nz; ++f) {
    const double rho = k_c_[f] * pf_c_[f] * d.rho_g0;
    for (std::size_t j = 0; j < n_; ++j)
      if (y[j * nz + f] > threshold_[j])
        rate = std::max(rate, pf_c_[f] * d.stopping_time(j, rho) * omega_ * zf_c_[f] / dmu_c_[f]);
  }
  return rate > 0 ? setup_.cfl / rate / omega_ : std::numeric_limits<double>::infinity();
}

void SettlingMixtureColumn::rhs(const double* y, double* dydt) {
  hydrostatic(y);
  const std::size_t nz = setup_.nz;
  const SettlingDisc& d = setup_.disc;
  const SlopeLimiter lim = setup_.limiter;
  // Face values from the upwind cell above (its lower edge), every species reconstructed with
  // its own limited slope; the face's total density uses the same reconstructed values.
  std::vector<double>& face = face_;
  std::vector<double>& sigma_face = sigma_face_;
  std::fill(face.begin(), face.end(), 0.0);
  std::fill(sigma_face.begin(), sigma_face.end(), 0.0);
  for (std::size_t j = 0; j < n_; ++j) {
    const double* yj = y + j * nz;
    limited_slopes(lim, yj, nz, rec_.data());
    for (std::size_t f = 1; f < nz; ++f) {
      const double v = yj[f] > threshold_[j] ? yj[f] - 0.5 * rec_[f] : 0.0;
      face[j * (nz + 1) + f] = v;
      sigma_face[f] += v;
    }
  }
  for (std::size_t j = 0; j < n_; ++j) {
    // G_j = sigma_j rho_g tau_j Omega^2 z, the downward dust mass flux through face f (code
    // units: rho_g = P, Omega = 1).
    g_[0] = g_[nz] = 0.0;
    for (std::size_t f = 1; f < nz; ++f) {
      const double rho = (1 + sigma_face[f]) * pf_c_[f] * d.rho_g0;
      g_[f] = face[j * (nz + 1) + f] * pf_c_[f] * d.stopping_time(j, rho) * omega_ * zf_c_[f];
    }
    double* dj = dydt + j * nz;
    for (std::size_t i = 0; i < nz; ++i) dj[i] = (g_[i + 1] - g_[i]) / dmu_c_[i] * omega_;
  }
}

void SettlingMixtureColumn::advance(double t) {
  if (!(t >= t_))
    throw ParameterError(fmt::format("parameter --t: cannot integrate back from {} to {}", t_, t));
  if (t == t_) return;
  const std::size_t dim = y_.size(), nz = setup_.nz;
  std::vector<double> scale(dim);
  for (std::size_t j = 0; j < n_; ++j)
    std::fill_n(scale.begin() + std::ptrdiff_t(j * nz), nz, setup_.disc.dtg[j]);
  gsl_odeiv2_system sys{mixture_rhs, nullptr, dim, this};
  steps_ += integrate_capped(
      sys, y_, scale, setup_.atol, setup_.rtol, t_, t,
      [this](const double* y) { return step_cap(y); }, "settling mixture PDE");
  hydrostatic(y_.data());  // the last evaluation was at a trial stage's state
  publish_faces();
}

void SettlingMixtureColumn::publish_faces() {
  zf_.resize(zf_c_.size());
  pf_.resize(pf_c_.size());
  for (std::size_t f = 0; f < zf_c_.size(); ++f) {
    zf_[f] = zf_c_[f] * H_;
    pf_[f] = pf_c_[f] * setup_.disc.rho_g0;
  }
}

double SettlingMixtureColumn::eps_cell(std::size_t j, std::size_t i) const {
  return y_[j * setup_.nz + i] / k_c_[i];
}

std::size_t SettlingMixtureColumn::cell_of(double zc) const {
  const auto it = std::upper_bound(zf_c_.begin(), zf_c_.end(), zc);
  const auto f = std::size_t(it - zf_c_.begin());
  return std::min(f == 0 ? 0 : f - 1, setup_.nz - 1);
}

double SettlingMixtureColumn::eps(std::size_t j, double z) const {
  const std::size_t nz = setup_.nz;
  const double zc = std::abs(z) / H_;
  if (zc > zf_c_[nz]) return 0.0;
  auto centre = [&](std::size_t i) { return 0.5 * (zf_c_[i] + zf_c_[i + 1]); };
  if (zc <= centre(0)) return eps_cell(j, 0);
  if (zc >= centre(nz - 1)) return eps_cell(j, nz - 1);
  std::size_t i = cell_of(zc);
  if (zc < centre(i)) --i;
  const double f = (zc - centre(i)) / (centre(i + 1) - centre(i));
  return (1 - f) * eps_cell(j, i) + f * eps_cell(j, i + 1);
}

double SettlingMixtureColumn::gas_density(double z) const {
  const std::size_t nz = setup_.nz;
  const double zc = std::abs(z) / H_, top = zf_c_[nz];
  if (zc >= top) return setup_.disc.rho_g0 * pf_c_[nz] * std::exp(0.5 * (top - zc) * (top + zc));
  const std::size_t i = cell_of(zc);
  const double b = zf_c_[i + 1];
  return setup_.disc.rho_g0 * pf_c_[i + 1] * std::exp(0.5 * k_c_[i] * (b - zc) * (b + zc));
}

double SettlingMixtureColumn::mixture_density(double z) const {
  const double zc = std::abs(z) / H_;
  if (zc >= zf_c_[setup_.nz]) return gas_density(z);
  return k_c_[cell_of(zc)] * gas_density(z);
}

double SettlingMixtureColumn::mixture_mass_below(double z) const {
  const std::size_t nz = setup_.nz;
  const double zc = std::abs(z) / H_, top = zf_c_[nz];
  double m = 0;
  if (zc >= top) {
    for (std::size_t i = 0; i < nz; ++i) m += k_c_[i] * dmu_c_[i];
    // Tail gas between the top and zc: the tail's mass less what lies above zc.
    const double p = pf_c_[nz] * std::exp(0.5 * (top - zc) * (top + zc));
    m += mtail_c_ - p * tail_integral(zc);
  } else {
    const std::size_t c = cell_of(zc);
    for (std::size_t i = 0; i < c; ++i) m += k_c_[i] * dmu_c_[i];
    m += k_c_[c] * (dmu_c_[c] - pf_c_[c + 1] * cell_integral(zc, zf_c_[c + 1], 0.5 * k_c_[c]));
  }
  return m * setup_.disc.rho_g0 * H_;
}

double SettlingMixtureColumn::eps_initial(std::size_t j) const {
  return setup_.disc.initial_fraction(j);
}

double SettlingMixtureColumn::dust_mass(std::size_t j) const {
  double m = 0;
  for (std::size_t i = 0; i < setup_.nz; ++i) m += y_[j * setup_.nz + i] * dmu_c_[i];
  return m * setup_.disc.rho_g0 * H_;
}

double SettlingMixtureColumn::crossing(std::size_t j, double level) const {
  const auto centre = [&](std::size_t i) { return 0.5 * (zf_c_[i] + zf_c_[i + 1]); };
  return detail::downward_crossing(
      setup_.nz, level, zf_c_[setup_.nz] * H_, [&](std::size_t i) { return eps_cell(j, i); },
      centre, [&](std::size_t i) { return centre(i + 1) - centre(i); }, H_);
}

double SettlingMixtureColumn::front(std::size_t j, double guess, double behind) const {
  double z = guess;
  for (int it = 0; it < 50; ++it) {
    const double next = crossing(j, 0.5 * eps(j, std::max(z - behind, 0.0)));
    if (std::abs(next - z) <= 1e-12 * H_) return next;
    z = next;
  }
  return z;
}

Table SettlingMixtureColumn::evaluate(double t_orbits, const std::vector<double>& x_au) {
  advance(t_orbits * setup_.disc.orbit_time());
  return detail::eps_table(*this, x_au);
}

}  // namespace multigrain::analytic
