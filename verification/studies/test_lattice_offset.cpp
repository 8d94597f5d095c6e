// The brute-force lattice density bias against limits and against the solver: it vanishes where
// the splines partition unity and shrinks as they resolve the lattice (a normalisation error
// would do neither), and it equals the SPH
// density the solver computes for the same unperturbed lattice (two codes that share nothing).
#include <gtest/gtest.h>

#include <cmath>

#include "multigrain/scenes/scenes.hpp"
#include "multigrain/solver/lattice.hpp"

namespace {

using multigrain::solver::KernelKind;
using multigrain::solver::LatticeKind;

TEST(LatticeDensityBias, IsZeroWhereTheSplinesPartitionUnityAndShrinksAsTheyResolveTheLattice) {
  // In 1D a B-spline whose knots fall on the lattice (h an integer number of spacings) sums to
  // exactly one over the lattice (the partition of unity of uniform B-splines: Schoenberg 1946,
  // Q. Appl. Math. 4, 45): the bias is zero to round-off, and a normalisation 1 % off reads 1e-2.
  const auto line = multigrain::solver::make_lattice(1, LatticeKind::kCubic, {64, 1, 1}, 1.0 / 64,
                                                     {0, 0, 0});
  for (KernelKind kernel : {KernelKind::kCubic, KernelKind::kQuintic})
    for (double hfact : {1.0, 2.0, 3.0})
      EXPECT_LT(std::abs(multigrain::scenes::lattice_density_bias(kernel, 1, hfact, line.x,
                                                                  line.lo, line.hi)),
                1e-13)
          << "kernel " << int(kernel) << " hfact " << hfact;
  // In 3D the radial kernel is no tensor product: no exact zero, but the bias falls by orders
  // of magnitude from a kernel that hardly spans the lattice (hfact 0.8) to one that spans it
  // three times (hfact 3).
  const auto cube = multigrain::solver::make_lattice(3, LatticeKind::kCubic, {8, 8, 8}, 1.0 / 8,
                                                     {0, 0, 0});
  for (KernelKind kernel : {KernelKind::kCubic, KernelKind::kQuintic}) {
    const double coarse =
        multigrain::scenes::lattice_density_bias(kernel, 3, 0.8, cube.x, cube.lo, cube.hi);
    const double fine =
        multigrain::scenes::lattice_density_bias(kernel, 3, 3.0, cube.x, cube.lo, cube.hi);
    EXPECT_LT(std::abs(fine), 1e-2 * std::abs(coarse)) << "kernel " << int(kernel);
    EXPECT_LT(std::abs(fine), 1e-4) << "kernel " << int(kernel);
  }
  EXPECT_TRUE(std::isnan(multigrain::scenes::lattice_density_bias(
      KernelKind::kWendlandC2, 1, 1.3, {std::vector<double>{0.5}}, {0, 0, 0}, {1, 1, 1})));
}

TEST(LatticeDensityBias, EqualsTheSolversDensityOfTheSameLattice) {
  // A sound wave of negligible amplitude after one short step: its mean SPH density is the
  // lattice's own, to the h iteration's tolerance.
  for (const auto& params : std::vector<std::map<std::string, std::string>>{
           {{"dim", "1"}, {"n", "64"}},
           {{"dim", "3"}, {"n", "16"}, {"lattice", "close"}, {"ny", "6"}},
           {{"dim", "3"}, {"n", "16"}, {"lattice", "cubic"}, {"ny", "6"}, {"kernel", "quintic"}}}) {
    auto p = params;
    p["amp"] = "1e-12";
    p["tmax"] = "1e-6";
    const auto setup = multigrain::scenes::build_scene("soundwave", p);
    multigrain::solver::RunOptions options;
    options.tmax = setup.tmax;
    const auto result = multigrain::solver::run(setup.physics, setup.state, options);
    const auto errors = setup.errors(result.final);
    const auto& rho = errors.at("rho_g");
    ASSERT_TRUE(std::isfinite(rho.expected_offset)) << p.at("dim");
    EXPECT_GT(std::abs(rho.offset), 1e-5) << "the lattice has a bias to find";
    EXPECT_LT(rho.offset_error, 1e-9) << "offset " << rho.offset << " expected "
                                      << rho.expected_offset;
  }
}

}  // namespace
