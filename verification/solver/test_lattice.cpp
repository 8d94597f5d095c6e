// The columns the settling scene starts from, against what each promises: Phantom's dustsettle
// column (its particle counts, 5 376 at npartx = 8 and 21 504 at 16, from Phantom's own dumps in
// verification/fixtures/phantom/README.md and benchmarks/phantom/README.md), equal masses that
// hold the column's mass, and heights that follow the mass coordinate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "multigrain/solver/lattice.hpp"

using namespace multigrain::solver;

namespace {

// A Gaussian column in units of H: the mass per unit area from -zmax to z.
double gaussian_below(double z, double zmax) {
  const double half = std::sqrt(std::numbers::pi / 2);
  return half * (std::erf(z / std::sqrt(2.0)) + std::erf(zmax / std::sqrt(2.0)));
}

}  // namespace

TEST(PhantomColumn, HoldsPhantomsParticleCountsMassAndMassCoordinate) {
  const double zmax = 3.0, Lx = 2.0;
  const auto below = [zmax](double z) { return gaussian_below(z, zmax); };
  const auto density = [](double z) { return std::exp(-0.5 * z * z); };
  for (const auto& [n, phantom_count] : std::map<int, std::size_t>{{8, 5376}, {16, 21504}}) {
    const StratifiedColumn c = make_phantom_column(Lx, n, zmax, below, density);
    const std::size_t np = c.points.x[0].size();
    EXPECT_EQ(np, phantom_count) << "npartx " << n;
    EXPECT_EQ(phantom_column_size(Lx, n, zmax), phantom_count) << "npartx " << n;
    // Phantom's box: 2 dz = 4 sqrt(6)/npartx for x in [-0.25, 0.25], i.e. 8 sqrt(6) dx deep.
    EXPECT_NEAR(c.points.hi[1], 8 * std::sqrt(6.0) * Lx / n, 1e-12);
    // Equal masses holding the column: m N = M(zmax) Lx Ly.
    EXPECT_NEAR(c.mass * double(np), below(zmax) * Lx * c.points.hi[1],
                1e-12 * c.mass * double(np));
    // The rows of the three stacked layers (ABC), stretched, at equal steps of the mass
    // coordinate: the mass below level q (heights sorted) is (q + 1/2)/(3 rows) of the column,
    // n x 8 particles on each (24 layers, a third of them per level); and the column is
    // symmetric about the midplane, as the reference.
    std::vector<double> z = c.points.x[2];
    std::sort(z.begin(), z.end());
    const std::size_t per_level = std::size_t(n) * 8, levels = np / per_level;
    for (std::size_t q = 0; q < levels; ++q) {
      const double fraction = below(z[q * per_level]) / below(zmax);
      EXPECT_NEAR(fraction, (double(q) + 0.5) / double(levels), 1e-12) << "level " << q;
      EXPECT_EQ(z[q * per_level], z[(q + 1) * per_level - 1]) << "a level is one height";
    }
    for (std::size_t p = 0; p < np; ++p) EXPECT_NEAR(z[p], -z[np - 1 - p], 1e-12);
    for (int d = 0; d < 2; ++d)
      for (double x : c.points.x[std::size_t(d)]) {
        EXPECT_GE(x, 0.0);
        EXPECT_LT(x, c.points.hi[std::size_t(d)]);
      }
  }
}
