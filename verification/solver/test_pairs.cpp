// Pair physics against its conservation properties: each symmetric pair form equals the sum of
// its one-sided terms, and swapping the particles gives the mirrored result, so momentum, energy
// and each species' dust mass are exchanged, not created (the paper's eqs. 38-41; Price 2012).
// Random inputs over wide ranges; tolerances are round-off of the terms involved.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/pairs/hydro.hpp"
#include "multigrain/solver/pairs/one_fluid.hpp"

using namespace multigrain::solver;
using namespace multigrain::solver::pairs;

namespace {

struct Side {
  double m, rho, omega, P, cs, h, u;
};

class PairCases : public ::testing::Test {
 protected:
  std::mt19937_64 rng{42};
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  Side side() {
    const double rho = std::exp(uniform(-3, 3));
    return {std::exp(uniform(-2, 2)), rho,
            uniform(0.7, 1.3),        std::exp(uniform(-3, 3)),
            std::exp(uniform(-1, 1)), std::exp(uniform(-1, 0)),
            std::exp(uniform(-2, 2))};
  }
};

using K3 = Kernel<CubicSpline, 3>;

}  // namespace

TEST_F(PairCases, ForceIsTheSumOfItsOneSidedTermsAndConservesMomentumAndEnergy) {
  for (int trial = 0; trial < 1000; ++trial) {
    const Side a = side(), b = side();
    const double r = uniform(0.05, 1.9) * std::min(a.h, b.h);
    const double inv_r = 1.0 / r;
    const double vdotr = uniform(-2, 2);  // v_ab . r_hat_ab = v_ba . r_hat_ba
    const double Fa = K3::F(r, a.h), Fb = K3::F(r, b.h);
    const double approach = std::min(vdotr, 0.0), alpha = 1.0, beta = 2.0;
    // One-sided terms of eq. 38 with q of eq. 40, built here from the definitions.
    auto term = [&](const Side& s) {
      const double vsig = alpha * s.cs - beta * approach;
      const double q = approach < 0 ? -0.5 * s.rho * vsig * vdotr : 0.0;
      return (s.P + q) / (s.omega * s.rho * s.rho);
    };
    const double ta = pressure_term(a.P / (a.omega * a.rho * a.rho), 1.0 / (a.omega * a.rho),
                                    signal_speed(alpha, beta, a.cs, approach), approach);
    const double tb = pressure_term(b.P / (b.omega * b.rho * b.rho), 1.0 / (b.omega * b.rho),
                                    signal_speed(alpha, beta, b.cs, approach), approach);
    EXPECT_NEAR(ta, term(a), 1e-14 * std::abs(term(a)));
    EXPECT_NEAR(tb, term(b), 1e-14 * std::abs(term(b)));
    // dv_a/dt|_b = -f_ab r_ab, dv_b/dt|_a = -f_ba r_ba = +f_ba r_ab.
    const double f_ab = force_scalar(b.m, ta, Fa, tb, Fb, inv_r);
    const double f_ba = force_scalar(a.m, tb, Fb, ta, Fa, inv_r);
    const double one_sided =
        force_scalar(b.m, ta, Fa, 0.0, 0.0, inv_r) + force_scalar(b.m, 0.0, 0.0, tb, Fb, inv_r);
    EXPECT_NEAR(f_ab, one_sided, 1e-14 * std::abs(f_ab));
    const double momentum = a.m * f_ab - b.m * f_ba;  // m_a dv_a + m_b dv_b, along r_ab
    EXPECT_LE(std::abs(momentum), 1e-14 * std::abs(a.m * f_ab));
    // Energy: d/dt(kinetic) = -m_a f_ab (v_ab . r_ab) is returned as m_a du_a + m_b du_b (eq. 39).
    const double kinetic = -a.m * f_ab * vdotr * r;
    const double thermal =
        a.m * energy_rate(b.m, ta, vdotr, Fa) + b.m * energy_rate(a.m, tb, vdotr, Fb);
    EXPECT_NEAR(kinetic + thermal, 0.0, 1e-13 * std::abs(kinetic) + 1e-300);
    // Conductivity exchanges thermal energy: antisymmetric.
    const double ca =
        conductivity_rate(b.m, 1.0, a.P, b.P, a.rho, b.rho, a.u, b.u, Fa / a.omega, Fb / b.omega);
    const double cb =
        conductivity_rate(a.m, 1.0, b.P, a.P, b.rho, a.rho, b.u, a.u, Fb / b.omega, Fa / a.omega);
    EXPECT_NEAR(a.m * ca + b.m * cb, 0.0, 1e-14 * std::abs(a.m * ca));
  }
}

TEST_F(PairCases, RecedingPairsFeelNoViscosity) {
  const double pfac = 0.3, qfac = 0.7;
  EXPECT_EQ(pressure_term(pfac, qfac, signal_speed(1.0, 2.0, 1.0, 0.0), 0.0), pfac);
}

TEST_F(PairCases, OneFluidDustExchangesEachSpeciesDustMass) {
  // m_a deps_j,a/dt|_b = -m_a sin(theta_j,a) (species term): antisymmetric in a <-> b (eq. 41).
  for (int trial = 0; trial < 1000; ++trial) {
    const Side a = side(), b = side();
    const double r = uniform(0.05, 1.9) * std::min(a.h, b.h);
    const double Fbar = 0.5 * (K3::F(r, a.h) + K3::F(r, b.h));
    const double sin_a = uniform(0, 0.9), sin_b = uniform(0, 0.9);
    const double ts_a = uniform(-0.1, 1), ts_b = uniform(-0.1, 1);
    const double w_ab = dust_pair_weight(b.m * Fbar / r, a.rho, b.rho);
    const double w_ba = dust_pair_weight(a.m * Fbar / r, b.rho, a.rho);
    const double rate_a = -sin_a * dust_species_term(dust_species_factor(sin_b, ts_a, ts_b),
                                                     dust_pair_factor(w_ab, a.P, b.P));
    const double rate_b = -sin_b * dust_species_term(dust_species_factor(sin_a, ts_b, ts_a),
                                                     dust_pair_factor(w_ba, b.P, a.P));
    EXPECT_NEAR(a.m * rate_a + b.m * rate_b, 0.0, 1e-14 * std::abs(a.m * rate_a) + 1e-300);
    // The coupling and the stiffness term are symmetric, and the stiffness is never negative.
    const double g = dust_coupling_term(sin_a, dust_species_factor(sin_b, ts_a, ts_b));
    EXPECT_NEAR(g, dust_coupling_term(sin_b, dust_species_factor(sin_a, ts_b, ts_a)), 1e-15);
    EXPECT_NEAR(a.m * dust_stiffness_term(w_ab, a.rho, b.rho, g),
                b.m * dust_stiffness_term(w_ba, b.rho, a.rho, g),
                1e-14 * std::abs(a.m * dust_stiffness_term(w_ab, a.rho, b.rho, g)) + 1e-300);
    if (g >= 0) {
      EXPECT_GE(dust_stiffness_term(w_ab, a.rho, b.rho, g), 0.0);
    }
    // dust gathers at pressure maxima: with P_a > P_b and positive coefficients, eps_a grows.
    if (a.P > b.P && ts_a + ts_b > 0 && sin_a > 0 && sin_b > 0) {
      EXPECT_GT(rate_a, 0.0);
    }
  }
}
