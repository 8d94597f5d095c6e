// The 1D multi-species TVA settling PDE with backreaction, method of lines (see settling.hpp).
// References: Hutchison, Price & Laibe 2018, MNRAS 476, 2186, eqs. (28) and (33) (with the
// t~_s,j = tau_j - sum_k eps_k tau_k form of physics.md §4) and §4.2; Price & Laibe 2015, MNRAS
// 451, 813, §4.5; van Leer 1974, JCP 14, 361 (limiter); GSL odeiv2 (rkf45, scaled control).
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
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

int column_rhs(double /*t*/, const double y[], double dydt[], void* params) {
  static_cast<SettlingColumn*>(params)->rhs(y, dydt);
  return GSL_SUCCESS;
}

}  // namespace

void SettlingColumnSetup::validate() const {
  disc.validate();
  if (nz < 4 || nz > 1000000) throw ParameterError("parameter --nz must be in [4, 1000000]");
  if (!(cfl > 0 && cfl <= 1)) throw ParameterError("parameter --cfl must be in (0, 1]");
  if (!(rtol > 0 && rtol < 1) || !(atol > 0 && atol < 1))
    throw ParameterError("settling tolerances rtol, atol must be in (0, 1)");
}

SettlingColumn::SettlingColumn(SettlingColumnSetup setup) : setup_(std::move(setup)) {
  setup_.validate();
  const SettlingDisc& d = setup_.disc;
  const std::size_t nz = setup_.nz;
  n_ = d.species();
  dz_ = d.top() / static_cast<double>(nz);
  const double H = d.scale_height(), omega2 = d.omega() * d.omega();
  zc_.resize(nz);
  rho_g_.resize(nz);
  dpdz_face_.assign(nz + 1, 0.0);
  for (std::size_t i = 0; i < nz; ++i) {
    const double za = dz_ * static_cast<double>(i), zb = dz_ * static_cast<double>(i + 1);
    zc_[i] = 0.5 * (za + zb);
    // Exact cell average of rho_g0 exp(-z^2/2H^2).
    rho_g_[i] =
        d.rho_g0 * std::sqrt(0.5 * std::numbers::pi) * H *
        (std::erf(zb / (std::numbers::sqrt2 * H)) - std::erf(za / (std::numbers::sqrt2 * H))) / dz_;
  }
  // Hydrostatic gas, P = cs^2 rho_g(z): dP/dz = -rho_g(z) Omega^2 z, exact at each face.
  for (std::size_t f = 0; f <= nz; ++f) {
    const double z = dz_ * static_cast<double>(f);
    dpdz_face_[f] = -d.rho_gas(z) * omega2 * z;
  }
  // Dust initially follows the gas: rho_dj = dtg_j rho_g (uniform eps_j).
  y_.resize(n_ * nz);
  threshold_.resize(n_);
  for (std::size_t j = 0; j < n_; ++j) {
    for (std::size_t i = 0; i < nz; ++i) y_[j * nz + i] = d.dtg[j] * rho_g_[i];
    threshold_[j] = kDryFraction * y_[j * nz];
  }
  rho_.resize(nz);
  w_.assign(n_ * (nz + 1), 0.0);
  rec_.resize(nz);
  a_.resize(n_);
}

void SettlingColumn::face_velocities(const double* y) {
  const std::size_t nz = setup_.nz;
  const SettlingDisc& d = setup_.disc;
  for (std::size_t i = 0; i < nz; ++i) {
    double r = rho_g_[i];
    for (std::size_t j = 0; j < n_; ++j) r += y[j * nz + i];
    rho_[i] = r;
  }
  // Interior faces f = 1..nz-1 between cells f-1 and f; the walls keep w = 0.
  for (std::size_t f = 1; f < nz; ++f) {
    const double rho_f = 0.5 * (rho_[f - 1] + rho_[f]);
    // Stopping times at the face: Epstein with the TOTAL density rho (as Phantom does).
    double sum = 0;  // sum_k eps_k tau_k
    for (std::size_t k = 0; k < n_; ++k) {
      a_[k] = d.stopping_time(k, rho_f);
      sum += 0.5 * (y[k * nz + f - 1] + y[k * nz + f]) / rho_f * a_[k];
    }
    const double g = dpdz_face_[f] / rho_f;
    // Hutchison et al. 2018 eq. (33): t~_s,j = tau_j - sum_k eps_k tau_k; w_j = t~_s,j dP/dz / rho.
    for (std::size_t j = 0; j < n_; ++j) w_[j * (nz + 1) + f] = (a_[j] - sum) * g;
  }
}

double SettlingColumn::step_cap(const double* y) {
  face_velocities(y);
  const std::size_t nz = setup_.nz;
  double wmax = 0;
  for (std::size_t j = 0; j < n_; ++j) {
    const double* yj = y + j * nz;
    const double* wj = w_.data() + j * (nz + 1);
    for (std::size_t f = 1; f < nz; ++f)
      if (yj[f - 1] > threshold_[j] || yj[f] > threshold_[j])
        wmax = std::max(wmax, std::abs(wj[f]));
  }
  return wmax > 0 ? setup_.cfl * dz_ / wmax : std::numeric_limits<double>::infinity();
}

void SettlingColumn::rhs(const double* y, double* dydt) {
  face_velocities(y);
  const std::size_t nz = setup_.nz;
  const SlopeLimiter lim = setup_.limiter;
  for (std::size_t j = 0; j < n_; ++j) {
    const double* yj = y + j * nz;
    const double* wj = w_.data() + j * (nz + 1);
    double* dj = dydt + j * nz;
    limited_slopes(lim, yj, nz, rec_.data());
    double flux_below = 0;  // F at face 0 (midplane wall)
    for (std::size_t i = 0; i < nz; ++i) {
      double flux_above = 0;  // F at face i+1; zero at the top wall
      if (i + 1 < nz) {
        const double w = wj[i + 1];
        if (w < 0) {  // flow downwards: upwind cell is the one above (i+1), its lower edge
          const std::size_t u = i + 1;
          if (yj[u] > threshold_[j]) flux_above = (yj[u] - 0.5 * rec_[u]) * w;
        } else if (yj[i] > threshold_[j]) {  // upwards: cell i, its upper edge
          flux_above = (yj[i] + 0.5 * rec_[i]) * w;
        }
      }
      dj[i] = -(flux_above - flux_below) / dz_;
      flux_below = flux_above;
    }
  }
}

void SettlingColumn::advance(double t) {
  if (!(t >= t_))
    throw ParameterError(fmt::format("parameter --t: cannot integrate back from {} to {}", t_, t));
  if (t == t_) return;
  const std::size_t dim = y_.size();
  std::vector<double> scale(dim);
  for (std::size_t j = 0; j < n_; ++j)
    std::fill_n(scale.begin() + static_cast<std::ptrdiff_t>(j * setup_.nz), setup_.nz,
                threshold_[j] / kDryFraction);
  gsl_odeiv2_system sys{column_rhs, nullptr, dim, this};
  steps_ += integrate_capped(
      sys, y_, scale, setup_.atol, setup_.rtol, t_, t,
      [this](const double* y) { return step_cap(y); }, "settling PDE");
}

std::vector<double> SettlingColumn::rho_dust(std::size_t j) const {
  const auto first = y_.begin() + static_cast<std::ptrdiff_t>(j * setup_.nz);
  return {first, first + static_cast<std::ptrdiff_t>(setup_.nz)};
}

double SettlingColumn::eps_cell(std::size_t j, std::size_t i) const {
  const std::size_t nz = setup_.nz;
  double rho = rho_g_[i];
  for (std::size_t k = 0; k < n_; ++k) rho += y_[k * nz + i];
  return y_[j * nz + i] / rho;
}

double SettlingColumn::eps(std::size_t j, double z) const {
  const double top = setup_.disc.top();
  z = std::abs(z);
  if (z > top * (1 + 1e-12))
    throw ParameterError(
        fmt::format("parameter --x: height {} au is outside the column [-{}, {}] au (--zmax H)",
                    z / settling_units::kAu, top / settling_units::kAu, top / settling_units::kAu));
  const std::size_t nz = setup_.nz;
  if (z <= zc_.front()) return eps_cell(j, 0);
  if (z >= zc_.back()) return eps_cell(j, nz - 1);
  const double s = z / dz_ - 0.5;
  const auto i = std::min(static_cast<std::size_t>(s), nz - 2);
  const double f = s - static_cast<double>(i);
  return (1 - f) * eps_cell(j, i) + f * eps_cell(j, i + 1);
}

double SettlingColumn::eps_initial(std::size_t j) const {
  return setup_.disc.initial_fraction(j);
}

double SettlingColumn::dust_mass(std::size_t j) const {
  double m = 0;
  for (std::size_t i = 0; i < setup_.nz; ++i) m += y_[j * setup_.nz + i];
  return m * dz_;
}

double SettlingColumn::front(std::size_t j, double fraction) const {
  return detail::downward_crossing(
      setup_.nz, fraction * eps_initial(j), setup_.disc.top(),
      [&](std::size_t i) { return eps_cell(j, i); }, [&](std::size_t i) { return zc_[i]; },
      [&](std::size_t) { return dz_; }, 1.0);
}

Table SettlingColumn::evaluate(double t_orbits, const std::vector<double>& x_au) {
  advance(t_orbits * setup_.disc.orbit_time());
  return detail::eps_table(*this, x_au);
}

ProblemInfo settling_problem() {
  ProblemInfo p;
  p.name = "settling";
  p.summary =
      "dust settling, 1D multi-species TVA PDE with backreaction, the column hydrostatic (x = "
      "height z in au, t in orbits at R; columns eps_j)";
  p.params = settling_disc_param_specs();
  p.params.push_back(integer("nz", "400", "finite-volume cells on [0, zmax H]", 4, 1000000));
  p.params.push_back(number("cfl", "0.5", "", "time step cap C dz / max|w|", 0, 1, true, false));
  p.params.push_back(choice("limiter", "vanleer", {"vanleer", "mc", "minmod", "none"},
                            "slope limiter of the upwind reconstruction (none: first order)"));
  p.params.push_back(choice("hydrostatic", "mixture", {"mixture", "gas"},
                            "the column's balance: mixture (the gas bears the dust's weight too, "
                            "dP/dz = -rho Omega^2 z, in gas-mass coordinates; the SPH scene's "
                            "reference) or gas (rho_g(z) fixed, dP/dz = -rho_g Omega^2 z)"));
  p.default_t = "15";
  p.default_x = "0:7.5:16";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    // Past 1e9 orbits GSL's integration broke down ("problem with user-supplied function" at
    // t = 1e300); by then every grain the paper's column holds has settled (the slowest, 0.1
    // um, falls by e in ~1.6e6 orbits). Refused with the range, not returned as a failure.
    constexpr double kMaxOrbits = 1e9;
    if (t > kMaxOrbits)
      throw ParameterError(
          fmt::format("parameter --t: {} orbits; the column's PDE is integrated up to {:g} orbits",
                      t, kMaxOrbits));
    SettlingColumnSetup s;
    s.disc = settling_disc_from(v);
    s.nz = static_cast<std::size_t>(v.integer("nz"));
    s.cfl = v.number("cfl");
    const std::string& lim = v.choice("limiter");
    s.limiter = lim == "mc"       ? SlopeLimiter::kMC
                : lim == "minmod" ? SlopeLimiter::kMinmod
                : lim == "none"   ? SlopeLimiter::kNone
                                  : SlopeLimiter::kVanLeer;
    if (v.choice("hydrostatic") == "mixture") {
      SettlingMixtureColumn column(s);
      return column.evaluate(t, x);
    }
    SettlingColumn column(s);
    return column.evaluate(t, x);
  };
  return p;
}

}  // namespace multigrain::analytic
