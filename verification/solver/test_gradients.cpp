// Velocity gradients (the paper's eq. 47) against the exact derivatives of a smooth periodic
// field, with second-order convergence on lattices; and the pass is skipped unless asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/solver.hpp"

#include "test_support.hpp"

using namespace multigrain::solver;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// v_x = A sin(2 pi y) + A cos(2 pi x), v_y = A sin(2 pi z), v_z = A cos(2 pi x) on [0,1)^3.
double exact_gradient(int i, int j, double x, double y, double z) {
  const double A = 0.01;
  if (i == 0 && j == 0) return -A * kTwoPi * std::sin(kTwoPi * x);
  if (i == 0 && j == 1) return A * kTwoPi * std::cos(kTwoPi * y);
  if (i == 1 && j == 2) return A * kTwoPi * std::cos(kTwoPi * z);
  if (i == 2 && j == 0) return -A * kTwoPi * std::sin(kTwoPi * x);
  return 0.0;
}

Solver<3, CubicSpline> lattice_solver(int n, bool gradients, double h_tolerance = 1e-10) {
  const double dx = 1.0 / n;
  const auto lat = make_lattice(3, LatticeKind::kCubic, {n, n, n}, dx, {0, 0, 0});
  Box<3> box;
  box.lo = lat.lo;
  box.hi = lat.hi;
  box.periodic = {true, true, true};
  ParticleSet<3> p;
  p.resize(lat.x[0].size());
  for (int d = 0; d < 3; ++d) p.x[d] = lat.x[d];
  const double A = 0.01;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x[0][i], y = p.x[1][i], z = p.x[2][i];
    p.v[0][i] = A * std::sin(kTwoPi * y) + A * std::cos(kTwoPi * x);
    p.v[1][i] = A * std::sin(kTwoPi * z);
    p.v[2][i] = A * std::cos(kTwoPi * x);
  }
  std::fill(p.m.begin(), p.m.end(), dx * dx * dx);
  std::fill(p.h.begin(), p.h.end(), 1.2 * dx);
  Physics phys;
  phys.dim = 3;
  phys.velocity_gradients = gradients;
  phys.h_tolerance = h_tolerance;
  Solver<3, CubicSpline> sph(phys, box, std::move(p));
  sph.initialise();
  return sph;
}

double max_gradient_error(const Solver<3, CubicSpline>& sph) {
  const auto& p = sph.particles();
  double err = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double* g = sph.velocity_gradient(a);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        err = std::max(
            err, std::abs(g[i * 3 + j] - exact_gradient(i, j, p.x[0][a], p.x[1][a], p.x[2][a])));
  }
  return err;
}

}  // namespace

TEST(VelocityGradients, MatchExactDerivativesAtSecondOrder) {
  std::vector<double> ns{12, 24}, errs;
  for (double n : ns) {
    const auto sph = lattice_solver(int(n), true);
    errs.push_back(max_gradient_error(sph));
    std::printf("n = %d: max |grad v - exact| = %.3e (scale 2 pi A = %.3e)\n", int(n), errs.back(),
                kTwoPi * 0.01);
  }
  // Error ~ (k h)^2 / 10 of the gradient scale: 1.4% measured at n = 24 (h k = 0.31).
  EXPECT_LT(errs.back(), 2.5e-2 * kTwoPi * 0.01);
  EXPECT_GT(multigrain::test_support::fitted_order(ns, errs), 1.8);
}

TEST(VelocityGradients, PassIsSkippedUnlessAskedFor) {
  const auto without = lattice_solver(8, false);
  auto& timer_without = const_cast<Solver<3, CubicSpline>&>(without).timer();
  EXPECT_EQ(timer_without.seconds.count("gradients"), 0u);
  EXPECT_EQ(timer_without.seconds.count("density"), 1u);
  auto with = lattice_solver(8, true);
  EXPECT_EQ(with.timer().seconds.count("gradients"), 1u);
}

// Stress test of the h-rho iteration: random (Poisson) particles and an initial h wrong by a
// factor 3 either way; every particle must converge to h = hfact (m/rho)^(1/3) with rho the
// kernel sum at that h (checked independently here).
class DensityStress : public ::testing::TestWithParam<double> {};

TEST_P(DensityStress, RandomParticlesConvergeFromAPoorGuess) {
  const std::size_t n = 3000;
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  ParticleSet<3> p;
  p.resize(n);
  std::uint64_t state = 12345;
  auto uniform = [&] {  // deterministic LCG: the test does not depend on the library's RNG
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) * (1.0 / 9007199254740992.0);
  };
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) p.x[d][i] = uniform();
  const double m = 1.0 / double(n), spacing = std::cbrt(1.0 / double(n));
  std::fill(p.m.begin(), p.m.end(), m);
  std::fill(p.h.begin(), p.h.end(), GetParam() * 1.2 * spacing);
  Physics phys;
  phys.dim = 3;
  phys.h_tolerance = 1e-8;
  Solver<3, CubicSpline> sph(phys, box, std::move(p));
  ASSERT_NO_THROW(sph.initialise());
  const auto& q = sph.particles();
  double worst = 0.0;
  for (std::size_t a = 0; a < n; ++a) {
    const double h = q.h[a];
    // Brute-force kernel sum over all particles and the 27 nearest images.
    double rho = 0.0;
    for (std::size_t b = 0; b < n; ++b)
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
          for (int k = -1; k <= 1; ++k) {
            const double dx = q.x[0][a] - q.x[0][b] - i, dy = q.x[1][a] - q.x[1][b] - j,
                         dz = q.x[2][a] - q.x[2][b] - k;
            rho += m * Kernel<CubicSpline, 3>::W(std::sqrt(dx * dx + dy * dy + dz * dz), h);
          }
    worst = std::max(worst, std::abs(rho / (m * std::pow(1.2 / h, 3)) - 1.0));
  }
  // Converged, another pass takes one sum per particle.
  sph.density_pass();
  EXPECT_EQ(sph.density_sums(), long(n));
  std::printf("initial h x %.2f: worst |rho_sum/rho(h) - 1| = %.2e\n", GetParam(), worst);
  EXPECT_LT(worst, 1e-6);
}
INSTANTIATE_TEST_SUITE_P(InitialGuessOffByThree, DensityStress, ::testing::Values(1.0 / 3.0, 3.0));
// A guess near the root: the list is built at it, so many particles' iterations start on the
// list's core and end past it, in its skin (the pass extends the pair columns it filled).
INSTANTIATE_TEST_SUITE_P(InitialGuessNearTheRoot, DensityStress, ::testing::Values(0.97, 1.0));

// A density pass at converged h costs one kernel sum per particle: the Newton step from the
// root is below the tolerance and is taken. (It once jumped to h/1.3 when the step rounded to
// h, an edge of its bracket: 1.47 sums per particle on this lattice at the default tolerance.)
TEST(DensityIteration, APassAtConvergedHTakesOneSumPerParticle) {
  for (const double tolerance : {1e-4, 1e-10}) {
    const int n = 20;
    auto sph = lattice_solver(n, false, tolerance);
    for (int pass = 0; pass < 3; ++pass) {
      sph.density_pass();
      EXPECT_EQ(sph.density_sums(), long(n) * n * n)
          << "tolerance " << tolerance << ", pass " << pass;
    }
  }
}
