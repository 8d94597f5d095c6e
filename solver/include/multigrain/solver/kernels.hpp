// SPH smoothing kernels as policies: shape f(q), derivative f'(q), support radius, default
// h/dx, and normalisation in 1, 2 and 3 dimensions; each with its double-hump companion
// D(q) ∝ q^2 f(q) used by two-fluid drag (Laibe & Price 2012a, MNRAS 420, 2345, §3.2).
// B-splines: Monaghan & Lattanzio 1985 (M4), Morris 1996 (M6); Wendland 1995 C2/C4 in the
// 3D forms of Dehnen & Aly 2012, MNRAS 425, 1068 (Table 1), with support radius 2h as in Phantom
// (Price et al. 2018, PASA 35, e031, §2.1.6). All shapes are branch-free (max(0, .) powers) so that
// pair loops vectorise.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include "multigrain/solver/fault_injection.hpp"

namespace multigrain::solver {

namespace detail {
inline double pos(double x) { return x > 0.0 ? x : 0.0; }
inline double cube(double x) { return x * x * x; }
inline double pow4(double x) { return (x * x) * (x * x); }
inline double pow5(double x) { return pow4(x) * x; }
inline double pow6(double x) { return cube(x) * cube(x); }
}  // namespace detail

/// Cubic B-spline M4: f = (2-q)^3/4 - (1-q)^3 for q < 1, (2-q)^3/4 for 1 <= q < 2.
struct CubicSpline {
  static constexpr std::string_view name = "cubic";
  static constexpr double radius = 2.0;
  static constexpr double default_hfact = 1.2;  // Phantom's default for M4
  static double f(double q) {
    using namespace detail;
    return 0.25 * cube(pos(2.0 - q)) - cube(pos(1.0 - q));
  }
  static double df(double q) {
    using namespace detail;
    const double a = pos(2.0 - q), b = pos(1.0 - q);
    return -0.75 * a * a + 3.0 * b * b;
  }
};

/// Quintic B-spline M6: f = (3-q)^5 - 6(2-q)^5 + 15(1-q)^5 (each term where positive).
struct QuinticSpline {
  static constexpr std::string_view name = "quintic";
  static constexpr double radius = 3.0;
  static constexpr double default_hfact = 1.0;  // Phantom's default for M6
  static double f(double q) {
    using namespace detail;
    return pow5(pos(3.0 - q)) - 6.0 * pow5(pos(2.0 - q)) + 15.0 * pow5(pos(1.0 - q));
  }
  static double df(double q) {
    using namespace detail;
    return -5.0 * pow4(pos(3.0 - q)) + 30.0 * pow4(pos(2.0 - q)) - 75.0 * pow4(pos(1.0 - q));
  }
};

/// Wendland C2 (3D form) on q in [0, 2]: f = (1 - q/2)^4 (1 + 2q).
struct WendlandC2 {
  static constexpr std::string_view name = "wendland-c2";
  static constexpr double radius = 2.0;
  static constexpr double default_hfact = 1.3;
  static double f(double q) {
    using namespace detail;
    return pow4(pos(1.0 - 0.5 * q)) * (1.0 + 2.0 * q);
  }
  static double df(double q) {
    using namespace detail;
    const double s = pos(1.0 - 0.5 * q);
    return -5.0 * q * cube(s);  // d/dq[(1-q/2)^4 (1+2q)] = -5 q (1-q/2)^3
  }
};

/// Wendland C4 (3D form) on q in [0, 2]: f = (1 - q/2)^6 (1 + 3q + 35 q^2/12).
struct WendlandC4 {
  static constexpr std::string_view name = "wendland-c4";
  static constexpr double radius = 2.0;
  static constexpr double default_hfact = 1.5;
  static double f(double q) {
    using namespace detail;
    return pow6(pos(1.0 - 0.5 * q)) * (1.0 + 3.0 * q + 35.0 / 12.0 * q * q);
  }
  static double df(double q) {
    using namespace detail;
    const double s = pos(1.0 - 0.5 * q);
    return -(14.0 / 3.0) * q * (1.0 + 2.5 * q) * pow5(s);
  }
};

/// Surface area of the unit sphere in nu dimensions (nu = 1: two points).
constexpr double unit_sphere_area(int nu) {
  return nu == 1 ? 2.0 : nu == 2 ? 2.0 * std::numbers::pi : 4.0 * std::numbers::pi;
}

/// Integral over q in [0, radius] of g(q) q^(nu-1) times the sphere area, by 16-point
/// Gauss-Legendre on each unit interval: exact for the piecewise polynomials used here, whose
/// pieces break only at integer q (B-splines) or have a single piece (Wendland).
template <class G>
double radial_integral(G g, double radius, int nu) {
  static constexpr std::array<double, 8> x = {
      0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
      0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
  static constexpr std::array<double, 8> w = {
      0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
      0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  double sum = 0.0;
  for (int piece = 0; piece < int(radius + 0.5); ++piece) {
    const double mid = piece + 0.5;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (double sign : {-1.0, 1.0}) {
        const double q = mid + sign * 0.5 * x[i];
        sum += 0.5 * w[i] * g(q) * std::pow(q, nu - 1);
      }
  }
  return sum * unit_sphere_area(nu);
}

/// A kernel in nu dimensions: W(r, h) = C/h^nu f(r/h), grad W = r_hat C/h^(nu+1) f'(q), and the
/// double-hump D(r, h) = C_D/h^nu q^2 f(q) with integral of D dV = 1.
template <class K, int Dim>
struct Kernel {
  static_assert(Dim >= 1 && Dim <= 3);
  using Shape = K;
  static constexpr int dim = Dim;
  static constexpr double radius = K::radius;
  static double norm() {
    static const double c =
        fault::kKernelNorm / radial_integral([](double q) { return K::f(q); }, K::radius, Dim);
    return c;
  }
  static double hump_norm() {
    static const double c =
        1.0 / radial_integral([](double q) { return q * q * K::f(q); }, K::radius, Dim);
    return c;
  }
  static double h_power(double h) {
    if constexpr (Dim == 1) return h;
    else if constexpr (Dim == 2) return h * h;
    else return h * h * h;
  }
  static double W(double r, double h) { return norm() / h_power(h) * K::f(r / h); }
  /// Scalar part F of grad_a W_ab = r_hat_ab F (F <= 0 for bell-shaped kernels).
  static double F(double r, double h) { return norm() / (h_power(h) * h) * K::df(r / h); }
  /// dW/dh at fixed r: -(C/h^(nu+1)) (nu f(q) + q f'(q)).
  static double dWdh(double r, double h) {
    const double q = r / h;
    return -norm() / (h_power(h) * h) * (Dim * K::f(q) + q * K::df(q));
  }
  static double D(double r, double h) {
    const double q = r / h;
    return hump_norm() / h_power(h) * q * q * K::f(q);
  }
};

enum class KernelKind { kCubic, kQuintic, kWendlandC2, kWendlandC4 };

}  // namespace multigrain::solver
