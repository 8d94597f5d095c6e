// Dust settling references against independent truths: disc scales (Kepler's third law), the
// MRN split, the single-grain ODE against z0 exp(-tau Omega^2 t) and against the exact implicit
// solution by quadrature, and the multi-species TVA PDE: initial state, dust mass conservation,
// grid convergence against the exact test-particle solution for constant tau and against a fine
// grid (Epstein, backreaction), its front against the ODE front, the equal-sub-species sanity
// test (Hutchison, Price & Laibe 2018, §4.1) and the slowing by backreaction.
// References: Price & Laibe 2015, MNRAS 451, 813, §4.5; Hutchison, Price & Laibe 2018, MNRAS 476,
// 2186, eqs. (28), (33), §4.2.
// Over 400 lines: the settling references build on each other (scales, then the single-grain
// ODE, then the PDE checked against the ODE), and the tests follow that chain in one file.
#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "multigrain/analytic/settling.hpp"
#include "multigrain/common/params.hpp"

#include "test_support.hpp"

using namespace multigrain::analytic;
namespace units = multigrain::analytic::settling_units;

namespace {

constexpr double kYear = 3.15581498e7;  // sidereal year, s

// Disc with the given grain radii (cm) and per-species dust-to-gas ratios.
SettlingDisc disc_with(std::vector<double> sizes_cm, std::vector<double> dtg) {
  SettlingDisc d;
  d.sizes_cm = std::move(sizes_cm);
  d.dtg = std::move(dtg);
  return d;
}

SettlingColumnSetup column_setup(SettlingDisc disc, std::size_t nz) {
  SettlingColumnSetup s;
  s.disc = std::move(disc);
  s.nz = nz;
  return s;
}

// Integral of exp(-u^2/2)/u du over [a, b] (GSL QAGS), the settling time in units of
// 1/(tau0 Omega^2) for Epstein drag in the Gaussian column: with tau(z) = tau0 exp(z^2/2H^2),
// dt = -dz / (tau(z) Omega^2 z) gives t = (1/(tau0 Omega^2)) * int_{z/H}^{z0/H} e^{-u^2/2}/u du.
double settling_integral(double a, double b) {
  gsl_function f;
  f.function = [](double u, void*) { return std::exp(-0.5 * u * u) / u; };
  f.params = nullptr;
  double result = 0, err = 0;
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_integration_qags(&f, a, b, 0, 1e-12, 1000, w, &result, &err);
  gsl_integration_workspace_free(w);
  return result;
}

// Relative L1 distance of two dust-density profiles on nested grids: `coarse` has nz cells,
// `fine` r*nz; fine cells are averaged onto the coarse ones. Normalised by the coarse mass.
double l1_nested(const std::vector<double>& coarse, const std::vector<double>& fine) {
  const std::size_t r = fine.size() / coarse.size();
  double err = 0, norm = 0;
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    double avg = 0;
    for (std::size_t k = 0; k < r; ++k) avg += fine[i * r + k];
    avg /= static_cast<double>(r);
    err += std::abs(coarse[i] - avg);
    norm += std::abs(avg);
  }
  return err / norm;
}

using multigrain::test_support::fitted_order;

}  // namespace

TEST(SettlingDisc, ScalesFollowKeplerAndTheStatedParameters) {
  const SettlingDisc d;
  // Kepler's third law: P = a^1.5 yr for a solar-mass star (a in au): 50^1.5 = 353.553 yr.
  EXPECT_NEAR(d.orbit_time() / kYear, std::pow(50.0, 1.5), 2e-4 * std::pow(50.0, 1.5));
  EXPECT_NEAR(d.scale_height() / units::kAu, 2.5, 1e-12);
  EXPECT_NEAR(d.sound_speed(), d.scale_height() * 2 * std::numbers::pi / d.orbit_time(), 1e-9);
  EXPECT_NEAR(d.thermal_speed() / d.sound_speed(), std::sqrt(8 / std::numbers::pi), 1e-14);
  // 10 sizes, 0.1 µm .. 1 mm, log-spaced: ratio 10^(4/9) between neighbours.
  ASSERT_EQ(d.species(), 10u);
  EXPECT_NEAR(d.sizes_cm.front(), 1e-5, 1e-18);
  EXPECT_NEAR(d.sizes_cm.back(), 0.1, 1e-15);
  // Midplane Stokes number of 1 mm grains: tau Omega = rho_grain s Omega / (rho_g0 v_th).
  const double st = 3.0 * 0.1 * d.omega() / (6e-13 * d.thermal_speed());
  EXPECT_NEAR(d.stopping_time(9, d.rho_gas(0)) * d.omega(), st, 1e-12 * st);
  EXPECT_GT(st, 5e-3);
  EXPECT_LT(st, 2e-2);
}

TEST(SettlingDisc, MrnSplitIsTheBinIntegralOfTheMassSpectrum) {
  // MRN: dn/ds ∝ s^-3.5; mass in a bin [a, b] ∝ int s^3 s^-3.5 ds = 2 (sqrt(b) - sqrt(a)).
  // Log-spaced sizes with ratio q: bin edges at s_j q^(-1/2), s_j q^(1/2).
  const auto s = log_spaced_sizes(1e-5, 0.1, 10);
  const auto dtg = mrn_dust_to_gas(s, 0.01);
  const double q = s[1] / s[0];
  std::vector<double> bin(10);
  double total = 0;
  for (std::size_t j = 0; j < 10; ++j) {
    bin[j] = 2 * (std::sqrt(s[j] * std::sqrt(q)) - std::sqrt(s[j] / std::sqrt(q)));
    total += bin[j];
  }
  double sum = 0;
  for (std::size_t j = 0; j < 10; ++j) {
    EXPECT_NEAR(dtg[j], 0.01 * bin[j] / total, 1e-15);
    sum += dtg[j];
  }
  EXPECT_NEAR(sum, 0.01, 1e-16);
  EXPECT_NEAR(dtg[9] / dtg[0], 100.0, 1e-10);  // (1 mm / 0.1 µm)^0.5
}

TEST(SettlingFront, InitialConditionAndSymmetry) {
  const SettlingFront f{SettlingDisc{}};
  const double top = f.disc().top();
  for (std::size_t j = 0; j < 10; ++j) {
    EXPECT_EQ(f.height(j, 0.3 * top, 0.0), 0.3 * top);
    EXPECT_EQ(f.front_height(j, 0.0), top);
    EXPECT_EQ(f.height(j, 0.0, 1e11), 0.0);
    EXPECT_DOUBLE_EQ(f.height(j, -0.5 * top, 1e11), -f.height(j, 0.5 * top, 1e11));
  }
  const auto table = f.evaluate(0.0, {0.0, 2.5, 7.5});
  EXPECT_EQ(table.names.front(), "x");
  EXPECT_EQ(table.names.back(), "z10");
  EXPECT_DOUBLE_EQ(table.column("z3")[1], 2.5);
}

TEST(SettlingFront, ConstantTauGivesExponentialDecay) {
  SettlingDisc d = disc_with({1e-3, 1e-2, 0.1}, {1e-3, 1e-3, 1e-3});
  const double omega = d.omega();
  d.tau_const = {1e-3 / omega, 0.05 / omega, 0.5 / omega};
  const SettlingFront f(d);
  for (std::size_t j = 0; j < 3; ++j)
    for (double z0 : {0.1 * d.top(), d.top()})
      for (double t : {0.3 * d.orbit_time(), 15 * d.orbit_time()}) {
        const double exact = z0 * std::exp(-d.tau_const[j] * omega * omega * t);
        EXPECT_NEAR(f.height(j, z0, t), exact, 1e-11 * exact) << j << " " << z0 << " " << t;
      }
}

TEST(SettlingFront, EpsteinMatchesTheExactImplicitSolutionByQuadrature) {
  const SettlingDisc d;
  const SettlingFront f(d);
  const double H = d.scale_height(), omega = d.omega();
  double worst = 0;
  for (std::size_t j = 0; j < d.species(); ++j) {
    const double tau0 = d.rho_grain * d.sizes_cm[j] / (d.rho_g0 * d.thermal_speed());
    for (double z0 : {0.2 * H, 1.0 * H, 3.0 * H})
      for (double orbits : {1.0, 15.0}) {
        const double t = orbits * d.orbit_time();
        const double z = f.height(j, z0, t);
        ASSERT_GT(z, 0.0);
        ASSERT_LE(z, z0);
        // Time the exact solution needs to bring the grain from z0 to z, and the height error
        // that the time mismatch corresponds to (|dz/dt| = tau(z) Omega^2 z).
        const double t_exact = settling_integral(z / H, z0 / H) / (tau0 * omega * omega);
        const double speed = tau0 * std::exp(0.5 * (z / H) * (z / H)) * omega * omega * z;
        const double dz = std::abs(t_exact - t) * speed / z0;
        worst = std::max(worst, dz);
        EXPECT_LT(dz, 1e-10) << "species " << j << " z0/H " << z0 / H << " orbits " << orbits;
      }
  }
  std::printf("settling-front ODE vs quadrature: worst height error %.2e z0\n", worst);
  // The 1 mm front after 15 orbits, from the closed form t = (E1(u^2/2) - E1(u0^2/2)) /
  // (2 tau0 Omega^2) solved by bisection: an order-of-magnitude sanity anchor (~0.5 H).
  const double zf = f.front_height(9, 15 * d.orbit_time()) / H;
  EXPECT_GT(zf, 0.4);
  EXPECT_LT(zf, 0.6);
}

// ---------------------------------------------------------------------------------------------
// The TVA PDE.

TEST(SettlingColumn, InitialConditionIsUniformEpsAndExactMass) {
  SettlingColumn c(column_setup(SettlingDisc{}, 100));
  const SettlingDisc& d = c.setup().disc;
  double total = 0;
  for (double v : d.dtg) total += v;
  // Exact gas column mass on [0, zmax H]: rho_g0 sqrt(pi/2) H erf(zmax/sqrt 2).
  const double gas = d.rho_g0 * std::sqrt(std::numbers::pi / 2) * d.scale_height() *
                     std::erf(d.zmax / std::numbers::sqrt2);
  for (std::size_t j = 0; j < d.species(); ++j) {
    const double eps0 = d.dtg[j] / (1 + total);
    EXPECT_NEAR(c.eps_initial(j), eps0, 1e-18);
    for (double z : {0.0, 0.37 * d.top(), d.top(), -0.5 * d.top()})
      EXPECT_NEAR(c.eps(j, z), eps0, 1e-13 * eps0);
    EXPECT_NEAR(c.dust_mass(j), d.dtg[j] * gas, 1e-13 * d.dtg[j] * gas);
    EXPECT_EQ(c.front(j), d.top());
  }
  const auto table = c.evaluate(0.0, {0.0, 7.5});
  EXPECT_EQ(table.names.back(), "eps10");
  EXPECT_THROW(static_cast<void>(c.eps(0, 1.01 * d.top())), multigrain::ParameterError);
}

// Shared default run: 10 species, nz = 400, 15 orbits (the `multigrain analytic settling`
// defaults).
class SettlingDefault : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    column_ = new SettlingColumn(column_setup(SettlingDisc{}, 400));
    for (std::size_t j = 0; j < column_->species(); ++j) mass0_.push_back(column_->dust_mass(j));
    const auto start = std::chrono::steady_clock::now();
    column_->advance(15 * column_->setup().disc.orbit_time());
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  static void TearDownTestSuite() { delete column_; }
  static SettlingColumn* column_;
  static std::vector<double> mass0_;
  static double seconds_;
};
SettlingColumn* SettlingDefault::column_ = nullptr;
std::vector<double> SettlingDefault::mass0_;
double SettlingDefault::seconds_ = 0;

TEST_F(SettlingDefault, DustMassPerSpeciesConservedTo1e12) {
  double worst = 0;
  for (std::size_t j = 0; j < column_->species(); ++j) {
    const double drift = std::abs(column_->dust_mass(j) / mass0_[j] - 1);
    worst = std::max(worst, drift);
    EXPECT_LT(drift, 1e-12) << "species " << j;
    for (double v : column_->rho_dust(j)) EXPECT_GE(v, 0.0);
  }
  std::printf("default 10-species run: %.2f s, %zu steps, worst relative mass drift %.2e\n",
              seconds_, column_->steps(), worst);
}

TEST_F(SettlingDefault, FrontsOrderedBySizeAndBelowTheOdeFrontsOfTheTestParticleLimit) {
  // Larger grains settle faster; backreaction (t~_s < tau) and Epstein with the total density
  // only slow them, so every PDE front lies at or above (within a cell) the ODE front.
  const SettlingFront ode(column_->setup().disc);
  const double t = column_->time(), top = column_->setup().disc.top();
  for (std::size_t j = 0; j + 1 < column_->species(); ++j)
    EXPECT_GE(column_->front(j), column_->front(j + 1));
  for (std::size_t j = 0; j < column_->species(); ++j) {
    const double zf = ode.front_height(j, t);
    EXPECT_GT(column_->front(j), zf - 1.5 * column_->dz()) << "species " << j;
    EXPECT_LT(column_->front(j), top + 1e-9 * top);
  }
  EXPECT_LT(column_->front(9), 0.3 * top);  // the 1 mm grains have settled far
}

// Constant tau, tiny dust-to-gas ratio (test-particle limit, backreaction ~1e-6): the PDE is
// linear advection with w = -tau Omega^2 z, whose exact solution carries rho_d along
// z = z0 exp(-k t), k = tau Omega^2: rho_d(z, t) = dtg rho_g(z e^{kt}) e^{kt} for
// z <= zmax H e^{-kt}, else 0 — a moving discontinuity. Exact cell averages by erf.
TEST(SettlingColumn, ConvergesToTheExactConstantTauSolutionAtOrderAbove0p8) {
  std::vector<double> nzs{50, 100, 200, 400}, errors;
  for (double nzd : nzs) {
    const auto nz = static_cast<std::size_t>(nzd);
    SettlingDisc d = disc_with({0.1}, {1e-6});
    const double omega = d.omega();
    d.tau_const = {0.01 / omega};
    SettlingColumn c(column_setup(d, nz));
    const double k = d.tau_const[0] * omega * omega, t = 1.0 / k;  // front to zmax/e
    c.advance(t);
    const double H = d.scale_height(), e = std::exp(k * t), zf = d.top() / e;
    std::vector<double> exact(nz);
    for (std::size_t i = 0; i < nz; ++i) {
      const double a = c.dz() * static_cast<double>(i);
      const double b = std::min(a + c.dz(), zf);
      exact[i] = b <= a ? 0.0
                        : d.dtg[0] * d.rho_g0 * std::sqrt(std::numbers::pi / 2) * H *
                              (std::erf(b * e / (std::numbers::sqrt2 * H)) -
                               std::erf(a * e / (std::numbers::sqrt2 * H))) /
                              c.dz();
    }
    errors.push_back(l1_nested(exact, c.rho_dust(0)));
  }
  const double order = fitted_order(nzs, errors);
  std::printf("constant-tau L1 errors (nz 50..400): %.3e %.3e %.3e %.3e, fitted order %.2f\n",
              errors[0], errors[1], errors[2], errors[3], order);
  EXPECT_GT(order, 0.8);
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(SettlingColumn, ConstantTauFrontIsAtTheExactCharacteristic) {
  // Same exact solution: the dust edge is the characteristic from the top, zmax H e^{-kt}. The
  // dust behind it has been diluted in eps (it sits in denser gas), so the front is located at
  // 1% of the initial eps (see SettlingColumn::front).
  SettlingDisc d = disc_with({0.1}, {1e-6});
  const double omega = d.omega();
  d.tau_const = {0.01 / omega};
  SettlingColumn c(column_setup(d, 400));
  const double k = d.tau_const[0] * omega * omega, H = d.scale_height();
  for (double kt : {0.25, 1.0}) {
    c.advance(kt / k);
    const double exact = d.top() * std::exp(-kt);
    // Exact eps just behind the front relative to eps0: e^{kt} rho_g(zmax H) / rho_g(front).
    const double behind =
        std::exp(kt) * std::exp(-0.5 * (d.top() * d.top() - exact * exact) / (H * H));
    EXPECT_NEAR(c.front(0, 0.5 * behind), exact, 2 * c.dz()) << "k t = " << kt;
    std::printf(
        "constant tau, k t = %.2f: front at half the jump %.4f H, exact %.4f H (%.2f cells)\n", kt,
        c.front(0, 0.5 * behind) / H, exact / H, (c.front(0, 0.5 * behind) - exact) / c.dz());
  }
}

// At t = 0 every eps_j is uniform, so eq. (28) with (33) and Epstein drag with the total density
// (tau_j = a_j / rho, a_j = rho_grain s_j / v_th) gives F_j = eps_j t~_s,j dP/dz =
// -eps_j (a_j - sum_k eps_k a_k) (1 - eps) Omega^2 z, using rho_g / rho = 1 - eps: a flux linear
// in z, hence d rho_dj/dt = eps_j (a_j - sum_k eps_k a_k) (1 - eps) Omega^2 uniformly inside the
// column. With much dust the small grains get t~_s < 0 and are pushed upwards (the rate is
// negative): the upwinding must follow the sign of w_j.
TEST(SettlingColumn, InitialRateMatchesEq28With33IncludingNegativeStoppingTimes) {
  SettlingDisc d = disc_with({1e-4, 1e-2, 0.1}, {0.01, 0.1, 0.4});
  SettlingColumn c(column_setup(d, 400));
  const std::size_t nz = c.cells(), n = c.species();
  std::vector<double> y, dydt(n * nz);
  for (std::size_t j = 0; j < n; ++j) {
    const auto r = c.rho_dust(j);
    y.insert(y.end(), r.begin(), r.end());
  }
  c.rhs(y.data(), dydt.data());
  double eps = 0, sum = 0;
  std::vector<double> a(n);
  for (std::size_t j = 0; j < n; ++j) {
    a[j] = d.rho_grain * d.sizes_cm[j] / d.thermal_speed();
    eps += c.eps_initial(j);
    sum += c.eps_initial(j) * a[j];
  }
  const double omega2 = d.omega() * d.omega();
  for (std::size_t j = 0; j < n; ++j) {
    const double exact = c.eps_initial(j) * (a[j] - sum) * (1 - eps) * omega2;
    if (j == 0) {
      EXPECT_LT(exact, 0.0);  // 1 µm grains lifted by the backreaction
    }
    for (std::size_t i = 0; i + 2 < nz; i += 7)
      EXPECT_NEAR(dydt[j * nz + i], exact, 1e-3 * std::abs(exact))
          << "species " << j << " cell " << i;
  }
}

// Fine-grid convergence with Epstein drag and backreaction (3 species, 10 µm..1 mm, MRN, dtg
// 0.01, 15 orbits): Cauchy differences d(N) = |eps(N) - eps(2N)|_1 / |eps|_1 for N = 50..800,
// which shrink at the order of the error itself; the order is fitted over N = 100..800. The
// settling fronts are discontinuities carried by the flow (contacts), for which a limited
// second-order scheme converges in L1 at an order between about 2/3 and 1: measured 0.66-0.80
// over N = 100..800 (0.98 over N = 50..400 for the constant-tau case above).
TEST(SettlingColumn, EpsteinBackreactionCauchyConvergenceOrderAbove0p6) {
  SettlingDisc d;
  d.sizes_cm = log_spaced_sizes(1e-3, 0.1, 3);
  d.dtg = mrn_dust_to_gas(d.sizes_cm, 0.01);
  const double t = 15 * d.orbit_time();
  std::vector<std::vector<double>> eps;  // species-major cell values per resolution
  const std::vector<double> nzs{50, 100, 200, 400, 800, 1600};
  for (double nzd : nzs) {
    SettlingColumn c(column_setup(d, static_cast<std::size_t>(nzd)));
    c.advance(t);
    std::vector<double> e;
    for (std::size_t j = 0; j < c.species(); ++j)
      for (std::size_t i = 0; i < c.cells(); ++i) e.push_back(c.eps_cell(j, i));
    eps.push_back(std::move(e));
  }
  for (std::size_t j = 0; j < d.species(); ++j) {
    std::vector<double> diff;
    for (std::size_t k = 0; k + 1 < nzs.size(); ++k) {
      const auto nz = static_cast<std::size_t>(nzs[k]);
      const std::vector<double> coarse(eps[k].begin() + static_cast<std::ptrdiff_t>(j * nz),
                                       eps[k].begin() + static_cast<std::ptrdiff_t>((j + 1) * nz));
      const std::vector<double> fine(
          eps[k + 1].begin() + static_cast<std::ptrdiff_t>(2 * j * nz),
          eps[k + 1].begin() + static_cast<std::ptrdiff_t>(2 * (j + 1) * nz));
      diff.push_back(l1_nested(coarse, fine));
    }
    const double order = fitted_order({100, 200, 400, 800}, {diff[1], diff[2], diff[3], diff[4]});
    std::printf(
        "species %zu (s = %.0f um): d(N) N=50..800: %.3e %.3e %.3e %.3e %.3e, fitted "
        "order (100..800) %.2f\n",
        j, d.sizes_cm[j] / units::kMicron, diff[0], diff[1], diff[2], diff[3], diff[4], order);
    EXPECT_GT(order, 0.6) << "species " << j;
    EXPECT_LT(diff[3], 1.5e-2) << "species " << j;  // N = 400
  }
}

// One species, dtg 1e-4 (backreaction negligible): the PDE front (half the initial eps) must sit
// on the settling-front ODE trajectory from the top of the column.
class SettlingFrontMatch : public ::testing::TestWithParam<double> {};

TEST_P(SettlingFrontMatch, PdeFrontOnOdeFrontWithin2PercentOfTravelAt400Cells) {
  const SettlingDisc d = disc_with({GetParam()}, {1e-4});
  SettlingColumn c(column_setup(d, 400));
  const SettlingFront ode(d);
  for (double orbits : {5.0, 15.0}) {
    const double t = orbits * d.orbit_time();
    c.advance(t);
    const double z_ode = ode.front_height(0, t), z_pde = c.front(0);
    const double travel = d.top() - z_ode;
    const double mismatch = (z_pde - z_ode) / travel;
    std::printf(
        "s = %.0f um, %.0f orbits: ODE front %.4f H, PDE front %.4f H, mismatch %.2f%% of "
        "the travel (%.2f cells)\n",
        GetParam() / units::kMicron, orbits, z_ode / d.scale_height(), z_pde / d.scale_height(),
        100 * mismatch, (z_pde - z_ode) / c.dz());
    EXPECT_LT(std::abs(mismatch), 0.02);
  }
}

std::string size_name(const ::testing::TestParamInfo<double>& p) {
  return "s" + std::to_string(std::lround(p.param / units::kMicron)) + "um";
}
INSTANTIATE_TEST_SUITE_P(Sizes, SettlingFrontMatch, ::testing::Values(1e-2, 3e-2, 0.1), size_name);

// Hutchison et al. (2018) §4.1 sanity test: splitting a species into N equal sub-species (same
// grains, dtg/N each) must give back the one-species solution, with backreaction on.
TEST(SettlingColumn, EqualSubSpeciesSumToTheOneSpeciesSolution) {
  SettlingColumn one(column_setup(disc_with({1e-2, 0.1}, {0.02, 0.08}), 200));
  SettlingColumn split(
      column_setup(disc_with({1e-2, 0.1, 0.1, 0.1}, {0.02, 0.08 / 3, 0.08 / 3, 0.08 / 3}), 200));
  const double t = 15 * one.setup().disc.orbit_time();
  one.advance(t);
  split.advance(t);
  double worst = 0;
  for (std::size_t i = 0; i < one.cells(); ++i) {
    const double e1 = one.eps_cell(0, i), e2 = one.eps_cell(1, i);
    const double s2 = split.eps_cell(1, i) + split.eps_cell(2, i) + split.eps_cell(3, i);
    EXPECT_NEAR(split.eps_cell(0, i), e1, 1e-10 * 0.02);
    EXPECT_NEAR(s2, e2, 1e-10 * 0.08);
    EXPECT_NEAR(split.eps_cell(1, i), split.eps_cell(3, i), 1e-12 * 0.08);
    worst = std::max(worst, std::abs(s2 - e2) / 0.08);
  }
  EXPECT_LT(one.front(1), 0.5 * one.setup().disc.top());  // it did settle
  std::printf("sub-species split: worst |sum eps_j - eps| = %.2e (relative to eps0)\n", worst);
}

// Backreaction: with much dust t~_s = tau (1 - eps) < tau and Epstein drag with the total
// density shortens tau further, so a dust-rich column settles more slowly.
TEST(SettlingColumn, BackreactionSlowsSettling) {
  auto run = [](double dtg) {
    SettlingColumn c(column_setup(disc_with({0.1}, {dtg}), 200));
    c.advance(5 * c.setup().disc.orbit_time());
    double zm = 0, m = 0;
    const auto r = c.rho_dust(0);
    for (std::size_t i = 0; i < c.cells(); ++i) {
      zm += r[i] * c.centres()[i];
      m += r[i];
    }
    return std::pair{c.front(0), zm / m};
  };
  const auto light = run(1e-4), heavy = run(1.0);
  const SettlingColumn ref(column_setup(disc_with({0.1}, {1.0}), 200));
  std::printf(
      "1 mm, 5 orbits: front %.3f H (dtg 1e-4) vs %.3f H (dtg 1); mean height %.3f vs "
      "%.3f H\n",
      light.first / ref.setup().disc.scale_height(), heavy.first / ref.setup().disc.scale_height(),
      light.second / ref.setup().disc.scale_height(),
      heavy.second / ref.setup().disc.scale_height());
  EXPECT_GT(heavy.first, light.first + 10 * ref.dz());
  EXPECT_GT(heavy.second, light.second);
}
