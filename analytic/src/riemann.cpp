// Exact Riemann solver (see riemann.hpp; Toro 2009 ch. 4, LeVeque 2002 §14.6).
#include "multigrain/analytic/riemann.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "multigrain/common/params.hpp"

namespace multigrain::analytic {

namespace {

void require_state(const ExactRiemann::State& s, bool need_pressure, const char* side) {
  if (!(s.rho > 0 && std::isfinite(s.rho)))
    throw ParameterError(fmt::format("parameter --rho{} must be in (0, inf)", side));
  if (!std::isfinite(s.v))
    throw ParameterError(fmt::format("parameter --v{} must be finite", side));
  if (need_pressure && !(s.P > 0 && std::isfinite(s.P)))
    throw ParameterError(fmt::format("parameter --P{} must be in (0, inf)", side));
}

/// Safeguarded Newton iteration for the root of an increasing function f on (lo, hi) with
/// f(lo) < 0 < f(hi); fdf(x, f, df). Falls back to bisection when a step leaves the bracket.
template <class FdF>
double bracketed_newton(FdF fdf, double lo, double hi, double x) {
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int it = 0; it < 400; ++it) {
    double f = 0.0, df = 0.0;
    fdf(x, f, df);
    if (f == 0.0) return x;
    (f < 0.0 ? lo : hi) = x;
    double xn = x - f / df;
    if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
    const double scale = std::max(std::abs(xn), 1e-300);
    if (std::abs(xn - x) <= 2e-15 * scale || hi - lo <= 4e-16 * scale) return xn;
    x = xn;
  }
  return x;
}

}  // namespace

double ExactRiemann::sound_speed(const State& s) const {
  return isothermal_ ? c_iso_ : std::sqrt(gamma_ * s.P / s.rho);
}

ExactRiemann ExactRiemann::adiabatic(State left, State right, double gamma) {
  if (!(gamma > 1 && std::isfinite(gamma)))
    throw ParameterError("parameter --gamma must be in (1, inf)");
  require_state(left, true, "L");
  require_state(right, true, "R");
  ExactRiemann r;
  r.isothermal_ = false;
  r.gamma_ = gamma;
  r.L_ = left;
  r.R_ = right;
  r.solve_adiabatic();
  r.set_waves();
  return r;
}

ExactRiemann ExactRiemann::isothermal(State left, State right, double c) {
  if (!(c > 0 && std::isfinite(c))) throw ParameterError("parameter --cs must be in (0, inf)");
  require_state(left, false, "L");
  require_state(right, false, "R");
  ExactRiemann r;
  r.isothermal_ = true;
  r.gamma_ = 1.0;
  r.c_iso_ = c;
  r.L_ = left;
  r.R_ = right;
  r.L_.P = c * c * left.rho;
  r.R_.P = c * c * right.rho;
  r.solve_isothermal();
  r.set_waves();
  return r;
}

void ExactRiemann::solve_adiabatic() {
  const double g = gamma_;
  const double cL = sound_speed(L_), cR = sound_speed(R_);
  const double dv = R_.v - L_.v;
  // Pressure positivity condition (Toro eq. 4.40): vacuum is generated unless
  // 2 (cL + cR)/(gamma - 1) > vR - vL.
  const double dv_crit = 2.0 * (cL + cR) / (g - 1.0);
  if (!(dv_crit > dv))
    throw ParameterError(fmt::format(
        "the initial states generate vacuum: vR - vL = {:.6g} >= 2 (cL + cR)/(gamma - 1) = {:.6g} "
        "(parameters --vL, --vR, --PL, --PR, --rhoL, --rhoR, --gamma; with dust the mixture sound "
        "speeds, reduced by --dtg, count); solutions with a vacuum region are not supported",
        dv, dv_crit));
  // Toro eqs. (4.6)-(4.7) and derivative (4.37), for side K.
  auto fK = [g](double p, const State& K, double cK, double& f, double& df) {
    if (p > K.P) {  // shock
      const double A = 2.0 / ((g + 1.0) * K.rho), B = (g - 1.0) / (g + 1.0) * K.P;
      const double q = std::sqrt(A / (p + B));
      f = (p - K.P) * q;
      df = q * (1.0 - 0.5 * (p - K.P) / (B + p));
    } else {  // rarefaction
      const double ratio = p / K.P;
      f = 2.0 * cK / (g - 1.0) * (std::pow(ratio, 0.5 * (g - 1.0) / g) - 1.0);
      df = std::pow(ratio, -0.5 * (g + 1.0) / g) / (K.rho * cK);
    }
  };
  auto F = [&](double p, double& f, double& df) {
    double fl = 0.0, dfl = 0.0, fr = 0.0, dfr = 0.0;
    fK(p, L_, cL, fl, dfl);
    fK(p, R_, cR, fr, dfr);
    f = fl + fr + dv;  // Toro eq. (4.5)
    df = dfl + dfr;
  };
  double hi = std::max(L_.P, R_.P), f = 0.0, df = 0.0;
  for (int i = 0; i < 3000; ++i) {
    F(hi, f, df);
    if (f > 0.0) break;
    hi *= 2.0;
  }
  // Initial guess: primitive-variable linearisation (Toro eq. 4.47).
  const double p_pv = 0.5 * (L_.P + R_.P) - 0.125 * dv * (L_.rho + R_.rho) * (cL + cR);
  p_star_ = bracketed_newton(F, 0.0, hi, p_pv);
  double fl = 0.0, dfl = 0.0, fr = 0.0, dfr = 0.0;
  fK(p_star_, L_, cL, fl, dfl);
  fK(p_star_, R_, cR, fr, dfr);
  v_star_ = 0.5 * (L_.v + R_.v) + 0.5 * (fr - fl);  // Toro eq. (4.9)
  const double g6 = (g - 1.0) / (g + 1.0);
  auto rho_star = [&](const State& K) {
    const double ratio = p_star_ / K.P;
    return p_star_ > K.P ? K.rho * (ratio + g6) / (g6 * ratio + 1.0)  // Toro (4.50), (4.57)
                         : K.rho * std::pow(ratio, 1.0 / g);          // Toro (4.53), (4.60)
  };
  rho_star_L_ = rho_star(L_);
  rho_star_R_ = rho_star(R_);
  left_wave_ = p_star_ > L_.P ? Wave::kShock : Wave::kRarefaction;
  right_wave_ = p_star_ > R_.P ? Wave::kShock : Wave::kRarefaction;
}

void ExactRiemann::solve_isothermal() {
  const double c = c_iso_;
  const double dv = R_.v - L_.v;
  // Isothermal wave curves in y = ln rho* (LeVeque §14.6): the velocity change across a shock
  // from rho_K to rho is c (rho - rho_K)/sqrt(rho rho_K) (from the jump conditions with mass flux
  // m^2 = c^2 rho rho_K), across a rarefaction c ln(rho/rho_K). No vacuum is ever generated
  // (f -> -inf as rho* -> 0).
  auto fK = [c](double y, const State& K, double& f, double& df) {
    const double rho = std::exp(y);
    if (rho > K.rho) {
      const double s = std::sqrt(rho * K.rho);
      f = c * (rho - K.rho) / s;
      df = c * (rho + K.rho) / (2.0 * s);  // d f / d ln rho
    } else {
      f = c * (y - std::log(K.rho));
      df = c;
    }
  };
  auto F = [&](double y, double& f, double& df) {
    double fl = 0.0, dfl = 0.0, fr = 0.0, dfr = 0.0;
    fK(y, L_, fl, dfl);
    fK(y, R_, fr, dfr);
    f = fl + fr + dv;
    df = dfl + dfr;
  };
  // Two-rarefaction estimate (exact when both waves are rarefactions).
  const double y0 = 0.5 * (std::log(L_.rho) + std::log(R_.rho)) - 0.5 * dv / c;
  double lo = y0 - 1.0, hi = y0 + 1.0, f = 0.0, df = 0.0;
  for (int i = 0; i < 2000; ++i) {
    F(lo, f, df);
    if (f < 0.0) break;
    lo -= std::pow(2.0, i);
  }
  for (int i = 0; i < 2000; ++i) {
    F(hi, f, df);
    if (f > 0.0) break;
    hi += std::pow(2.0, i);
  }
  const double y = bracketed_newton(F, lo, hi, y0);
  double fl = 0.0, dfl = 0.0, fr = 0.0, dfr = 0.0;
  fK(y, L_, fl, dfl);
  fK(y, R_, fr, dfr);
  rho_star_L_ = rho_star_R_ = std::exp(y);
  p_star_ = c * c * rho_star_L_;
  v_star_ = 0.5 * (L_.v + R_.v) + 0.5 * (fr - fl);
  left_wave_ = rho_star_L_ > L_.rho ? Wave::kShock : Wave::kRarefaction;
  right_wave_ = rho_star_R_ > R_.rho ? Wave::kShock : Wave::kRarefaction;
}

void ExactRiemann::set_waves() {
  const double g = gamma_;
  const double cL = sound_speed(L_), cR = sound_speed(R_);
  if (left_wave_ == Wave::kShock) {
    // Toro (4.52); isothermal: S = vL - m/rho_L with m = c sqrt(rho* rho_L).
    left_head_ = left_tail_ =
        isothermal_
            ? L_.v - cL * std::sqrt(rho_star_L_ / L_.rho)
            : L_.v - cL * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / L_.P + (g - 1.0) / (2.0 * g));
  } else {
    left_head_ = L_.v - cL;  // Toro (4.55)
    left_tail_ = v_star_ - sound_speed({rho_star_L_, v_star_, p_star_});
  }
  if (right_wave_ == Wave::kShock) {
    right_head_ = right_tail_ = isothermal_
                                    ? R_.v + cR * std::sqrt(rho_star_R_ / R_.rho)
                                    : R_.v + cR * std::sqrt((g + 1.0) / (2.0 * g) * p_star_ / R_.P +
                                                            (g - 1.0) / (2.0 * g));  // Toro (4.59)
  } else {
    right_head_ = R_.v + cR;  // Toro (4.62)
    right_tail_ = v_star_ + sound_speed({rho_star_R_, v_star_, p_star_});
  }
}

ExactRiemann::State ExactRiemann::sample_fan(double xi, bool left_side) const {
  const State& K = left_side ? L_ : R_;
  const double sgn = left_side ? 1.0 : -1.0;
  State s;
  if (isothermal_) {
    // Characteristic v -/+ c = xi; Riemann invariant v +/- c ln rho constant across the fan.
    const double c = c_iso_;
    s.v = xi + sgn * c;
    s.rho = K.rho * std::exp(sgn * (K.v - s.v) / c);
    s.P = c * c * s.rho;
  } else {
    // Toro (4.56) for the left fan, (4.63) for the right fan.
    const double g = gamma_, cK = sound_speed(K);
    const double base = 2.0 / (g + 1.0) + sgn * (g - 1.0) / ((g + 1.0) * cK) * (K.v - xi);
    s.rho = K.rho * std::pow(base, 2.0 / (g - 1.0));
    s.v = 2.0 / (g + 1.0) * (sgn * cK + 0.5 * (g - 1.0) * K.v + xi);
    s.P = K.P * std::pow(base, 2.0 * g / (g - 1.0));
  }
  return s;
}

ExactRiemann::State ExactRiemann::sample(double xi) const {
  if (xi <= v_star_) {
    if (xi < left_head_) return L_;
    if (xi >= left_tail_) return {rho_star_L_, v_star_, p_star_};
    return sample_fan(xi, true);
  }
  if (xi > right_head_) return R_;
  if (xi <= right_tail_) return {rho_star_R_, v_star_, p_star_};
  return sample_fan(xi, false);
}

}  // namespace multigrain::analytic
