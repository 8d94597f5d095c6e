// Neighbour lists from the cell grid equal the O(N^2) brute-force oracle: random and lattice
// particles, periodic and open boundaries (and mixed, as for settling), in 1D and 3D.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/neighbours.hpp"

using namespace multigrain::solver;

namespace {

template <int Dim>
Particles<Dim> random_particles(std::size_t n, const Box<Dim>& box, unsigned seed) {
  std::mt19937_64 rng(seed);
  Particles<Dim> p;
  p.resize(n, false);
  for (int d = 0; d < Dim; ++d) {
    std::uniform_real_distribution<double> u(box.lo[d], box.hi[d]);
    for (auto& x : p.x[d]) x = u(rng);
  }
  std::uniform_real_distribution<double> hs(0.03, 0.09);  // varied h: max(h_a, h_b) matters
  for (auto& h : p.h) h = hs(rng);
  return p;
}

template <int Dim>
void expect_same_lists(const Particles<Dim>& p, const Box<Dim>& box) {
  NeighbourList fast, slow;
  build_neighbours(p, box, 2.0, 0.1, fast);
  brute_force_neighbours(p, box, 2.0, 0.1, slow);
  ASSERT_EQ(fast.pairs(), slow.pairs());
  // Compare the sets of (neighbour, image) entries of every particle.
  auto entries = [](const NeighbourList& l, std::size_t a) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
    for (auto k = l.offsets[a]; k < l.offsets[a + 1]; ++k) e.emplace_back(l.indices[k], l.images[k]);
    std::sort(e.begin(), e.end());
    return e;
  };
  for (std::size_t a = 0; a < p.size(); ++a) ASSERT_EQ(entries(fast, a), entries(slow, a)) << "particle " << a;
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
  Particles<3> p;
  p.resize(lat.x[0].size(), false);
  for (int d = 0; d < 3; ++d) p.x[d] = lat.x[d];
  std::fill(p.h.begin(), p.h.end(), 1.2 * 0.08);
  expect_same_lists(p, box);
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
