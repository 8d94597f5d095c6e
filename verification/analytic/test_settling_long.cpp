// Long (~30 s) grid-convergence study of the multi-species TVA settling PDE on its default
// setting (10 species 0.1 µm..1 mm, MRN, dtg 0.01, Epstein with backreaction, 15 orbits): L1
// error of eps_j for nz = 100..800 against a fine-grid run with nz = 3200 (nz = 50 is
// pre-asymptotic: fronts that have moved by less than a cell).
// References: Hutchison, Price & Laibe 2018, MNRAS 476, 2186, eqs. (28), (33), §4.2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "multigrain/analytic/settling.hpp"

#include "test_support.hpp"

using namespace multigrain::analytic;

namespace {

std::vector<double> eps_cells(const SettlingColumn& c, std::size_t j) {
  std::vector<double> e(c.cells());
  for (std::size_t i = 0; i < c.cells(); ++i) e[i] = c.eps_cell(j, i);
  return e;
}

}  // namespace

// Fronts are discontinuities carried by the flow, so the expected L1 order is ~2/3..1; the
// errors are not monotone at these resolutions (they depend on where each front sits inside
// its cell), so each species' fitted order is only required to exceed 0.5 and their mean 0.7.
TEST(SettlingColumnLong, DefaultTenSpeciesConvergeAgainstFineGridMeanOrderAbove0p7) {
  const std::vector<double> nzs{100, 200, 400, 800};
  constexpr std::size_t kFine = 3200;
  SettlingColumnSetup fine_setup;
  fine_setup.nz = kFine;
  SettlingColumn fine(fine_setup);
  const double t = 15 * fine.setup().disc.orbit_time();
  fine.advance(t);
  std::vector<SettlingColumn> runs;
  for (double nz : nzs) {
    SettlingColumnSetup s;
    s.nz = static_cast<std::size_t>(nz);
    runs.emplace_back(s);
    runs.back().advance(t);
  }
  double mean_order = 0;
  for (std::size_t j = 0; j < fine.species(); ++j) {
    const auto ef = eps_cells(fine, j);
    std::vector<double> err;
    for (const auto& c : runs) {
      const std::size_t r = kFine / c.cells();
      double e = 0, norm = 0;
      for (std::size_t i = 0; i < c.cells(); ++i) {
        double avg = 0;
        for (std::size_t k = 0; k < r; ++k) avg += ef[i * r + k];
        avg /= static_cast<double>(r);
        e += std::abs(c.eps_cell(j, i) - avg);
        norm += avg;
      }
      err.push_back(e / norm);
    }
    const double order = multigrain::test_support::fitted_order(nzs, err);
    std::printf(
        "species %2zu: L1 rel. error nz=100..800 vs 3200: %.3e %.3e %.3e %.3e, order %.2f\n", j + 1,
        err[0], err[1], err[2], err[3], order);
    EXPECT_GT(order, 0.5) << "species " << j + 1;
    EXPECT_LT(err[2], 2.5e-2) << "species " << j + 1;  // nz = 400
    mean_order += order / static_cast<double>(fine.species());
  }
  std::printf("mean fitted order %.2f\n", mean_order);
  EXPECT_GT(mean_order, 0.7);
}
