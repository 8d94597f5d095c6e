// The settling-column diagnostics against truths built by hand: a front between particles on a
// linear ramp (linear interpolation is exact there), the lateral profile of a sharp step (its
// half-height crossing sits at the step by the kernel's symmetry) and of a linear profile
// (reproduced by a symmetric kernel's weighted mean), the spacing of a uniform lattice, the
// dust share above a height by hand, and the TVA validity height of the balanced column against
// the closed form of a Gaussian of scale height H/sqrt(1 + dtg).
#include <gtest/gtest.h>

#include <cmath>

#include "multigrain/analytic/settling.hpp"
#include "multigrain/scenes/settling_diagnostics.hpp"

namespace {

using multigrain::solver::Snapshot;
namespace sc = multigrain::scenes;

/// A 1D column of 2 n particles at z = +-(k + 1/2) dz, unit density per spacing, with one
/// species eps(z) given.
template <class Eps>
Snapshot column_1d(int n, double dz, Eps eps) {
  Snapshot s;
  s.dim = 1;
  s.eps.resize(1);
  for (int side : {1, -1})
    for (int k = 0; k < n; ++k) {
      const double z = side * (k + 0.5) * dz;
      s.x[0].push_back(z);
      s.m.push_back(dz);
      s.rho.push_back(1.0);
      s.h.push_back(1.2 * dz);
      s.eps[0].push_back(eps(z));
    }
  return s;
}

TEST(SettlingFront1D, IsTheLinearCrossingOnEachSideAveraged) {
  // Upper side: eps = 1 - z, half at z = 0.5; lower side: eps = 1 - |z|/0.6, half at 0.3.
  const Snapshot s = column_1d(10, 0.1, [](double z) {
    return z > 0 ? std::max(0.0, 1 - z) : std::max(0.0, 1 - std::abs(z) / 0.6);
  });
  const sc::ColumnFront f = sc::column_front_1d(s, 0, 0, 0.5, 1.0, 0.9);
  EXPECT_NEAR(f.height, 0.5 * (0.5 + 0.3), 1e-12);
  EXPECT_TRUE(f.resolved);
}

TEST(SettlingFront1D, IsUnresolvedAtTheTopWhileTheTopParticleKeepsItsDust) {
  const Snapshot s = column_1d(10, 0.1, [](double) { return 1.0; });
  const sc::ColumnFront f = sc::column_front_1d(s, 0, 0, 0.5, 1.0, 0.9);
  EXPECT_FALSE(f.resolved);
  EXPECT_DOUBLE_EQ(f.height, 0.95);  // the top particle's height
}

TEST(SettlingFront1D, SkipsTheGasTailAboveTheDust) {
  // Particles above 0.72 never carried dust: the front is the ramp's crossing below them.
  const Snapshot s = column_1d(10, 0.1, [](double z) {
    return std::abs(z) > 0.72 ? 0.0 : std::max(0.0, 1 - std::abs(z) / 0.8);
  });
  const sc::ColumnFront f = sc::column_front_1d(s, 0, 0, 0.5, 0.72, 0.6);
  EXPECT_NEAR(f.height, 0.4, 1e-12);
  EXPECT_TRUE(f.resolved);
}

TEST(LateralProfile, PutsTheHalfCrossingOfAStepAtTheStepAndReproducesALinearProfile) {
  // A step at z0 = 0.5 halfway between particles: by the kernel's symmetry the averaged profile
  // crosses 1/2 at z0 (to the grid's linear interpolation).
  const double dz = 0.01;
  const Snapshot step = column_1d(100, dz, [](double z) { return std::abs(z) < 0.5 ? 1.0 : 0.0; });
  const sc::LateralProfile p = sc::lateral_dust_profile(step, 0);
  const auto [front, found] = p.front(0, 0.5);
  EXPECT_TRUE(found);
  EXPECT_NEAR(front, 0.5, 0.01 * dz);
  // A linear eps: a symmetric kernel's mean of a linear function on a uniform lattice is the
  // function itself, away from the midplane fold and the top.
  const Snapshot ramp = column_1d(100, dz, [](double z) { return 0.2 + 0.3 * std::abs(z); });
  const sc::LateralProfile q = sc::lateral_dust_profile(ramp, 0);
  for (double z : {0.1, 0.37, 0.5, 0.83}) EXPECT_NEAR(q.at(0, z), 0.2 + 0.3 * z, 1e-12) << z;
}

TEST(SettlingSpacing, IsTheLatticeSpacingAndTheDustShareIsCountedByMass) {
  const Snapshot s = column_1d(20, 0.05, [](double z) { return std::abs(z) > 0.5 ? 0.01 : 0.03; });
  EXPECT_NEAR(sc::spacing_at(s, 0, 0.3, 0.0), 0.05, 1e-15);
  // 2 x 10 particles above 0.5 at 0.01 against 2 x 10 below at 0.03: 1/4 of the dust above.
  EXPECT_NEAR(sc::dust_share_above(s, 0, 0, 0.5), 0.25, 1e-14);
  Snapshot empty = s;
  for (double& e : empty.eps[0]) e = 0.0;
  EXPECT_EQ(sc::dust_share_above(empty, 0, 0, 0.5), 0.0);
}

TEST(TvaValidity, IsWhereTheBalancedColumnsStokesNumberReachesOne) {
  // Below its dust top the balanced mixture is a Gaussian of scale height H/sqrt(1 + dtg), and
  // Epstein's tau is inversely proportional to the density: St(z) = St(0) exp((1 + dtg) z^2 /
  // 2H^2), so St = 1 at z = H sqrt(2 ln(1/St(0)) / (1 + dtg)). With the gas's H instead of the
  // mixture's, the height would be sqrt(1.01) = 0.5 % higher.
  multigrain::analytic::SettlingDisc disc;
  disc.sizes_cm = {0.5, 1.0};  // 5 mm and 1 cm: St(0) ~ 0.02 and 0.04
  disc.dtg = {0.005, 0.005};
  multigrain::analytic::SettlingColumnSetup setup;
  setup.disc = disc;
  setup.nz = 2000;
  const multigrain::analytic::SettlingMixtureColumn column(setup);
  const double H = disc.scale_height(), omega = disc.omega(), dtg = 0.01;
  const double top = column.faces().back() / H;
  for (std::size_t j = 0; j < disc.species(); ++j) {
    const auto stokes = [&](double z) {
      return disc.stopping_time(j, column.mixture_density(z * H)) * omega;
    };
    const double st0 = stokes(0.0);
    ASSERT_LT(st0, 1.0);
    const double exact = std::sqrt(2 * std::log(1 / st0) / (1 + dtg));
    ASSERT_LT(exact, top);
    EXPECT_NEAR(sc::tva_valid_below(stokes, top, 99.0), exact, 1e-6 * exact)
        << j;  // the closed form to round-off
  }
  // The limits: already 1 at the midplane, and never 1 below the top.
  EXPECT_EQ(sc::tva_valid_below([](double) { return 2.0; }, 3.0, 99.0), 0.0);
  EXPECT_EQ(sc::tva_valid_below([](double) { return 0.5; }, 3.0, 99.0), 99.0);
}

}  // namespace
