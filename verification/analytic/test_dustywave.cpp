// DUSTYWAVE exact solution against independent truths: the roots of the dispersion relation (8),
// the decoupled and perfectly coupled limits, the one-species reduction of N equal sub-species,
// the initial condition, and the linearised PDEs themselves (differentiated numerically).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multigrain/analytic/dustywave.hpp"
#include "multigrain/analytic/soundwave.hpp"
#include "multigrain/common/params.hpp"

using namespace multigrain::analytic;

namespace {

double max_rel_root_mismatch(const DustyWave& wave, double K) {
  const auto roots = dustywave_dispersion_roots(1, 1, 1, K, wave.wavenumber());
  const Eigen::VectorXcd omega = wave.frequencies();
  double worst = 0.0;
  for (const auto& r : roots) {
    double best = INFINITY;
    for (Eigen::Index i = 0; i < omega.size(); ++i)
      best = std::min(best, std::abs(omega(i) - r) / std::abs(r));
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST(DustyWave, DispersionRootsOfPaperExample) {
  // physics.md §1: rho_g = rho_d = cs = 1, k = 2 pi, K = 1000.
  const auto roots = dustywave_dispersion_roots(1, 1, 1, 1000, 2 * std::numbers::pi);
  int waves = 0, damped = 0;
  for (const auto& r : roots) {
    if (std::abs(r.real()) > 1) {
      EXPECT_NEAR(std::abs(r.real()), 4.44289, 1e-5);
      EXPECT_NEAR(r.imag(), -4.9348e-3, 1e-7);
      ++waves;
    } else {
      EXPECT_NEAR(r.imag(), -1999.99, 1e-2);
      ++damped;
    }
  }
  EXPECT_EQ(waves, 2);
  EXPECT_EQ(damped, 1);
}

class DustyWaveEigen : public ::testing::TestWithParam<double> {};

TEST_P(DustyWaveEigen, EigenvaluesAreRootsOfDispersionRelationTo1em9) {
  DustyWaveSetup s;
  s.K = {GetParam()};
  DustyWave wave(s);
  EXPECT_LT(max_rel_root_mismatch(wave, GetParam()), 1e-9) << "K = " << GetParam();
}
INSTANTIATE_TEST_SUITE_P(KFrom1em3To1e6, DustyWaveEigen,
                         ::testing::Values(1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6));

TEST(DustyWave, InitialConditionReproduced) {
  DustyWaveSetup s;
  s.rho_d = {0.3, 0.7};
  s.K = {10, 500};
  DustyWave wave(s);
  std::vector<double> x{0.0, 0.1, 0.37, 0.5, 0.9};
  const auto t = wave.evaluate(0.0, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double sn = std::sin(2 * std::numbers::pi * x[i]);
    EXPECT_NEAR(t.column("rho_g")[i], 1 + 1e-4 * sn, 1e-15);
    EXPECT_NEAR(t.column("v_g")[i], 1e-4 * sn, 1e-18);
    EXPECT_NEAR(t.column("rho_d1")[i], 0.3 * (1 + 1e-4 * sn), 1e-15);
    EXPECT_NEAR(t.column("v_d2")[i], 1e-4 * sn, 1e-18);
  }
}

TEST(DustyWave, NoDragGivesGasSoundWaveAtCs) {
  // K = 0: the gas is an ordinary sound wave; with v = A cs sin kx it travels right at cs.
  DustyWaveSetup s;
  s.K = {0.0};
  DustyWave wave(s);
  std::vector<double> x{0.05, 0.3, 0.55, 0.8};
  const double t = 0.37;
  const auto tab = wave.evaluate(t, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ph = std::sin(2 * std::numbers::pi * (x[i] - t));
    EXPECT_NEAR(tab.column("rho_g")[i] - 1, 1e-4 * ph, 1e-15);
    EXPECT_NEAR(tab.column("v_g")[i], 1e-4 * ph, 1e-15);
  }
}

TEST(DustyWave, StrongDragGivesWaveAtModifiedSoundSpeed) {
  // ts -> 0: the mixture carries a wave at ct = cs (1 + rho_d/rho_g)^(-1/2); initial velocity
  // amplitude ct A makes it a single right-going wave. Corrections are O(k ct ts) ~ 2e-8 here
  // (K = 1e8: the stiffest drag the exact solution takes, 3e7 times k cs).
  DustyWaveSetup s;
  s.K = {1e8};
  const double ct = 1.0 / std::sqrt(2.0);
  s.vfac = ct;
  DustyWave wave(s);
  std::vector<double> x{0.1, 0.4, 0.7};
  const double t = 0.6;
  const auto tab = wave.evaluate(t, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ph = std::sin(2 * std::numbers::pi * (x[i] - ct * t));
    EXPECT_NEAR(tab.column("rho_g")[i] - 1, 1e-4 * ph, 1e-11);
    EXPECT_NEAR(tab.column("v_d")[i], 1e-4 * ct * ph, 1e-11);
  }
}

TEST(DustyWave, EqualSubSpeciesGiveOneSpeciesGasSolutionTo1em10) {
  DustyWaveSetup one;
  one.K = {1000};
  const int N = 10;
  DustyWaveSetup many = one;
  many.rho_d.assign(N, 1.0 / N);
  many.K.assign(N, 1000.0 / N);
  std::vector<double> x;
  for (int i = 0; i < 50; ++i) x.push_back(i / 50.0);
  for (double t : {0.1, 0.5, 1.3}) {
    const auto a = DustyWave(one).evaluate(t, x);
    const auto b = DustyWave(many).evaluate(t, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      // Relative to the perturbation amplitude (the background would hide any error).
      EXPECT_NEAR(a.column("rho_g")[i], b.column("rho_g")[i], 1e-10 * 1e-4);
      EXPECT_NEAR(a.column("v_g")[i], b.column("v_g")[i], 1e-10 * 1e-4);
      double rd = 0;
      for (int j = 0; j < N; ++j) rd += b.columns[3 + 2 * j][i];
      EXPECT_NEAR(a.column("rho_d")[i], rd, 1e-10 * 1e-4);
    }
  }
}

class DustyWavePde : public ::testing::TestWithParam<bool> {};

TEST_P(DustyWavePde, SatisfiesLinearisedEquations) {
  // Differentiate the solution numerically (central differences) and check (1)-(4) (and the
  // adiabatic energy equation through u_g) at several points, relative to the term sizes.
  DustyWaveSetup s;
  s.adiabatic = GetParam();
  s.rho_d = {0.5, 2.0};
  s.K = {3.0, 40.0};
  DustyWave wave(s);
  const double t = 0.3, h = 1e-4;
  const std::vector<double> x{0.13, 0.42, 0.77};
  auto at = [&](double tt, double dx) {
    std::vector<double> xs;
    for (double xi : x) xs.push_back(xi + dx);
    return wave.evaluate(tt, xs);
  };
  const auto c = at(t, 0), tp = at(t + h, 0), tm = at(t - h, 0), xp = at(t, h), xm = at(t, -h);
  auto dt = [&](const char* f, std::size_t i) {
    return (tp.column(f)[i] - tm.column(f)[i]) / (2 * h);
  };
  auto dx = [&](const char* f, std::size_t i) {
    return (xp.column(f)[i] - xm.column(f)[i]) / (2 * h);
  };
  const double tol = 1e-6 * 1e-4 * 2 * std::numbers::pi * 40;  // FD error << this
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(dt("rho_g", i), -s.rho_g * dx("v_g", i), tol);
    const char* rho_d[] = {"rho_d1", "rho_d2"};
    const char* v_d[] = {"v_d1", "v_d2"};
    double drag_on_gas = 0;
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(dt(rho_d[j], i), -s.rho_d[j] * dx(v_d[j], i), tol);
      const double rel = c.column(v_d[j])[i] - c.column("v_g")[i];
      EXPECT_NEAR(dt(v_d[j], i), -s.K[j] / s.rho_d[j] * rel, tol);
      drag_on_gas += s.K[j] / s.rho_g * rel;
    }
    double grad_p;
    if (s.adiabatic) {
      const double g = s.gamma;  // P = (g-1) rho u, linearised
      const double u0 = 1.0 / (g * (g - 1));
      grad_p = (g - 1) * (u0 * dx("rho_g", i) + s.rho_g * dx("u_g", i));
      EXPECT_NEAR(dt("u_g", i), -(g - 1) * u0 * dx("v_g", i), tol);
    } else {
      grad_p = dx("rho_g", i);
    }
    EXPECT_NEAR(dt("v_g", i), -grad_p / s.rho_g + drag_on_gas, tol);
  }
}
INSTANTIATE_TEST_SUITE_P(IsothermalAndAdiabatic, DustyWavePde, ::testing::Bool());

TEST(DustyWave, EvaluateIntoReusedTableEqualsFreshEvaluation) {
  DustyWaveSetup s;
  s.rho_d = {0.4, 0.6};
  s.K = {5, 50};
  const DustyWave wave(s);
  const std::vector<double> x{0.0, 0.2, 0.7};
  multigrain::Table reused;
  wave.evaluate_into(0.3, x, reused);  // allocate at another time, then overwrite
  wave.evaluate_into(1.1, x, reused);
  const auto fresh = wave.evaluate(1.1, x);
  EXPECT_EQ(reused.names, fresh.names);
  EXPECT_EQ(reused.columns, fresh.columns);
  // A table of another shape is rebuilt, not partially overwritten.
  multigrain::Table other;
  DustyWave(DustyWaveSetup{}).evaluate_into(0.0, std::vector<double>{0.5}, other);
  wave.evaluate_into(1.1, x, other);
  EXPECT_EQ(other.columns, fresh.columns);
}

TEST(DustyWave, FourSpeciesModeOfBenitezLlambay2019) {
  // Benitez-Llambay, Krapp & Pessah 2019 (ApJS 241, 25), Table 2: gas and four dust species,
  // rho_g = c_s = 1, k = 2 pi, rho_d = (0.1, 0.233333, 0.366667, 0.5) and stopping times
  // tau = (0.1, 0.215443, 0.464159, 1); their eigenmode has the growth-free frequency
  // 0.912414 - 5.493800 i (damping rate 0.912414, angular frequency 5.493800) and, normalised to
  // delta rho_g = 1, delta v_g = -0.874365 - 0.145215 i. The published digits are 6-place.
  DustyWaveSetup s;
  s.rho_d = {0.1, 0.233333, 0.366667, 0.5};
  const double tau[] = {0.1, 0.215443, 0.464159, 1.0};
  s.K.clear();
  for (std::size_t j = 0; j < 4; ++j) s.K.push_back(s.rho_d[j] / tau[j]);
  DustyWave wave(s);
  // Our perturbations go as exp(i(kx - omega t)): omega = +-5.493800 - 0.912414 i.
  const Eigen::VectorXcd omega = wave.frequencies();
  double best = INFINITY;
  for (Eigen::Index i = 0; i < omega.size(); ++i)
    best = std::min(best, std::abs(std::complex<double>(std::abs(omega(i).real()), omega(i).imag()) -
                                   std::complex<double>(5.493800, -0.912414)));
  EXPECT_LT(best, 2e-6);
  // The eigenvector of that mode: delta v_g / delta rho_g, in magnitude (the sign of its phase
  // depends on the travelling direction and the e^{+-i omega t} convention).
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(wave.matrix());
  double ratio_error = INFINITY;
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) {
    const auto lambda = eig.eigenvalues()(i);
    if (std::abs(std::abs(lambda.imag()) - 5.493800) > 1e-4) continue;
    const auto vec = eig.eigenvectors().col(i);
    const auto ratio = vec(wave.v_g_index()) / vec(wave.rho_g_index());
    ratio_error = std::min(ratio_error, std::abs(std::abs(ratio) -
                                                 std::abs(std::complex<double>(-0.874365, -0.145215))));
  }
  EXPECT_LT(ratio_error, 2e-6);
}

// t -> inf: every moving mode decays and the dust keeps a stationary density, the projection of
// the start on A's null space, c cos kx with c = -k rho_d^2 A vfac cs / K (left null vector
// (1, 0, -rho_g/rho_d, i k rho_g rho_d/K) of the one-species matrix). At t = 1e300 scaling
// and squaring had lost it and printed the background.
TEST(DustyWave, LongTimeLimitIsTheStationaryDustDensity) {
  DustyWaveSetup s;
  s.K = {1000.0};
  const DustyWave wave(s);
  const double k = 2 * std::numbers::pi, c = -k * 1.0 * 1e-4 * 1.0 / 1000.0;
  const std::vector<double> x{0.0, 0.1, 0.3, 0.6};
  for (double t : {1e4, 1e6, 1e300}) {
    const auto tab = wave.evaluate(t, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      // To a few ulps of the background 1 (2.2e-16 each) that the perturbation rides on.
      EXPECT_NEAR(tab.column("rho_d")[i] - 1.0, c * std::cos(k * x[i]), 5e-16) << "t " << t;
      EXPECT_NEAR(tab.column("rho_g")[i], 1.0, 1e-16) << "t " << t;
      EXPECT_NEAR(tab.column("v_g")[i], 0.0, 1e-16) << "t " << t;
      EXPECT_NEAR(tab.column("v_d")[i], 0.0, 1e-16) << "t " << t;
    }
  }
}

// K = 0: the dust streams freely, rho_d = rho_d0 (1 + A sin kx) - rho_d0 A vfac cs k t cos kx,
// until that perturbation reaches its background (the density would go negative): refused then,
// as is an undamped phase past double precision.
TEST(DustyWave, FreeStreamingDustIsExactUntilTheLinearisationFails) {
  DustyWaveSetup s;
  s.K = {0.0};
  const DustyWave wave(s);
  const double k = 2 * std::numbers::pi;
  const std::vector<double> x{0.0, 0.2, 0.45};
  const auto tab = wave.evaluate(10.0, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double expected = 1.0 + 1e-4 * std::sin(k * x[i]) - 1e-4 * k * 10.0 * std::cos(k * x[i]);
    EXPECT_NEAR(tab.column("rho_d")[i], expected, 1e-14);
    EXPECT_NEAR(tab.column("v_d")[i], 1e-4 * std::sin(k * x[i]), 1e-17);
  }
  EXPECT_THROW(wave.evaluate(1e4, x), multigrain::ParameterError);    // 6.3 of the background
  EXPECT_THROW(wave.evaluate(1e300, x), multigrain::ParameterError);  // phase 6e300 rad
}

// A drag rate past 1e8 k cs is refused: K = 1e15 had printed a wave 5 % off, K = 1e25 none.
TEST(DustyWave, DragTooStiffForTheMatrixExponentialIsRefused) {
  for (double K : {1e9, 1e15, 1e300}) {
    DustyWaveSetup s;
    s.K = {K};
    EXPECT_THROW(DustyWave{s}, multigrain::ParameterError) << "K " << K;
  }
  // A little dust is as stiff (its stopping time is rho_d/K), and refused unless it is a trace
  // (rho_d <= 1e-10 rho_g: solved apart, below).
  DustyWaveSetup little;
  little.rho_d = {1e-9};
  EXPECT_THROW(DustyWave{little}, multigrain::ParameterError);
  little.rho_d = {1e-300};
  EXPECT_NO_THROW(DustyWave{little});
}

// eps -> 0 with a stiff drag: a trace of 1e-12 at K = 1e3 (drag rate 1e15) is solved apart,
// driven by the gas and without backreaction. The gas is then the dust-free sound wave (the
// SoundWave class: an independent formula) and the trace moves with it, to O(t_s k cs) = 6e-12.
// Through exp(A t) of the whole system the gas had been 0.7 % of its wave off.
TEST(DustyWave, StiffTraceDustRidesOnTheDustFreeSoundWave) {
  DustyWaveSetup s;
  s.rho_d = {1e-12};
  s.K = {1e3};
  const DustyWave wave(s);
  const SoundWave gas(SoundWaveSetup{});
  const std::vector<double> x{0.05, 0.3, 0.77};
  for (double t : {0.0, 0.37, 2.5}) {
    const auto dusty = wave.evaluate(t, x);
    const auto free = gas.evaluate(t, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(dusty.column("rho_g")[i], free.column("rho_g")[i], 1e-15) << t;
      EXPECT_NEAR(dusty.column("v_g")[i], free.column("v_g")[i], 1e-15) << t;
      EXPECT_NEAR(dusty.column("v_d")[i], free.column("v_g")[i], 1e-4 * 1e-11) << t;
      EXPECT_NEAR(dusty.column("rho_d")[i] / 1e-12, free.column("rho_g")[i], 1e-4 * 1e-11) << t;
    }
  }
}
