// Every kernel: normalisation in 1/2/3D (independent adaptive quadrature, and published
// constants), derivatives against finite differences, compact support, double-hump norm.
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "multigrain/solver/kernels.hpp"

using namespace multigrain::solver;

namespace {

// Radial integral of g over [0, qmax h] in nu dimensions by GSL's adaptive Gauss-Kronrod, one
// call per interval [k h, (k+1) h] so that no polynomial break lies inside an interval.
double gsl_radial(const std::function<double(double)>& g, double h, double qmax, int nu) {
  struct Ctx {
    const std::function<double(double)>* g;
    int nu;
  } ctx{&g, nu};
  gsl_function f;
  f.function = [](double q, void* p) {
    auto* c = static_cast<Ctx*>(p);
    return (*c->g)(q) * std::pow(q, c->nu - 1);
  };
  f.params = &ctx;
  double sum = 0.0;
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  for (int piece = 0; piece < int(qmax); ++piece) {
    double result, err;
    gsl_integration_qags(&f, piece * h, (piece + 1) * h, 1e-15, 1e-13, 1000, w, &result, &err);
    sum += result;
  }
  gsl_integration_workspace_free(w);
  return sum * unit_sphere_area(nu);
}

template <class Shape>
class KernelTest : public ::testing::Test {};

using Shapes = ::testing::Types<CubicSpline, QuinticSpline, WendlandC2, WendlandC4>;
TYPED_TEST_SUITE(KernelTest, Shapes);

template <class Shape, int Dim>
void check_normalisation() {
  using K = Kernel<Shape, Dim>;
  const double h = 0.37;
  // integral of W dV over the support with h != 1 (tests the h scaling too).
  const double integral =
      gsl_radial([&](double r) { return K::W(r, h); }, h, Shape::radius, Dim);
  EXPECT_NEAR(integral, 1.0, 1e-10) << Shape::name << " in " << Dim << "D";
  const double hump =
      gsl_radial([&](double r) { return K::D(r, h); }, h, Shape::radius, Dim);
  EXPECT_NEAR(hump, 1.0, 1e-10) << Shape::name << " double hump in " << Dim << "D";
}

}  // namespace

TYPED_TEST(KernelTest, NormalisedIn1D2D3DTo1em10) {
  check_normalisation<TypeParam, 1>();
  check_normalisation<TypeParam, 2>();
  check_normalisation<TypeParam, 3>();
}

TYPED_TEST(KernelTest, DerivativeMatchesFiniteDifferences) {
  using S = TypeParam;
  const double eps = 1e-6;
  for (double q = 0.013; q < S::radius; q += 0.0731) {
    const double fd = (S::f(q + eps) - S::f(q - eps)) / (2 * eps);
    EXPECT_NEAR(S::df(q), fd, 1e-7 * (1 + std::abs(fd))) << S::name << " q = " << q;
  }
  // dW/dh at fixed r against a finite difference in h, in 3D.
  using K = Kernel<S, 3>;
  for (double r : {0.1, 0.5, 1.1}) {
    const double h = 0.8, dh = 1e-6;
    const double fd = (K::W(r, h + dh) - K::W(r, h - dh)) / (2 * dh);
    EXPECT_NEAR(K::dWdh(r, h), fd, 1e-6 * (1 + std::abs(fd)));
  }
}

TYPED_TEST(KernelTest, CompactSupportAndShape) {
  using S = TypeParam;
  EXPECT_EQ(S::f(S::radius), 0.0);
  EXPECT_EQ(S::df(S::radius), 0.0);
  for (double q : {S::radius + 1e-9, S::radius + 0.5, 10.0}) {
    EXPECT_EQ(S::f(q), 0.0);
    EXPECT_EQ(S::df(q), 0.0);
  }
  EXPECT_EQ(S::df(0.0), 0.0);  // smooth at the centre
  for (double q = 0.01; q < S::radius; q += 0.05) {
    EXPECT_GT(S::f(q), 0.0);
    EXPECT_LE(S::df(q), 0.0);  // bell-shaped: F <= 0
  }
}

TEST(KernelConstants, PublishedNormalisations) {
  const double pi = std::numbers::pi;
  // Monaghan & Lattanzio 1985 (M4), Morris 1996 (M6), Dehnen & Aly 2012 (Wendland C2 3D with
  // support 2h: 21/(16 pi); C4: 495/(256 pi)).
  EXPECT_NEAR((Kernel<CubicSpline, 1>::norm()), 2.0 / 3.0, 1e-14);
  EXPECT_NEAR((Kernel<CubicSpline, 2>::norm()), 10.0 / (7.0 * pi), 1e-14);
  EXPECT_NEAR((Kernel<CubicSpline, 3>::norm()), 1.0 / pi, 1e-14);
  EXPECT_NEAR((Kernel<QuinticSpline, 1>::norm()), 1.0 / 120.0, 1e-15);
  EXPECT_NEAR((Kernel<QuinticSpline, 2>::norm()), 7.0 / (478.0 * pi), 1e-15);
  EXPECT_NEAR((Kernel<QuinticSpline, 3>::norm()), 1.0 / (120.0 * pi), 1e-15);
  EXPECT_NEAR((Kernel<WendlandC2, 3>::norm()), 21.0 / (16.0 * pi), 1e-14);
  EXPECT_NEAR((Kernel<WendlandC4, 3>::norm()), 495.0 / (256.0 * pi), 1e-14);
}
