// What a Phantom dump means as our parameters (readers/phantom_mapping.hpp), on dumps built in
// memory whose masses, box and velocities are known by construction: the mapping's answers are
// the set-up's own values (Phantom's setup_dustybox and setup_dustysettle conventions).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "multigrain/readers/phantom_mapping.hpp"

namespace {

using multigrain::readers::SnapshotFile;

/// A periodic box [-1, 1]^3 (volume 8) holding gas particles of total mass 8 rho_g and one
/// dust phase of total mass 8 rho_d, the gas at vg and the dust at vd.
SnapshotFile box(double rho_g, double rho_d, double vg, double vd, double t) {
  SnapshotFile f;
  f.format = "phantom";
  f.box_known = true;
  f.lo = {-1.0, -1.0, -1.0};
  f.hi = {1.0, 1.0, 1.0};
  auto& s = f.snapshot;
  s.dim = 3;
  s.t = t;
  const int n = 8;
  for (int a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) {
      s.x[d].push_back(-1.0 + 2.0 * (a + 0.5) / n);
      s.v[d].push_back(d == 0 ? vg : 0.0);
    }
    s.m.push_back(8.0 * rho_g / n);
    s.h.push_back(0.1);
  }
  multigrain::solver::Snapshot::Phase dust;
  for (int a = 0; a < n; ++a) {
    for (int d = 0; d < 3; ++d) {
      dust.x[d].push_back(-1.0 + 2.0 * (a + 0.5) / n);
      dust.v[d].push_back(d == 0 ? vd : 0.0);
    }
    dust.m.push_back(8.0 * rho_d / n);
    dust.h.push_back(0.1);
  }
  s.dust_phases.push_back(dust);
  return f;
}

TEST(PhantomMapping, ABoxsDensitiesAreItsSetsMassesOverItsVolume) {
  double shift = 0.0;
  std::map<std::string, std::string> how;
  const auto p =
      multigrain::readers::phantom_params("dustybox", box(2.0, 0.5, 0.0, 1.0, 0.0), shift, how);
  EXPECT_DOUBLE_EQ(std::stod(p.at("rhog")), 2.0);
  EXPECT_DOUBLE_EQ(std::stod(p.at("rhod")), 0.5);
  // At t = 0 the velocities are the sets' mean velocities.
  EXPECT_DOUBLE_EQ(std::stod(p.at("vg")), 0.0);
  EXPECT_DOUBLE_EQ(std::stod(p.at("vd")), 1.0);
  EXPECT_EQ(how.at("rhog"), "file (gas mass / box volume)");
}

TEST(PhantomMapping, ALaterBoxsDustVelocityIsTheInitialMomentumOverTheDustMass) {
  // Gas at rest and dust at 1 at t = 0: total momentum 8 rho_d * 1 = 4, conserved by drag; a
  // later dump's particles have relaxed (here both at the barycentric 0.2), and the header's
  // totmom_in gives the initial velocity back.
  SnapshotFile f = box(2.0, 0.5, 0.2, 0.2, 0.3);
  f.header["totmom_in"] = {4.0};
  double shift = 0.0;
  std::map<std::string, std::string> how;
  const auto p = multigrain::readers::phantom_params("dustybox", f, shift, how);
  EXPECT_DOUBLE_EQ(std::stod(p.at("vg")), 0.0);
  EXPECT_DOUBLE_EQ(std::stod(p.at("vd")), 1.0);
  EXPECT_TRUE(how.at("vd").starts_with("file (totmom_in"));
}

TEST(PhantomMapping, AnIsothermalDumpsSoundSpeedIsPhantomsPolyk) {
  // Phantom's isothermal c_s^2 = polyk = (2/3) RK2.
  SnapshotFile f = box(1.0, 1.0, 0.0, 1.0, 0.0);
  f.header["ieos"] = {1};
  f.header["RK2"] = {1.5 * 0.25};
  double shift = 0.0;
  std::map<std::string, std::string> how;
  const auto p = multigrain::readers::phantom_params("dustywave", f, shift, how);
  EXPECT_DOUBLE_EQ(std::stod(p.at("cs")), 0.5);
  // The wave's frame: Phantom's x starts at xmin, ours at 0.
  EXPECT_DOUBLE_EQ(shift, 1.0);
  EXPECT_DOUBLE_EQ(std::stod(p.at("L")), 2.0);
}

}  // namespace
