// The mixture-hydrostatic settling column (SettlingMixtureColumn) against independent truths:
// the closed-form equilibrium of a uniform mixture (a Gaussian of scale height H/sqrt(1 + dtg)
// below the dust top, the gas Gaussian's tail above), the weight of the column above every face
// by a midpoint sum, the gas-only Gaussian when the dust vanishes, dust mass conservation, the
// test-particle front (the single-grain ODE) for a trace of dust, and the equal-sub-species test.
// References: Hutchison, Price & Laibe 2018, MNRAS 476, 2186, eqs. (28), (33), §4.1-4.2; Price &
// Laibe 2015, MNRAS 451, 813, §4.5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "multigrain/analytic/settling.hpp"

using namespace multigrain::analytic;

namespace {

SettlingColumnSetup setup_with(std::vector<double> sizes_cm, std::vector<double> dtg,
                               std::size_t nz) {
  SettlingColumnSetup s;
  s.disc.sizes_cm = std::move(sizes_cm);
  s.disc.dtg = std::move(dtg);
  s.nz = nz;
  return s;
}

// Root of a monotone increasing f on [lo, hi] by bisection to round-off.
template <class F>
double bisect(F f, double lo, double hi) {
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// Uniform dust-to-gas ratio s below the dust top: d ln P/dz = -(1 + s) z / H^2, so P = P0
// exp(-k z^2/2H^2), k = 1 + s, up to the top Z, and the pure gas Gaussian P_Z exp((Z^2 -
// z^2)/2H^2) above. The gas masses fix P0 and Z: P0 H sqrt(pi/2k) erf(sqrt(k/2) Z/H) = the gas
// Gaussian's mass below zmax H, and P_Z H sqrt(pi/2) e^{Z^2/2H^2} erfc(Z/(sqrt 2 H)) = its mass
// above. Solved here by bisection; every face must sit where that profile holds its gas mass.
TEST(SettlingMixtureColumn, UniformMixtureIsTheClosedFormEquilibrium) {
  for (double dtg : {0.01, 1.0}) {
    SettlingMixtureColumn c(setup_with({1e-2}, {dtg}, 200));
    const SettlingDisc& d = c.setup().disc;
    const double k = 1 + dtg, H = d.scale_height(), rg0 = d.rho_g0;
    const double below =
        rg0 * H * std::sqrt(std::numbers::pi / 2) * std::erf(d.zmax / std::sqrt(2.0));
    const double above =
        rg0 * H * std::sqrt(std::numbers::pi / 2) * std::erfc(d.zmax / std::sqrt(2.0));
    auto p0_of = [&](double Z) {
      return below / (H * std::sqrt(std::numbers::pi / (2 * k)) * std::erf(std::sqrt(k / 2) * Z));
    };
    auto tail_mass = [&](double Z) {
      const double pz = p0_of(Z) * std::exp(-0.5 * k * Z * Z);
      return pz * H * std::sqrt(std::numbers::pi / 2) * std::exp(0.5 * Z * Z) *
             std::erfc(Z / std::sqrt(2.0));
    };
    const double Z = bisect([&](double z) { return above - tail_mass(z); }, 0.5, d.zmax);
    const double P0 = p0_of(Z);
    EXPECT_NEAR(c.faces().back() / H, Z, 1e-11) << "dtg " << dtg;
    // Every face where the closed-form profile holds the cells' cumulative gas mass.
    double mu = 0, worst = 0;
    for (std::size_t f = 1; f <= c.cells(); ++f) {
      mu += c.gas_mass()[f - 1];
      const double z = bisect(
          [&](double zz) {
            return P0 * H * std::sqrt(std::numbers::pi / (2 * k)) *
                       std::erf(std::sqrt(k / 2) * zz) -
                   mu;
          },
          0.0, 1.01 * Z);
      worst = std::max(worst, std::abs(c.faces()[f] / H - z));
      EXPECT_NEAR(c.gas_density_faces()[f] / (P0 * std::exp(-0.5 * k * z * z)), 1.0, 1e-9);
    }
    EXPECT_LT(worst, 1e-10) << "dtg " << dtg;
    EXPECT_NEAR(c.mixture_density(0.0), k * P0, 1e-12 * k * P0);
    EXPECT_NEAR(c.gas_density(1.5 * Z * H) /
                    (P0 * std::exp(-0.5 * k * Z * Z) * std::exp(0.5 * (Z * Z - 2.25 * Z * Z))),
                1.0, 1e-12);
    // The whole column's mixture mass: the dusty gas times k plus the tail (far above the top).
    EXPECT_NEAR(c.mixture_mass_below(8 * H) / (k * below + above), 1.0, 1e-11);
    EXPECT_NEAR(c.mixture_mass_below(Z * H) / (k * below), 1.0, 1e-12);
    std::printf(
        "dtg %.2f: dust top %.6f H (gas Gaussian's %.1f H), midplane gas density %.6f rho_g0\n",
        dtg, Z, d.zmax, P0 / rg0);
  }
}

// A trace of dust: the column is the gas Gaussian itself, faces on the equal heights.
TEST(SettlingMixtureColumn, ATraceOfDustLeavesTheGasGaussian) {
  SettlingMixtureColumn c(setup_with({1e-2}, {1e-12}, 100));
  const SettlingDisc& d = c.setup().disc;
  for (std::size_t f = 0; f <= c.cells(); ++f)
    EXPECT_NEAR(c.faces()[f] / d.scale_height(), d.zmax * double(f) / 100.0, 1e-11);
  EXPECT_NEAR(c.gas_density(1.3 * d.scale_height()), d.rho_gas(1.3 * d.scale_height()),
              1e-11 * d.rho_g0);
}

// After settling (non-uniform dust): the pressure at every face bears the weight of everything
// above it, P_f = sum over cells above of (1 + sigma_i) dmu_i Omega^2 z_i (midpoint rule) plus
// the tail's weight, which for an isothermal tail equals its base pressure P_top exactly.
TEST(SettlingMixtureColumn, EveryFaceBearsTheWeightAboveIt) {
  SettlingMixtureColumn c(setup_with({1e-2, 0.1}, {0.02, 0.08}, 400));
  const SettlingDisc& d = c.setup().disc;
  c.advance(10 * d.orbit_time());
  const double omega2 = d.omega() * d.omega(), cs2 = d.sound_speed() * d.sound_speed();
  double weight = c.gas_density_faces().back() * cs2, worst = 0;
  for (std::size_t f = c.cells(); f-- > 0;) {
    double sigma = 0;
    for (std::size_t j = 0; j < 2; ++j) sigma += c.eps_cell(j, f);
    sigma = sigma / (1 - sigma);  // eps = sigma/(1 + sigma)
    weight += (1 + sigma) * c.gas_mass()[f] * omega2 * 0.5 * (c.faces()[f] + c.faces()[f + 1]);
    worst = std::max(worst, std::abs(weight / (c.gas_density_faces()[f] * cs2) - 1));
  }
  std::printf("weight above each face against its pressure: worst relative mismatch %.2e\n", worst);
  EXPECT_LT(worst, 2e-5);
  EXPECT_LT(c.eps(1, 0.5 * d.top()), 1e-3 * 0.08);  // the 1 mm grains have left 1.5 H
}

TEST(SettlingMixtureColumn, DustMassPerSpeciesConservedAndNonNegative) {
  SettlingColumnSetup s;  // the default disc: 10 species, MRN
  s.nz = 200;
  SettlingMixtureColumn c(s);
  std::vector<double> mass0;
  for (std::size_t j = 0; j < c.species(); ++j) mass0.push_back(c.dust_mass(j));
  c.advance(15 * s.disc.orbit_time());
  double worst = 0;
  for (std::size_t j = 0; j < c.species(); ++j) {
    worst = std::max(worst, std::abs(c.dust_mass(j) / mass0[j] - 1));
    for (std::size_t i = 0; i < c.cells(); ++i) EXPECT_GE(c.eps_cell(j, i), 0.0);
  }
  std::printf("default disc, 200 cells, 15 orbits: %zu steps, worst mass drift %.2e\n", c.steps(),
              worst);
  EXPECT_LT(worst, 1e-12);
}

// A trace of dust settles as test particles: the front on the single-grain ODE's trajectory
// from the top (the two share nothing but the disc).
TEST(SettlingMixtureColumn, ATraceOfDustFallsOnTheSingleGrainFront) {
  for (double size : {3e-3, 3e-2}) {
    const SettlingColumnSetup s = setup_with({size}, {1e-6}, 400);
    SettlingMixtureColumn c(s);
    const SettlingFront ode(s.disc);
    const double t = 15 * s.disc.orbit_time(), H = s.disc.scale_height();
    c.advance(t);
    const double z_ode = ode.front_height(0, t);
    const double z = c.front(0, z_ode, 0.05 * H);
    const double rel = (z - z_ode) / (s.disc.top() - z_ode);
    std::printf("s = %.0f um: ODE front %.5f H, column front %.5f H: %.3f %% of the fall\n",
                size * 1e4, z_ode / H, z / H, 100 * rel);
    EXPECT_LT(std::abs(rel), 0.003);
  }
}

// Hutchison et al. (2018) §4.1: equal sub-species (same grains, a third of the dust each) give
// the one-species column.
TEST(SettlingMixtureColumn, EqualSubSpeciesSumToTheOneSpeciesSolution) {
  SettlingMixtureColumn one(setup_with({1e-2, 0.1}, {0.02, 0.08}, 200));
  SettlingMixtureColumn split(
      setup_with({1e-2, 0.1, 0.1, 0.1}, {0.02, 0.08 / 3, 0.08 / 3, 0.08 / 3}, 200));
  const double t = 10 * one.setup().disc.orbit_time();
  one.advance(t);
  split.advance(t);
  double worst = 0;
  for (std::size_t i = 0; i < one.cells(); ++i) {
    const double s2 = split.eps_cell(1, i) + split.eps_cell(2, i) + split.eps_cell(3, i);
    EXPECT_NEAR(split.eps_cell(0, i), one.eps_cell(0, i), 5e-9 * 0.02);
    EXPECT_NEAR(s2, one.eps_cell(1, i), 5e-9 * 0.08);
    worst = std::max(worst, std::abs(s2 - one.eps_cell(1, i)) / 0.08);
  }
  // Not to round-off: the heights are Newton's roots (to 1e-15 H), found from sums over three
  // species instead of one, and the steep front turns their last bits into 1e-11-level eps.
  std::printf("sub-species split: worst |sum eps_j - eps| = %.2e of eps0\n", worst);
  for (std::size_t f = 0; f <= one.cells(); ++f)
    EXPECT_NEAR(split.faces()[f], one.faces()[f], 1e-10 * one.faces().back());
}
