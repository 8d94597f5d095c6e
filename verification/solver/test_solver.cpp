// The solver as an orderer of passes, and the guards and bounds of the one-fluid dust update:
// pass-order contracts, the passes each physics runs, the two-fluid model refused until its
// drag pass exists, the Gershgorin bound against the eigenvalues of the finite-difference
// Jacobian of the dust rates, and clear stops for an unstable dust update or a drifting dust
// mass. Linked with multigrain::solver alone.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>

#include "multigrain/common/params.hpp"
#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/run.hpp"
#include "multigrain/solver/solver.hpp"

using namespace multigrain;
using namespace multigrain::solver;

namespace {

std::vector<std::string> names(const std::vector<PassInfo>& order) {
  std::vector<std::string> n;
  for (const auto& p : order) n.emplace_back(p.name);
  return n;
}

/// A 1D periodic line of n particles with masses varying smoothly by `contrast` (or jumping by
/// it at x = 1/4 and 3/4 with `jump`), so density varies across a kernel, and one-fluid dust
/// eps(x) in one species; fixed or moving.
Solver<1, CubicSpline> dusty_line(int n, double contrast, double ts, bool fixed,
                                  double dust_factor = 0.5, double eps0 = 0.1, bool jump = false) {
  Physics phys;
  phys.dim = 1;
  phys.fixed_particles = fixed;
  phys.dust = OneFluid{ConstTs{{ts}}};
  phys.dust_factor = dust_factor;
  phys.h_tolerance = 1e-12;
  Box<1> box;
  box.lo = {0};
  box.hi = {1};
  box.periodic = {true};
  ParticleSet<1> p;
  register_fields(phys, p);
  p.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) / n;
    p.x[0][i] = x;
    p.m[i] = (jump ? (std::abs(x - 0.5) < 0.25 ? contrast : 1.0)
                   : 1.0 + (contrast - 1.0) * 0.5 * (1 + std::sin(2 * std::numbers::pi * 3 * x))) /
             n;
    p.h[i] = 1.2 / n;
    p.field(kDustTheta).value[i] =
        std::asin(std::sqrt(eps0 * (1 + 0.5 * std::cos(2 * std::numbers::pi * x))));
  }
  return Solver<1, CubicSpline>(phys, box, std::move(p));
}

}  // namespace

TEST(PassOrder, ACheckRejectsAPassThatReadsALaterPassesOutput) {
  std::vector<PassInfo> order{{"eos", {"one_fluid.eps"}, {"eos.P"}},
                              {"one_fluid", {"theta"}, {"one_fluid.eps"}}};
  EXPECT_THROW(check_pass_order(order), std::logic_error);
  std::swap(order[0], order[1]);
  EXPECT_NO_THROW(check_pass_order(order));
  // An input from a pass that does not run is optional (pure gas has no dust state).
  EXPECT_NO_THROW(check_pass_order({{"eos", {"one_fluid.eps"}, {"eos.P"}}}));
}

TEST(PassOrder, EachPhysicsRunsOnlyThePassesItNeeds) {
  auto order_of = [](Physics phys, bool adiabatic) {
    ParticleSet<3> p;
    if (adiabatic) phys.gas = Adiabatic{};
    register_fields(phys, p);
    p.resize(8);
    Box<3> box;
    box.hi = {1, 1, 1};
    box.periodic = {true, true, true};
    return names(Solver<3, CubicSpline>(phys, box, p).pass_order());
  };
  Physics gas;
  gas.dim = 3;
  using V = std::vector<std::string>;
  EXPECT_EQ(order_of(gas, false), (V{"neighbours", "density", "eos", "force"}));
  Physics column = gas;
  column.gravity = VerticalGravity{};
  column.velocity_gradients = true;
  EXPECT_EQ(order_of(column, true),
            (V{"neighbours", "density", "gradients", "eos", "force", "gravity"}));
  Physics dusty = gas;
  dusty.dust = OneFluid{ConstTau{{0.1, 0.2}}};
  EXPECT_EQ(order_of(dusty, false),
            (V{"neighbours", "density", "dust_state", "eos", "force", "dust"}));
  dusty.fixed_particles = true;
  EXPECT_EQ(order_of(dusty, false), (V{"neighbours", "density", "dust_state", "eos", "dust"}));
}

TEST(DustModel, TwoFluidIsValidatedAndThenRefusedWithAMessage) {
  Physics phys;
  phys.dust = TwoFluid{ConstK{{-1.0}}};
  EXPECT_THROW(phys.validate(), ParameterError);
  phys.dust = TwoFluid{ConstK{{1.0, 10.0}}};
  EXPECT_NO_THROW(phys.validate());
  ParticleSet<1> p;
  p.resize(4);
  try {
    Solver<1, CubicSpline> s(phys, Box<1>{{0}, {1}, {true}}, p);
    FAIL() << "two-fluid accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("two-fluid"), std::string::npos) << e.what();
  }
}

TEST(DustBound, GershgorinBoundHoldsWhereDensityVariesAcrossAKernel) {
  // Fixed particles with masses jumping 4x, and dust fractions eps_a = 1 - rho_0/rho_a so the
  // gas density, hence P, is uniform: an equilibrium where the total density varies across a
  // kernel (the diagonal of the rate matrix carries rho_a, its row sum rho_b). The eigenvalues of
  // d(deps/dt)/d(eps), by finite differences of the whole dust evaluation, must lie in
  // [-Lambda, 0] with Lambda the bound the dust pass uses (dt = dust_factor span / Lambda,
  // span = 2 for Heun). The old bound, twice the largest off-diagonal row sum, is computed here
  // by direct kernel sums for comparison.
  const int n = 48;
  auto sph = dusty_line(n, 4.0, 0.05, true, 1.0, 0.1, true);
  sph.initialise();
  auto& p = sph.particles();
  Field& theta = p.field(kDustTheta);
  const double rho0 = 0.8 * *std::min_element(p.rho.begin(), p.rho.end());
  for (int a = 0; a < n; ++a) theta.value[a] = std::asin(std::sqrt(1.0 - rho0 / p.rho[a]));
  auto eps_rate = [&] {
    sph.eos_pass(false);  // not a state of the run: no dust-mass check
    sph.dust_pass();
    Eigen::VectorXd r(n);
    for (int a = 0; a < n; ++a) r[a] = std::sin(2 * theta.value[a]) * theta.rate[a];
    return r;
  };
  const Eigen::VectorXd base = eps_rate();
  const double lambda = 1.0 * 2.0 / sph.bounds().at("dust");
  EXPECT_LT(base.cwiseAbs().maxCoeff(), 1e-12 * lambda);  // an equilibrium indeed
  Eigen::MatrixXd J(n, n);
  for (int b = 0; b < n; ++b) {
    const double saved = theta.value[b], eps = std::pow(std::sin(saved), 2), delta = 1e-6 * eps;
    theta.value[b] = std::asin(std::sqrt(eps + delta));
    const Eigen::VectorXd plus = eps_rate();
    theta.value[b] = std::asin(std::sqrt(eps - delta));
    const Eigen::VectorXd minus = eps_rate();
    theta.value[b] = saved;
    J.col(b) = (plus - minus) / (2 * delta);
  }
  const Eigen::VectorXcd eig = J.eigenvalues();
  double largest = 0.0, most_positive = -INFINITY;
  for (int i = 0; i < n; ++i) {
    largest = std::max(largest, std::abs(eig[i]));
    most_positive = std::max(most_positive, eig[i].real());
  }
  // Off-diagonal row sums c_s^2/rho_a sum_b m_b |Fbar_ab|/|r_ab| sin_a sin_b (t_a + t_b).
  double old_bound = 0.0;
  const double ts = 0.05;
  for (int a = 0; a < n; ++a) {
    double w = 0.0;
    for (int b = 0; b < n; ++b)
      for (int image = -1; image <= 1; ++image) {
        const double r = std::abs(p.x[0][a] - p.x[0][b] - image);
        if (r == 0.0) continue;
        using K1 = Kernel<CubicSpline, 1>;
        const double Fbar = 0.5 * (K1::F(r, p.h[a]) + K1::F(r, p.h[b]));
        w += p.m[b] * std::abs(Fbar) / r * std::sin(theta.value[a]) * std::sin(theta.value[b]) * 2 *
             ts;
      }
    old_bound = std::max(old_bound, 2.0 * w / p.rho[a]);
  }
  std::printf(
      "max |eigenvalue| %.6g, Lambda %.6g (ratio %.3f), twice the largest row sum %.6g "
      "(ratio %.3f), largest real part %.3g\n",
      largest, lambda, largest / lambda, old_bound, largest / old_bound, most_positive);
  EXPECT_LE(largest, lambda);
  EXPECT_GT(largest, 0.5 * lambda);  // and not loose by far
  EXPECT_LT(most_positive, 1e-6 * largest);
}

TEST(DustBound, MovingParticlesStayStableAtTheStatedLimitAndNotAtTwiceIt) {
  // Leapfrog: the first half-kick reuses the previous predicted rate, stable for dt Lambda <= 1
  // (see OneFluidDustPass). A line where the dust bound sets the step (t_s large): at
  // --cdust 1 the dust mass holds for 400 steps; twice that step must be caught by the guards.
  for (double factor : {0.5, 1.0}) {
    auto sph = dusty_line(100, 1.0, 0.2, false, factor);
    sph.initialise();
    double mass0 = 0.0, mass = 0.0;
    const auto& p = sph.particles();
    for (std::size_t a = 0; a < p.size(); ++a)
      mass0 += p.m[a] * std::pow(std::sin(p.field(kDustTheta).value[a]), 2);
    for (int s = 0; s < 400; ++s) {
      const auto& b = sph.bounds();
      ASSERT_LT(b.at("dust"), b.at("force")) << "the dust bound must set the step";
      ASSERT_NO_THROW(sph.step(sph.timestep())) << "cdust " << factor << ", step " << s;
    }
    for (std::size_t a = 0; a < p.size(); ++a)
      mass += p.m[a] * std::pow(std::sin(p.field(kDustTheta).value[a]), 2);
    std::printf("cdust %.2f: dust mass drift %.3e over 400 steps\n", factor,
                std::abs(mass - mass0) / mass0);
    EXPECT_LT(std::abs(mass - mass0) / mass0, 1e-6);
  }
  auto sph = dusty_line(100, 1.0, 0.2, false, 1.0);
  sph.initialise();
  bool stopped = false;
  for (int s = 0; s < 400 && !stopped; ++s) {
    try {
      sph.step(2.05 * sph.timestep());
    } catch (const std::runtime_error& e) {
      stopped = true;
      const std::string what = e.what();
      std::printf("twice the bound: %s\n", what.c_str());
      EXPECT_NE(what.find("particle"), std::string::npos);
      EXPECT_NE(what.find("t = "), std::string::npos);
    }
  }
  EXPECT_TRUE(stopped) << "twice the stable step ran 400 steps without the guards noticing";
}

TEST(DustGuards, DustMassDriftBeyondTheToleranceStopsTheRun) {
  auto sph = dusty_line(64, 1.0, 0.05, true);
  Physics phys = sph.physics();
  phys.dust_mass_tolerance = 1e-15;  // below what the theta integration keeps
  Solver<1, CubicSpline> strict(phys, sph.box(), sph.particles());
  strict.initialise();
  try {
    for (int s = 0; s < 50; ++s) strict.step(strict.timestep());
    FAIL() << "no stop";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dust mass"), std::string::npos) << e.what();
  }
}

TEST(Robustness, TheFirstNonFiniteValueIsNamedByFieldAndOriginalParticle) {
  // run() scans every set after each step with this and stops at the first non-finite value;
  // the message names the field and the particle's original index (sets are re-sorted).
  ParticleSet<3> p;
  p.add_field("theta", 2);
  p.resize(5);
  for (std::size_t a = 0; a < 5; ++a) {
    p.id[a] = std::uint32_t(4 - a);  // as after a spatial sort
    p.h[a] = p.rho[a] = 1.0;
  }
  EXPECT_EQ(first_non_finite(p, "gas"), "");
  p.v[1][3] = std::nan("");
  EXPECT_EQ(first_non_finite(p, "gas").rfind("v1 of gas particle 1 is ", 0), 0u)
      << first_non_finite(p, "gas");
  p.v[1][3] = 0.0;
  p.fields[0].value[2 * 2 + 1] = INFINITY;  // particle 2 (original 2), second species
  EXPECT_EQ(first_non_finite(p, "mixture").rfind("theta of mixture particle 2 is inf", 0), 0u)
      << first_non_finite(p, "mixture");
}

TEST(Robustness, ANonFiniteInitialStateIsRefused) {
  const auto lattice = make_lattice(1, LatticeKind::kCubic, {16, 1, 1}, 1.0 / 16, {0, 0, 0});
  InitialState st;
  st.dim = 1;
  st.lo = {0, 0, 0};
  st.hi = {1, 1, 1};
  st.periodic = {true, true, true};
  st.x = lattice.x;
  st.v[0].assign(16, 0.0);
  st.m.assign(16, 1.0 / 16);
  st.h.assign(16, 1.2 / 16);
  st.v[0][7] = std::nan("");
  Physics phys;
  phys.dim = 1;
  try {
    run(phys, st, RunOptions{});
    ADD_FAILURE() << "a NaN velocity was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v0 of gas particle 7"), std::string::npos) << e.what();
  }
}
