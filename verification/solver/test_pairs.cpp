// Pair physics against its conservation properties: each symmetric pair form equals the sum of
// its one-sided terms, and swapping the particles gives the mirrored result, so momentum, energy
// and each species' dust mass are exchanged, not created (the paper's eqs. 38-41; Price 2012).
// Random inputs over wide ranges; tolerances are round-off of the terms involved.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "multigrain/solver/dust_variables.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/pairs/drag.hpp"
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

// The dust variables (dust_variables.hpp) against the dust fractions they stand for: the map
// and its inverse agree, and each variable's rate, pushed through the map by a central finite
// difference in time, gives back deps_j/dt = -sqrt(eps_j) R_j (the flux they all share) while
// the density changes at drho/dt: the density change alone moves no eps_j. (eps itself, with a
// flux of its own: deps_j/dt = -R_j.)
TEST_F(PairCases, EachDustVariableCarriesTheDustFractionsAndTheirRates) {
  namespace dv = multigrain::solver::dust_variable;
  constexpr std::size_t ns = 4;
  for (DustVariable var : dv::kAll) {
    for (int trial = 0; trial < 200; ++trial) {
      double eps[ns] = {}, R[ns] = {}, value[ns] = {}, root[ns] = {}, rate[ns] = {};
      const double total_target = uniform(0.0, 0.99);
      double parts = 0.0;
      for (double& e : eps) parts += (e = std::exp(uniform(-12, 0)));
      for (double& e : eps) e *= total_target / parts;
      for (double& r : R) r = uniform(-1, 1);
      const double rho = std::exp(uniform(-5, 5)), rho_rate = rho * uniform(-1, 1);
      dv::from_fractions(var, eps, ns, rho, value);
      const double total = dv::fractions(var, value, ns, rho, root);
      EXPECT_NEAR(total, total_target, 1e-14);
      for (std::size_t j = 0; j < ns; ++j)
        EXPECT_NEAR(root[j] * root[j], eps[j], 1e-14 * (1 + eps[j]));
      dv::rates(var, value, root, total, R, ns, rho, rho_rate, rate);
      // eps_j(t +- dt) from the variables and density advanced by their rates.
      double dt = 1e-6 * std::min(1.0, 1.0 - total);
      // eps itself moves linearly: a step within the smallest eps_j keeps every value >= 0.
      if (var == DustVariable::kEps) dt = 1e-3 * *std::min_element(eps, eps + ns);
      double plus[ns] = {}, minus[ns] = {}, root_plus[ns] = {}, root_minus[ns] = {};
      for (std::size_t j = 0; j < ns; ++j) {
        plus[j] = value[j] + dt * rate[j];
        minus[j] = value[j] - dt * rate[j];
      }
      dv::fractions(var, plus, ns, rho + dt * rho_rate, root_plus);
      dv::fractions(var, minus, ns, rho - dt * rho_rate, root_minus);
      for (std::size_t j = 0; j < ns; ++j) {
        const double eps_rate =
            (root_plus[j] * root_plus[j] - root_minus[j] * root_minus[j]) / (2 * dt);
        const double expected = var == DustVariable::kEps ? -R[j] : -std::sqrt(eps[j]) * R[j];
        EXPECT_NEAR(eps_rate, expected, 1e-6 * (std::abs(expected) + std::sqrt(eps[j])))
            << dv::option_name(var) << " species " << j << " eps " << eps[j] << " total " << total;
      }
    }
  }
}

TEST_F(PairCases, TheMeanDustDiffusivityIsSymmetricAndGivesInProportionToTheDonorsShare) {
  // pairs::dust_mean_diffusivity: the same value seen from either particle (c -> -c, the pair
  // factor P_a - P_b changes sign), so m_a times the pair flux stays antisymmetric; kappa_a +
  // kappa_b itself unless the receiver holds more than 3x the donor; and |flux| <= 4 |kappa| of
  // the particle that gives (what keeps eps >= 0 under the positivity bound).
  namespace pr = multigrain::solver::pairs;
  int capped = 0, plain = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double ka = std::exp(uniform(-30, 0)) * (uniform(0, 1) < 0.1 ? -1 : 1) *
                      (uniform(0, 1) < 0.05 ? 0.0 : 1.0);
    const double kb = std::exp(uniform(-30, 0)) * (uniform(0, 1) < 0.1 ? -1 : 1);
    const double c = uniform(-1, 1);
    const double ab = pr::dust_mean_diffusivity(ka, kb, c),
                 ba = pr::dust_mean_diffusivity(kb, ka, -c);
    ASSERT_EQ(ab, ba) << ka << " " << kb << " " << c;
    const double donor = c * (ka + kb) > 0 ? ka : kb;  // a gives when c kbar > 0
    EXPECT_LE(std::abs(ab), pr::kDustDonorCap * std::abs(donor) * (1 + 1e-15));
    EXPECT_GE(ab * (ka + kb), 0.0);  // never reverses the flux
    if (std::abs(ka + kb) <= pr::kDustDonorCap * std::abs(donor)) {
      EXPECT_EQ(ab, ka + kb);
      ++plain;
    } else {
      ++capped;
    }
  }
  EXPECT_GT(capped, 1000);
  EXPECT_GT(plain, 1000);
  // An empty donor gives nothing; an empty receiver gets the donor's kappa (no lag).
  EXPECT_EQ(pr::dust_mean_diffusivity(0.0, 0.3, 1.0), 0.0);
  EXPECT_EQ(pr::dust_mean_diffusivity(0.3, 0.0, 1.0), 0.3);
}

TEST_F(PairCases, TheDonorCellDiffusivityIsSymmetricUpwindAndExactForEqualDust) {
  // pairs::dust_donor_diffusivity: the same value seen from either particle (c -> -c), so m_a
  // times the pair flux stays antisymmetric; twice the kappa of the particle upwind of the
  // drift c (t~_a + t~_b) (so kappa_a + kappa_b where both hold the same eps, t~); |value| <=
  // 2 eps_donor |t~_donor| (the positivity bound's factor); never against the drift.
  namespace pr = multigrain::solver::pairs;
  int from_a = 0, from_b = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double ea = uniform(0, 1) < 0.05 ? 0.0 : std::exp(uniform(-30, 0));
    const double eb = std::exp(uniform(-30, 0));
    const double ta = uniform(-0.2, 1), tb = uniform(-0.2, 1), c = uniform(-1, 1);
    const double ab = pr::dust_donor_diffusivity(ea * ta, eb * tb, ta, tb, c),
                 ba = pr::dust_donor_diffusivity(eb * tb, ea * ta, tb, ta, -c);
    ASSERT_EQ(ab, ba) << ea << " " << eb << " " << ta << " " << tb << " " << c;
    const bool a_gives = c * (ta + tb) > 0;
    const double e_donor = a_gives ? ea : eb, t_donor = a_gives ? ta : tb;
    (a_gives ? from_a : from_b) += 1;
    EXPECT_LE(std::abs(ab), pr::kDustDonorCellFactor * e_donor * std::abs(t_donor) * (1 + 1e-15));
    EXPECT_GE(ab * (ta + tb), 0.0);
    if (t_donor * (ta + tb) > 0) {
      EXPECT_EQ(ab, 2 * e_donor * t_donor);
    } else {
      EXPECT_EQ(ab, 0.0);
    }
  }
  EXPECT_GT(from_a, 5000);
  EXPECT_GT(from_b, 5000);
  // Equal dust: the pair sum kappa_a + kappa_b of the second derivative.
  EXPECT_DOUBLE_EQ(pr::dust_donor_diffusivity(0.01 * 0.3, 0.01 * 0.3, 0.3, 0.3, -0.7), 0.006);
  // An empty donor gives nothing, however dusty the receiver.
  EXPECT_EQ(pr::dust_donor_diffusivity(0.0, 0.5, 0.3, 0.3, 1.0), 0.0);
}

TEST_F(PairCases, TheLimitedDonorCellIsSymmetricBoundedAndSecondOrderWhereSmooth) {
  // pairs::dust_limited_diffusivity: the same value seen from either particle (c -> -c, the two
  // slopes swapped), so m_a times the pair flux stays antisymmetric; |value| <= 4 kappa_donor
  // (the positivity bound's factor); never against the drift; the pair sum kappa_a + kappa_b
  // (the second-order mean) where the donor's slope along the pair equals the pair difference
  // (a linear kappa), the donor cell 2 kappa_donor where the slope disagrees in sign (a front
  // or an extremum), and nothing from an empty donor.
  namespace pr = multigrain::solver::pairs;
  int smooth = 0, upwind = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double ea = uniform(0, 1) < 0.05 ? 0.0 : std::exp(uniform(-30, 0));
    const double eb = std::exp(uniform(-30, 0));
    const double ta = uniform(-0.2, 1), tb = uniform(-0.2, 1), c = uniform(-1, 1);
    const double ka = ea * ta, kb = eb * tb;
    const double sa = (kb - ka) * uniform(-1, 3), sb = (ka - kb) * uniform(-1, 3);
    const double ab = pr::dust_limited_diffusivity(ka, kb, ta, tb, c, sa, sb),
                 ba = pr::dust_limited_diffusivity(kb, ka, tb, ta, -c, sb, sa);
    ASSERT_EQ(ab, ba);
    const bool a_gives = c * (ta + tb) > 0;
    const double kd = a_gives ? ka : kb, slope = a_gives ? sa : sb,
                 jump = a_gives ? kb - ka : ka - kb;
    EXPECT_LE(std::abs(ab), pr::kDustDonorCap * std::abs(kd) * (1 + 1e-15));
    EXPECT_GE(ab * (ta + tb), 0.0);
    if (slope * jump <= 0 && ab != 0.0) {
      EXPECT_DOUBLE_EQ(ab, 2 * kd);
      ++upwind;
    }
    if (slope * jump > 0) ++smooth;
  }
  EXPECT_GT(smooth, 5000);
  EXPECT_GT(upwind, 2000);
  // A linear kappa: the slope is the pair difference, the flux the mean.
  EXPECT_DOUBLE_EQ(pr::dust_limited_diffusivity(0.003, 0.004, 0.3, 0.3, 1.0, 0.001, -0.001), 0.007);
  EXPECT_EQ(pr::dust_limited_diffusivity(0.0, 0.5, 0.3, 0.3, 1.0, 0.5, -0.5), 0.0);
}

TEST_F(PairCases, TheLimitedDonorCellIsTheMusclReconstructionOfTheDonorWrittenOut) {
  // pairs::dust_limited_diffusivity, branch-free and without the drift's sign, against the
  // reconstruction written out with branches in the drift's frame (sigma = sign(t~_a + t~_b)):
  // the donor d upwind of the drift, its slope s limited by minmod against twice the jump to the
  // receiver r, 2 kappa_d + s clamped to [0, 4 kappa_d], zero where the donor's kappa is not of
  // the drift's sign. Equal values, for either sign of t~, empty and equal particles included.
  namespace pr = multigrain::solver::pairs;
  const auto written_out = [](double ka, double kb, double ta, double tb, double c, double sa,
                              double sb) {
    const double mean = ta + tb;
    if (mean == 0.0) return 0.0;
    const double sigma = mean > 0.0 ? 1.0 : -1.0;
    const bool a_gives = c * mean > 0.0;
    const double kd = sigma * (a_gives ? ka : kb), kr = sigma * (a_gives ? kb : ka);
    const double slope = sigma * (a_gives ? sa : sb), jump2 = 2.0 * (kr - kd);
    double limited = 0.0;
    if (slope > 0.0 && jump2 > 0.0) limited = std::min(slope, jump2);
    if (slope < 0.0 && jump2 < 0.0) limited = std::max(slope, jump2);
    if (kd <= 0.0) return 0.0;
    return sigma * std::clamp(2.0 * kd + limited, 0.0, pr::kDustDonorCap * kd);
  };
  int negative_drift = 0, clamped = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    const double ea = uniform(0, 1) < 0.05 ? 0.0 : std::exp(uniform(-30, 0));
    const double eb = uniform(0, 1) < 0.05 ? ea : std::exp(uniform(-30, 0));
    const double ta = uniform(0, 1) < 0.02 ? 0.0 : uniform(-1, 1), tb = uniform(-1, 1);
    const double c = uniform(-1, 1), ka = ea * ta, kb = eb * tb;
    const double sa = (kb - ka) * uniform(-2, 4), sb = (ka - kb) * uniform(-2, 4);
    const double got = pr::dust_limited_diffusivity(ka, kb, ta, tb, c, sa, sb);
    const double want = written_out(ka, kb, ta, tb, c, sa, sb);
    ASSERT_EQ(got, want) << ka << " " << kb << " " << ta << " " << tb << " " << c << " " << sa
                         << " " << sb;
    negative_drift += ta + tb < 0.0;
    const double kd = c * (ta + tb) > 0.0 ? ka : kb;
    clamped += want != 0.0 && std::abs(want) == pr::kDustDonorCap * std::abs(kd);
  }
  EXPECT_GT(negative_drift, 10000);
  EXPECT_GT(clamped, 1000);
}

TEST_F(PairCases, TheDustToGasVariableKeepsTheTotalFractionBelowOne) {
  // s_j = sqrt(rho_d,j/rho_g) maps every s >= 0 into eps_j in [0, 1) with a total below 1 (the
  // other two variables bound each eps_j only: their total is checked by the state pass).
  namespace dv = multigrain::solver::dust_variable;
  for (double big : {1.0, 1e3, 1e6}) {
    const double value[3] = {big, 2 * big, 0.0};
    double root[3];
    const double total = dv::fractions(DustVariable::kSqrtDustToGas, value, 3, 1.0, root);
    EXPECT_LT(total, 1.0) << big;
    EXPECT_NEAR(total, 5 * big * big / (1 + 5 * big * big), 1e-15) << big;
    EXPECT_EQ(root[2], 0.0);
  }
}

// The relaxed drag impulse of a pair (pairs::relaxed_impulse): the exact integral of k u over
// the step of du/dt = -Gamma u + da (Gamma the sum of the two particles' rates, da the
// constant relative acceleration), by quadrature; the same whichever particle is "gas"; and
// velocities already kicked (gamma = -1) give the impulse of the unkicked ones.
TEST(RelaxedImpulse, IsTheExactIntegralOfThePairsRelaxationAndSymmetricInItsParticles) {
  const double tau = 0.3, k = 2.0, u0 = 0.7, da = -0.4;
  for (double rate_g : {1e-5, 0.01, 1.0, 50.0})
    for (double rate_d : {2e-5, 0.5, 20.0}) {
      const double em_g = std::expm1(-rate_g * tau), em_d = std::expm1(-rate_d * tau);
      const double J = relaxed_impulse(rate_g, em_g, rate_d, em_d, tau, 0.0, k, u0, da);
      // u(t) = u0 e^{-G t} + da (1 - e^{-G t})/G, integrated by composite Simpson (4000 panels).
      const double G = rate_g + rate_d;
      const auto u = [&](double t) { return u0 * std::exp(-G * t) - da * std::expm1(-G * t) / G; };
      const int panels = 4000;
      double sum = u(0.0) + u(tau);
      for (int i = 1; i < panels; ++i) sum += (i % 2 ? 4.0 : 2.0) * u(tau * i / panels);
      const double exact = k * sum * tau / (3.0 * panels);
      EXPECT_NEAR(J, exact, 1e-11 * std::abs(exact) + 1e-15) << rate_g << " " << rate_d;
      // The pair's, whichever side computes it: bit for bit.
      EXPECT_EQ(J, relaxed_impulse(rate_d, em_d, rate_g, em_g, tau, 0.0, k, u0, da));
      // Velocities in memory already kicked by tau da: gamma = -1 takes the kick back out.
      EXPECT_NEAR(relaxed_impulse(rate_g, em_g, rate_d, em_d, tau, -1.0, k, u0 + tau * da, da), J,
                  1e-14);
    }
}
