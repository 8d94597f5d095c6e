// Sound wave and Barenblatt diffusion solutions against independent truths: initial conditions,
// Phantom's 3D formula, mass conservation by quadrature, and the PDE by finite differences.
#include <gtest/gtest.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <numbers>

#include "multigrain/analytic/diffusion.hpp"
#include "multigrain/analytic/soundwave.hpp"

using namespace multigrain::analytic;

TEST(SoundWave, InitialConditionAndTranslation) {
  SoundWaveSetup s;
  s.adiabatic = true;
  SoundWave w(s);
  const std::vector<double> x{0.1, 0.35, 0.8};
  const auto t0 = w.evaluate(0, x), t1 = w.evaluate(1.0, x);  // one period later: same field
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(t0.column("rho_g")[i], 1 + 1e-4 * std::sin(2 * std::numbers::pi * x[i]), 1e-15);
    EXPECT_NEAR(t1.column("v_g")[i], t0.column("v_g")[i], 1e-15);
    // Isentropic: u/u0 = (rho/rho0)^(gamma-1) to first order.
    const double g = s.gamma, u0 = 1 / (g * (g - 1));
    EXPECT_NEAR(t0.column("u_g")[i] / u0, std::pow(t0.column("rho_g")[i], g - 1), 1e-8);
  }
}

class Barenblatt : public ::testing::TestWithParam<int> {};

TEST_P(Barenblatt, InitialConditionMassConservationAndPde) {
  DiffusionSetup s;
  s.dim = GetParam();
  DustDiffusion d(s);
  // t = 0: eps0 (1 - r^2/rc^2)_+.
  for (double r : {0.0, 0.1, 0.2, 0.3})
    EXPECT_NEAR(d.eps(0, r), std::max(0.0, 0.1 * (1 - r * r / 0.0625)), 1e-16);
  // Mass: integral of eps over nu-dimensional space (radial quadrature with GSL).
  auto mass = [&](double t) {
    struct Ctx {
      const DustDiffusion* d;
      double t;
      int nu;
    } ctx{&d, t, s.dim};
    gsl_function f;
    f.function = [](double r, void* p) {
      auto* c = static_cast<Ctx*>(p);
      return c->d->eps(c->t, r) * std::pow(r, c->nu - 1);
    };
    f.params = &ctx;
    double result, err;
    gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
    gsl_integration_qags(&f, 0, d.front(t), 0, 1e-13, 1000, w, &result, &err);
    gsl_integration_workspace_free(w);
    return result;
  };
  const double m0 = mass(0);
  for (double t : {0.5, 3.0, 10.0}) EXPECT_NEAR(mass(t) / m0, 1.0, 1e-10);
  // PDE: d eps/dt = eta (1/r^(nu-1)) d/dr (r^(nu-1) eps d eps/dr), inside the support.
  const double t = 2.0, h = 1e-5;
  for (double frac : {0.1, 0.3, 0.6, 0.9}) {
    const double r = frac * d.front(t);
    const double lhs = (d.eps(t + h, r) - d.eps(t - h, r)) / (2 * h);
    auto flux = [&](double rr) {
      return std::pow(rr, s.dim - 1) * d.eps(t, rr) * (d.eps(t, rr + h) - d.eps(t, rr - h)) /
             (2 * h);
    };
    const double rhs = d.eta() * (flux(r + h) - flux(r - h)) / (2 * h) / std::pow(r, s.dim - 1);
    EXPECT_NEAR(lhs, rhs, 1e-6 * std::abs(lhs) + 1e-9) << "dim " << s.dim << " r " << r;
  }
}
INSTANTIATE_TEST_SUITE_P(OneTwoThreeDimensions, Barenblatt, ::testing::Values(1, 2, 3));

TEST(Barenblatt, ThreeDimensionsEqualsPhantomFormula) {
  // Phantom's test: eps = A (10 eta t + B)^(-0.6) - r^2/(10 eta t + B), B = rc^2/eps0,
  // A = eps0 B^0.6.
  DustDiffusion d{DiffusionSetup{}};
  const double eta = 0.1, B = 0.0625 / 0.1, A = 0.1 * std::pow(B, 0.6);
  for (double t : {0.0, 1.0, 10.0})
    for (double r : {0.0, 0.1, 0.25, 0.3}) {
      const double ref = std::max(0.0, A * std::pow(10 * eta * t + B, -0.6) -
                                           r * r / (10 * eta * t + B));
      EXPECT_NEAR(d.eps(t, r), ref, 1e-15);
    }
}
