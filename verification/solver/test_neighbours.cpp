// Neighbour lists from the cell grid equal the O(N^2) brute-force oracle: random and lattice
// particles, periodic and open boundaries (and mixed, as for settling), in 1D and 3D.
// Over 400 lines: the one oracle and its random and lattice cases serve every list (neighbour,
// cross, core); split, each file would carry its own copy of the oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/lists/cross_list.hpp"
#include "multigrain/solver/lists/neighbour_list.hpp"
#include "multigrain/solver/solver.hpp"

using namespace multigrain::solver;

namespace {

template <int Dim>
ParticleSet<Dim> random_particles(std::size_t n, const Box<Dim>& box, unsigned seed) {
  std::mt19937_64 rng(seed);
  ParticleSet<Dim> p;
  p.resize(n);
  for (int d = 0; d < Dim; ++d) {
    std::uniform_real_distribution<double> u(box.lo[d], box.hi[d]);
    for (auto& x : p.x[d]) x = u(rng);
  }
  std::uniform_real_distribution<double> hs(0.03, 0.09);  // varied h: max(h_a, h_b) matters
  for (auto& h : p.h) h = hs(rng);
  return p;
}

template <int Dim>
void expect_same_lists(const ParticleSet<Dim>& p, const Box<Dim>& box, bool skin_populated = true) {
  NeighbourList fast, slow;
  const double core_skin = 0.03;
  build_neighbours(p, box, 2.0, 0.1, fast, core_skin);
  brute_force_neighbours(p, box, 2.0, 0.1, slow, core_skin);
  ASSERT_EQ(fast.pairs(), slow.pairs());
  // Compare the sets of (neighbour, image) entries of every particle: the core (the first
  // entries) and the whole list.
  auto entries = [](const NeighbourList& l, std::size_t a, bool core_only) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
    const auto end = core_only ? l.core_end[a] : l.offsets[a + 1];
    for (auto k = l.offsets[a]; k < end; ++k) e.emplace_back(l.indices[k], l.images[k]);
    std::sort(e.begin(), e.end());
    return e;
  };
  // The imaged flag (the pair loops skip the image arithmetic without it): set exactly where
  // an entry refers to a periodic image, each image index decoded on its own.
  auto any_image = [](const NeighbourList& l, std::size_t a) {
    for (auto k = l.offsets[a]; k < l.offsets[a + 1]; ++k)
      for (int d = 0; d < 3; ++d)
        if (NeighbourList::image(l.images[k], d) != 0) return true;
    return false;
  };
  ASSERT_EQ(fast.imaged.size(), p.size());
  ASSERT_EQ(slow.imaged.size(), p.size());
  std::size_t core_entries = 0, imaged = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    ASSERT_EQ(entries(fast, a, false), entries(slow, a, false)) << "particle " << a;
    ASSERT_EQ(entries(fast, a, true), entries(slow, a, true)) << "core of particle " << a;
    ASSERT_EQ(bool(fast.imaged[a]), any_image(fast, a)) << "imaged flag of particle " << a;
    ASSERT_EQ(bool(slow.imaged[a]), any_image(slow, a)) << "imaged flag of particle " << a;
    core_entries += fast.core_end[a] - fast.offsets[a];
    imaged += fast.imaged[a];
  }
  // A particle farther than the list's reach from every periodic face has no image entries;
  // open boxes have none at all, periodic ones some.
  const double reach = 2.0 * 1.1 * *std::max_element(p.h.begin(), p.h.end());
  for (std::size_t a = 0; a < p.size(); ++a) {
    bool inside = true;
    for (int d = 0; d < Dim; ++d)
      if (box.periodic[d])
        inside = inside && p.x[d][a] - box.lo[d] > reach && box.hi[d] - p.x[d][a] > reach;
    if (inside) {
      EXPECT_EQ(fast.imaged[a], 0) << "particle " << a << " is far from every face";
    }
  }
  bool periodic = false;
  for (int d = 0; d < Dim; ++d) periodic = periodic || box.periodic[d];
  if (periodic)
    EXPECT_GT(imaged, 0u);
  else
    EXPECT_EQ(imaged, 0u);
  // Both levels are populated (the core test would pass vacuously otherwise); on a lattice
  // no shell may fall between the two reaches.
  EXPECT_GT(core_entries, 0u);
  if (skin_populated) {
    EXPECT_LT(core_entries, fast.pairs());
  }
}

}  // namespace

class Neighbours3D : public ::testing::TestWithParam<std::array<bool, 3>> {};

TEST_P(Neighbours3D, RandomParticlesEqualBruteForce) {
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 0.8, 0.6};
  box.periodic = GetParam();
  auto p = random_particles<3>(3000, box, 7);
  expect_same_lists(p, box);
  // After sorting by cell the lists still match (and the permutation keeps ids).
  sort_by_cell(p, box, 0.2);
  expect_same_lists(p, box);
}

TEST_P(Neighbours3D, LatticeParticlesEqualBruteForce) {
  const auto lat = make_lattice(3, LatticeKind::kClosePacked, {12, 10, 9}, 0.08, {0, 0, 0});
  Box<3> box;
  box.lo = lat.lo;
  box.hi = lat.hi;
  box.periodic = GetParam();
  ParticleSet<3> p;
  p.resize(lat.x[0].size());
  for (int d = 0; d < 3; ++d) p.x[d] = lat.x[d];
  std::fill(p.h.begin(), p.h.end(), 1.2 * 0.08);
  expect_same_lists(p, box, false);
}

INSTANTIATE_TEST_SUITE_P(PeriodicOpenMixed, Neighbours3D,
                         ::testing::Values(std::array<bool, 3>{true, true, true},
                                           std::array<bool, 3>{false, false, false},
                                           std::array<bool, 3>{true, true, false}));

TEST(Neighbours1D, PeriodicAndOpenEqualBruteForce) {
  for (bool periodic : {true, false}) {
    Box<1> box;
    box.lo = {0};
    box.hi = {1};
    box.periodic = {periodic};
    expect_same_lists(random_particles<1>(500, box, 3), box);
  }
}

TEST(Neighbours, KernelWiderThanHalfThePeriodicBoxSeesEveryImage) {
  // Support 2 * 1.1 * h up to 0.2 against a box 0.1 long in y: several images of the same
  // particle (and of itself) are separate entries, exactly as in the brute-force sum.
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 0.1, 1};
  box.periodic = {true, true, false};
  auto p = random_particles<3>(300, box, 1);
  expect_same_lists(p, box);
  NeighbourList list;
  build_neighbours(p, box, 2.0, 0.1, list);
  bool self_image = false;
  for (std::size_t a = 0; a < p.size() && !self_image; ++a)
    for (auto k = list.offsets[a]; k < list.offsets[a + 1]; ++k) self_image |= list.indices[k] == a;
  EXPECT_TRUE(self_image);
}

TEST(Neighbours, SupportOverSevenBoxLengthsIsAClearError) {
  Box<1> box;
  box.lo = {0};
  box.hi = {0.01};
  box.periodic = {true};
  auto p = random_particles<1>(20, box, 1);  // h >= 0.03: support > 7 box lengths
  NeighbourList list;
  EXPECT_THROW(build_neighbours(p, box, 2.0, 0.1, list), std::runtime_error);
}

TEST(VerletList, ReusedListHoldsEveryPairInTheSupportWhileParticlesMove) {
  // Random particles with random velocities of order the sound speed: the list is reused while
  // its skin lasts and rebuilt when motion or growing h use it up. After every step, every pair
  // within the kernel support at the current positions (brute force over the 27 nearest images)
  // must be among the entries the pair loops visit: the core, if the solver chose it, or all.
  const std::size_t n = 800;
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  auto p = random_particles<3>(n, box, 11);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 0.05);
  for (int d = 0; d < 3; ++d)
    for (auto& v : p.v[d]) v = gauss(rng);
  std::fill(p.m.begin(), p.m.end(), 1.0 / double(n));
  Physics phys;
  phys.dim = 3;
  Solver<3, CubicSpline> sph(phys, box, std::move(p));
  sph.initialise();
  const int steps = 40;
  int core_steps = 0;
  for (int step = 0; step < steps; ++step) {
    sph.step(sph.timestep());
    const auto& q = sph.particles();
    const auto& l = sph.neighbours();
    core_steps += sph.core_only();
    for (std::size_t a = 0; a < n; ++a) {
      const auto end = sph.core_only() ? l.core_end[a] : l.offsets[a + 1];
      std::vector<std::pair<std::uint32_t, std::uint32_t>> listed;
      for (auto k = l.offsets[a]; k < end; ++k) listed.emplace_back(l.indices[k], l.images[k]);
      std::sort(listed.begin(), listed.end());
      for (std::size_t b = 0; b < n; ++b)
        for (int i = -1; i <= 1; ++i)
          for (int j = -1; j <= 1; ++j)
            for (int k = -1; k <= 1; ++k) {
              if (a == b && i == 0 && j == 0 && k == 0) continue;
              const double dx = q.x[0][a] - q.x[0][b] - i, dy = q.x[1][a] - q.x[1][b] - j,
                           dz = q.x[2][a] - q.x[2][b] - k;
              const double R = 2.0 * std::max(q.h[a], q.h[b]);
              if (dx * dx + dy * dy + dz * dz >= R * R) continue;
              const std::pair<std::uint32_t, std::uint32_t> entry{std::uint32_t(b),
                                                                  NeighbourList::pack({i, j, k})};
              ASSERT_TRUE(std::binary_search(listed.begin(), listed.end(), entry))
                  << "step " << step << ": pair (" << q.id[a] << ", " << q.id[b] << ") missing";
            }
    }
  }
  std::printf("%d steps: %ld list builds, %d steps on the core alone\n", steps,
              sph.neighbour_builds(), core_steps);
  // All three paths were exercised: rebuilds, reuse of the whole list, and the core alone (the
  // random start relaxes violently, so most steps rebuild; measured 32 builds, 3 core steps).
  EXPECT_GT(sph.neighbour_builds(), 2);
  EXPECT_LT(sph.neighbour_builds(), steps);
  EXPECT_GT(core_steps, 0);
}

// ---- the cross-set list (gas-dust pairs) --------------------------------------------------

namespace {

template <int Dim>
std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> entry_sets(const CrossList& l) {
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> e(l.offsets.size() - 1);
  for (std::size_t a = 0; a + 1 < l.offsets.size(); ++a) {
    for (auto k = l.offsets[a]; k < l.offsets[a + 1]; ++k)
      e[a].emplace_back(l.indices[k], l.images[k]);
    std::sort(e[a].begin(), e[a].end());
  }
  return e;
}

/// The cell-grid cross list of A and B equals brute force, with the B -> A transpose equal to
/// brute force from B's side.
template <int Dim>
void expect_same_cross_lists(const ParticleSet<Dim>& A, const ParticleSet<Dim>& B,
                             const Box<Dim>& box) {
  CrossList fast, slow, reverse;
  build_cross_neighbours(A, B, box, 2.0, 0.1, fast);
  brute_force_cross_neighbours(A, B, box, 2.0, 0.1, slow);
  ASSERT_EQ(fast.offsets, slow.offsets);
  EXPECT_EQ(fast.indices, slow.indices);  // same order too: core, then rest, by (b, image)
  EXPECT_EQ(fast.images, slow.images);
  EXPECT_GT(fast.pairs(), A.size());  // not vacuous
  brute_force_cross_neighbours(B, A, box, 2.0, 0.1, reverse);
  EXPECT_EQ(entry_sets<Dim>(transpose(fast, B.size())), entry_sets<Dim>(reverse));
}

}  // namespace

TEST_P(Neighbours3D, CrossListBetweenTwoSetsEqualsBruteForce) {
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 0.8, 0.6};
  box.periodic = GetParam();
  // Gas and dust with different h ranges, so max(h_a, h_b) comes from either side.
  const auto gas = random_particles<3>(1500, box, 17);
  auto dust = random_particles<3>(700, box, 19);
  for (auto& h : dust.h) h *= 1.5;
  expect_same_cross_lists(gas, dust, box);
}

TEST(Neighbours3D, CrossListOfUnwrappedPositionsRefersToThePositionsAsTheyAre) {
  // Each set's own list keeps positions unwrapped between its builds: shift some particles by
  // whole box lengths; the cross list must still hold every pair, with images that give the
  // true separations (the brute force works on the shifted positions).
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  auto gas = random_particles<3>(600, box, 31);
  auto dust = random_particles<3>(400, box, 32);
  for (std::size_t a = 0; a < gas.size(); a += 3) gas.x[0][a] += 1.0;
  for (std::size_t b = 0; b < dust.size(); b += 4) dust.x[2][b] -= 1.0;
  CrossList fast, slow;
  build_cross_neighbours(gas, dust, box, 2.0, 0.1, fast);
  brute_force_cross_neighbours(gas, dust, box, 2.0, 0.1, slow);
  EXPECT_EQ(entry_sets<3>(fast), entry_sets<3>(slow));
  EXPECT_GT(fast.pairs(), gas.size());
}

TEST(Neighbours1D, CrossListPeriodicAndOpenEqualBruteForce) {
  for (bool periodic : {true, false}) {
    Box<1> box;
    box.lo = {0};
    box.hi = {1};
    box.periodic = {periodic};
    expect_same_cross_lists(random_particles<1>(300, box, 5), random_particles<1>(200, box, 6),
                            box);
  }
}

namespace {

/// Two sets streaming through each other in a unit periodic box: each step moves every particle
/// by `stream` along x plus Gaussian noise (unwrapped, as the integrator leaves positions
/// between builds) and scales its h by a random factor; `moved` keeps each displacement since
/// the last build.
struct Streaming {
  std::mt19937_64 rng;
  std::normal_distribution<double> step;
  std::uniform_real_distribution<double> grow;
  std::array<std::vector<double>, 3> moved_gas, moved_dust;

  Streaming(unsigned seed, double noise, double grow_lo, double grow_hi, std::size_t n_gas,
            std::size_t n_dust)
      : rng(seed), step(0.0, noise), grow(grow_lo, grow_hi) {
    restart(n_gas, n_dust);
  }
  void restart(std::size_t n_gas, std::size_t n_dust) {
    for (int d = 0; d < 3; ++d) {
      moved_gas[d].assign(n_gas, 0.0);
      moved_dust[d].assign(n_dust, 0.0);
    }
  }
  /// Moves both sets (the gas by +stream, the dust by -stream); returns the drift bound of
  /// their pairs since the build, the sum of the largest displacements.
  double advance(ParticleSet<3>& gas, ParticleSet<3>& dust, double stream) {
    return move(gas, moved_gas, stream) + move(dust, moved_dust, -stream);
  }

 private:
  double move(ParticleSet<3>& p, std::array<std::vector<double>, 3>& moved, double stream) {
    double worst = 0.0;
    for (std::size_t a = 0; a < p.size(); ++a) {
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double dx = step(rng) + (d == 0 ? stream : 0.0);
        p.x[d][a] += dx;
        moved[d][a] += dx;
        d2 += moved[d][a] * moved[d][a];
      }
      p.h[a] *= grow(rng);
      worst = std::max(worst, std::sqrt(d2));
    }
    return worst;
  }
};

/// The first gas-dust pair within R max(h_a, h_b) now (brute force over the 27 nearest images
/// of a unit periodic box) that is not among `listed` (per gas particle, sorted), as text; empty
/// if every pair is listed.
std::string first_unlisted_pair(
    const std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>>& listed,
    const ParticleSet<3>& gas, const ParticleSet<3>& dust) {
  for (std::size_t a = 0; a < gas.size(); ++a)
    for (std::size_t b = 0; b < dust.size(); ++b)
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
          for (int k = -1; k <= 1; ++k) {
            const double dx = gas.x[0][a] - dust.x[0][b] - i, dy = gas.x[1][a] - dust.x[1][b] - j,
                         dz = gas.x[2][a] - dust.x[2][b] - k;
            const double R = 2.0 * std::max(gas.h[a], dust.h[b]);
            if (dx * dx + dy * dy + dz * dz >= R * R) continue;
            const std::pair<std::uint32_t, std::uint32_t> e{std::uint32_t(b),
                                                            NeighbourList::pack({i, j, k})};
            if (!std::binary_search(listed[a].begin(), listed[a].end(), e))
              return "pair (" + std::to_string(a) + ", " + std::to_string(b) + ")";
          }
  return "";
}

}  // namespace

TEST(VerletList, CrossListReusedWhileItsSkinLastsHoldsEveryPair) {
  // The sets stream through each other (opposite mean velocities, with noise), so pairs close
  // in by the skin within a few steps; while the list covers every h of both sets with the
  // summed drift bound, every pair within R max(h_a, h_b) at the current positions (brute force) is
  // listed; when it does not, it is rebuilt. All three outcomes must occur.
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  auto gas = random_particles<3>(400, box, 21);
  auto dust = random_particles<3>(300, box, 22);
  Streaming flow(23, 1e-4, 0.999, 1.0015, gas.size(), dust.size());
  CrossList list;
  build_cross_neighbours(gas, dust, box, 2.0, 0.1, list);
  int reused = 0, rebuilt = 0;
  for (int s = 0; s < 60; ++s) {
    list.drift = flow.advance(gas, dust, 6e-4);
    bool covered = true;
    for (std::size_t a = 0; a < gas.size(); ++a) covered = covered && list.covers_a(a, gas.h[a]);
    for (std::size_t b = 0; b < dust.size(); ++b) covered = covered && list.covers_b(b, dust.h[b]);
    if (!covered) {
      for (auto* p : {&gas, &dust})
        for (int d = 0; d < 3; ++d)
          for (auto& x : p->x[d]) x = box.wrap(d, x);
      build_cross_neighbours(gas, dust, box, 2.0, 0.1, list);
      flow.restart(gas.size(), dust.size());
      ++rebuilt;
      continue;
    }
    ++reused;
    // Every pair in the support now must be an entry of the old list.
    const std::string missing = first_unlisted_pair(entry_sets<3>(list), gas, dust);
    ASSERT_TRUE(missing.empty()) << "step " << s << ": " << missing << " missing";
  }
  std::printf("cross list: %d steps reused the list, %d rebuilt it\n", reused, rebuilt);
  EXPECT_GT(reused, 5);
  EXPECT_GT(rebuilt, 1);
}

TEST(VerletList, CrossListCoreHoldsEveryPairWhileItCoversBothSetsAndTransposesAsACore) {
  // Two sets drifting slowly through each other with growing h: the cross list's core (r <
  // R (1 + core_skin) max(h) at the build) must hold every pair now within R max(h_a, h_b)
  // whenever decide_core lets the pair loops stay in it, and a pair must be in the core on
  // both sides of the transpose or on neither (the drag pass evaluates a pair on one side and
  // reads it on the other).
  Box<3> box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {true, true, true};
  auto gas = random_particles<3>(400, box, 41);
  auto dust = random_particles<3>(300, box, 42);
  Streaming flow(43, 5e-5, 0.9995, 1.001, gas.size(), dust.size());
  CrossList ab;
  build_cross_neighbours(gas, dust, box, 2.0, 0.1, ab, 0.05);
  CrossList ba = transpose(ab, dust.size());
  std::size_t core_entries = 0;
  for (std::size_t a = 0; a < gas.size(); ++a)
    for (auto k = ab.offsets[a]; k < ab.offsets[a + 1]; ++k) {
      const std::uint32_t b = ab.indices[k];
      const auto t = ba.target[k];
      ASSERT_GE(t, ba.offsets[b]);
      ASSERT_LT(t, ba.offsets[b + 1]);
      ASSERT_EQ(k < ab.core_end[a], t < ba.core_end[b]) << "entry " << k;
      core_entries += k < ab.core_end[a];
    }
  ASSERT_GT(core_entries, gas.size());
  ASSERT_LT(core_entries, ab.pairs());  // not vacuous: the skin holds entries outside the core
  int in_core = 0, out_of_core = 0;
  for (int s = 0; s < 40; ++s) {
    ab.drift = flow.advance(gas, dust, 2e-4);
    bool covered = true;
    for (std::size_t a = 0; a < gas.size(); ++a) covered = covered && ab.covers_a(a, gas.h[a]);
    for (std::size_t b = 0; b < dust.size(); ++b) covered = covered && ab.covers_b(b, dust.h[b]);
    if (!covered) break;
    decide_core(ab, ba, gas.h, dust.h);
    ASSERT_EQ(ab.core_only, ba.core_only);
    if (!ab.core_only) {
      ++out_of_core;
      continue;
    }
    ++in_core;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> core(gas.size());
    for (std::size_t a = 0; a < gas.size(); ++a) {
      for (auto k = ab.offsets[a]; k < ab.end(a); ++k)
        core[a].emplace_back(ab.indices[k], ab.images[k]);
      std::sort(core[a].begin(), core[a].end());
    }
    const std::string missing = first_unlisted_pair(core, gas, dust);
    ASSERT_TRUE(missing.empty()) << "step " << s << ": " << missing << " outside the core";
  }
  std::printf("cross-list core: %d steps in the core, %d on the whole list\n", in_core,
              out_of_core);
  EXPECT_GT(in_core, 2);
  EXPECT_GT(out_of_core, 0);
}
