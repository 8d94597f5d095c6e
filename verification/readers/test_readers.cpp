// The snapshot readers on real Phantom dumps (made by Phantom, not by us): the native file and
// its phantom2hdf5 conversion give the same numbers; the header's totals are reproduced; bad
// files (truncated, corrupted) give a clear error and never crash; multigrain's own snapshots
// round-trip, dust phases included.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "multigrain/readers/multigrain_snapshot.hpp"
#include "multigrain/readers/readers.hpp"
#include "multigrain/scenes/scenes.hpp"

namespace {

using multigrain::readers::SnapshotFile;

/// Shortest round-trip text of a double.
std::string fmt_full(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}
namespace fs = std::filesystem;

const fs::path kFixtures = fs::path(MULTIGRAIN_FIXTURES_DIR) / "phantom";

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The final state of a scene run to its tmax (the snapshot the reader tests write and read).
multigrain::solver::Snapshot run_to_end(const multigrain::scenes::SceneSetup& setup) {
  multigrain::solver::RunOptions options;
  options.tmax = setup.tmax;
  return multigrain::solver::run(setup.physics, setup.state, options).final;
}

void expect_same(const multigrain::solver::Snapshot& a, const multigrain::solver::Snapshot& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.t, b.t);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(a.x[d], b.x[d]);
    EXPECT_EQ(a.v[d], b.v[d]);
  }
  EXPECT_EQ(a.m, b.m);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.rho, b.rho);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.eps, b.eps);
  ASSERT_EQ(a.dust_phases.size(), b.dust_phases.size());
  for (std::size_t j = 0; j < a.dust_phases.size(); ++j) {
    for (int d = 0; d < 3; ++d) EXPECT_EQ(a.dust_phases[j].x[d], b.dust_phases[j].x[d]);
    EXPECT_EQ(a.dust_phases[j].rho, b.dust_phases[j].rho);
  }
}

double total_mass(const std::vector<double>& m) {
  double s = 0;
  for (double x : m) s += x;
  return s;
}

TEST(PhantomReader, NativeAndHdf5OfTheSameDumpAgreeBitForBit) {
  const SnapshotFile native =
      multigrain::readers::read_snapshot(kFixtures / "dustywave_K1000_00001");
  const SnapshotFile h5 =
      multigrain::readers::read_snapshot(kFixtures / "dustywave_K1000_00001.h5");
  EXPECT_EQ(native.format, "phantom");
  EXPECT_EQ(h5.format, "phantom-h5");
  expect_same(native.snapshot, h5.snapshot);
  // The README's facts: 3456 gas and 3456 dust particles, t = 0.1, hfact 1, box [-0.5, 0.5].
  EXPECT_EQ(native.snapshot.size(), 3456u);
  ASSERT_EQ(native.snapshot.dust_phases.size(), 1u);
  EXPECT_EQ(native.snapshot.dust_phases[0].size(), 3456u);
  EXPECT_NEAR(native.snapshot.t, 0.1, 1e-15);
  EXPECT_EQ(native.header.at("hfact").front(), 1.0);
  EXPECT_EQ(native.lo[0], -0.5);
  EXPECT_EQ(native.hi[0], 0.5);
  // The header's total and dust masses from the particles (mass of type times count).
  const double gas = total_mass(native.snapshot.m);
  const double dust = total_mass(native.snapshot.dust_phases[0].m);
  EXPECT_NEAR(gas + dust, native.header.at("mtot_in").front(), 1e-12 * (gas + dust));
  EXPECT_NEAR(dust, native.header.at("mdust_in").front(), 1e-12 * dust);
  // Density from h: a wave of amplitude 1e-4 about rho = 1.
  for (double rho : native.snapshot.rho) EXPECT_NEAR(rho, 1.0, 5e-3);
}

TEST(PhantomReader, TruncatedOrCorruptedFilesGiveAClearErrorNeverACrash) {
  const std::string good = bytes_of(kFixtures / "dustywave_K1000_00001");
  // Truncations: everywhere in the first records, then spread through the arrays.
  std::vector<std::size_t> cuts;
  for (std::size_t c = 0; c < 400; c += 7) cuts.push_back(c);
  for (std::size_t c = 400; c < good.size(); c += good.size() / 97) cuts.push_back(c);
  for (std::size_t cut : cuts) {
    try {
      multigrain::readers::read_phantom_native_bytes(good.substr(0, cut), "cut");
      ADD_FAILURE() << "a file cut at byte " << cut << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("cut:") == 0) << what;
    }
  }
  EXPECT_THROW(multigrain::readers::read_phantom_native_bytes("", "empty"), std::runtime_error);
  std::string bad_magic = good;
  bad_magic[4] = 0x01;
  try {
    multigrain::readers::read_phantom_native_bytes(bad_magic, "magic");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a little-endian Phantom dump"), std::string::npos);
  }
  // Random byte flips: either read, or a runtime_error; nothing else (ASan watches).
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    std::string flipped = good;
    const std::size_t at =
        rng() % std::min<std::size_t>(good.size(), trial < 200 ? 2000 : good.size());
    flipped[at] = static_cast<char>(rng() & 0xff);
    try {
      multigrain::readers::read_phantom_native_bytes(flipped, "flipped");
    } catch (const std::runtime_error&) {
    }
  }
}

TEST(PhantomReader, UnknownFormatAndMissingFileAreUsageErrors) {
  EXPECT_THROW(multigrain::readers::read_snapshot(kFixtures / "dustywave_K1000_00001", "sph"),
               multigrain::ParameterError);
  EXPECT_THROW(multigrain::readers::read_snapshot(kFixtures / "no-such-file"),
               multigrain::ParameterError);
  EXPECT_THROW(multigrain::readers::read_snapshot(kFixtures / "README.md", "phantom-h5"),
               std::runtime_error);
}

TEST(PhantomReader, TenSpeciesSettlingDumpsHoldEverySpecies) {
  // Committed test data (verification/fixtures/phantom/README.md): a missing file is a failure.
  const fs::path dir = kFixtures / "dustsettle_10grains";
  for (const char* file : {"dustsettle_00000", "dustsettle_00001", "dustsettle_00001.allspecies.h5",
                           "dustsettle_00001.h5"})
    ASSERT_TRUE(fs::is_regular_file(dir / file)) << dir / file << " is missing";
  // At t = 0 each species' dust mass, sum of m eps_j, is the header's mdust_in; one orbit
  // later Phantom's own update (it evolves sqrt(eps/(1 - eps)), not eps) has moved the largest
  // grains' by 3.5e-4 relative (printed, not asserted: it is Phantom's drift, not ours).
  for (const char* dump : {"dustsettle_00000", "dustsettle_00001"}) {
    const SnapshotFile native = multigrain::readers::read_snapshot(dir / dump);
    ASSERT_EQ(native.snapshot.eps.size(), 10u);
    EXPECT_EQ(native.snapshot.size(), 5376u);
    const auto& mdust = native.header.at("mdust_in");
    ASSERT_EQ(mdust.size(), 10u);
    for (std::size_t j = 0; j < 10; ++j) {
      double m = 0;
      for (std::size_t a = 0; a < native.snapshot.size(); ++a)
        m += native.snapshot.m[a] * native.snapshot.eps[j][a];
      if (native.snapshot.t == 0.0) {
        EXPECT_NEAR(m, mdust[j], 1e-12 * mdust[j]) << "species " << j + 1;
      }
      std::printf("%s species %zu: dust mass %.10e, mdust_in %.10e (relative %.1e)\n", dump, j + 1,
                  m, mdust[j], m / mdust[j] - 1);
    }
  }
  // The patched converter's file holds the same ten species as the native dump, bit for bit
  // (one dump suffices: both go through the same reader; this one has evolved for an orbit).
  const SnapshotFile native = multigrain::readers::read_snapshot(dir / "dustsettle_00001");
  const SnapshotFile all =
      multigrain::readers::read_snapshot(dir / "dustsettle_00001.allspecies.h5");
  ASSERT_EQ(all.snapshot.eps.size(), 10u);
  expect_same(native.snapshot, all.snapshot);
  // The stock converter's file holds species 1 only: refused, and the message says why.
  try {
    multigrain::readers::read_snapshot(dir / "dustsettle_00001.h5");
    ADD_FAILURE() << "a one-species stock file was read as ten species";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("stock phantom2hdf5"), std::string::npos) << e.what();
  }
}

TEST(MultigrainReader, SnapshotsRoundTripWithTheirDustPhasesAndParameters) {
  const auto setup = multigrain::scenes::build_scene(
      "dustywave", {{"n", "16"}, {"K", "10,100"}, {"rhod", "0.5,0.5"}, {"tmax", "0.05"}});
  const auto final_state = run_to_end(setup);
  const fs::path path = fs::temp_directory_path() / "multigrain-roundtrip.h5";
  multigrain::readers::SnapshotMetadata meta;
  meta.scene = "dustywave";
  meta.params = {{"K", "10,100"}};
  meta.code_version = "test";
  multigrain::readers::write_multigrain_hdf5(path, final_state, meta);
  const SnapshotFile back = multigrain::readers::read_snapshot(path);
  EXPECT_EQ(back.format, "multigrain");
  EXPECT_EQ(back.scene, "dustywave");
  EXPECT_EQ(back.params.at("K"), "10,100");
  expect_same(final_state, back.snapshot);
  fs::remove(path);
}

TEST(MultigrainReader, NonFiniteOrOutOfRangeValuesAreRefusedNamingDatasetAndParticle) {
  // Before, a NaN density in our own HDF5 was accepted and reached the comparison.
  const auto setup =
      multigrain::scenes::build_scene("dustywave", {{"n", "16"}, {"K", "10"}, {"tmax", "0.01"}});
  const auto final_state = run_to_end(setup);
  multigrain::readers::SnapshotMetadata meta;
  meta.scene = "dustywave";
  meta.code_version = "test";
  const fs::path path = fs::temp_directory_path() / "multigrain-hostile.h5";
  auto refused = [&](multigrain::solver::Snapshot bad, const std::string& expected) {
    multigrain::readers::write_multigrain_hdf5(path, bad, meta);
    try {
      (void)multigrain::readers::read_snapshot(path);
      ADD_FAILURE() << "accepted a file that should be refused: " << expected;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  auto bad = final_state;
  bad.rho[3] = NAN;
  refused(bad, "dataset rho, particle 3");
  bad = final_state;
  bad.m[0] = -1.0;
  refused(bad, "dataset m, particle 0: -1 is not in (0, inf)");
  bad = final_state;
  bad.dust_phases[0].v[0][5] = INFINITY;
  refused(bad, "dataset dust1/vx, particle 5");
  bad = final_state;
  bad.t = NAN;
  refused(bad, "attribute time");
  bad = final_state;
  bad.t = -1.0;
  refused(bad, "attribute time = -1");
  fs::remove(path);
}

TEST(CsvReader, AnyCodesParticlesInTheDocumentedLayoutGiveTheRunsErrors) {
  const auto setup =
      multigrain::scenes::build_scene("dustywave", {{"n", "24"}, {"K", "10"}, {"tmax", "0.05"}});
  const auto final_state = run_to_end(setup);
  const auto& s = final_state;
  const fs::path path = fs::temp_directory_path() / "multigrain-any-code.csv";
  {
    std::ofstream out(path);
    out << "# written by some other code\n# t = " << fmt_full(s.t) << "\n";
    out << "type,x,vx,m,h,rho\n";
    for (std::size_t a = 0; a < s.size(); ++a)
      out << 0 << "," << fmt_full(s.x[0][a]) << "," << fmt_full(s.v[0][a]) << ","
          << fmt_full(s.m[a]) << "," << fmt_full(s.h[a]) << "," << fmt_full(s.rho[a]) << "\n";
    const auto& d = s.dust_phases[0];
    for (std::size_t a = 0; a < d.size(); ++a)
      out << 1 << "," << fmt_full(d.x[0][a]) << "," << fmt_full(d.v[0][a]) << ","
          << fmt_full(d.m[a]) << "," << fmt_full(d.h[a]) << "," << fmt_full(d.rho[a]) << "\n";
  }
  const SnapshotFile back = multigrain::readers::read_snapshot(path);
  EXPECT_EQ(back.format, "csv");
  EXPECT_EQ(back.snapshot.dim, 1);
  const auto a = setup.errors(s), b = setup.errors(back.snapshot);
  for (const auto& [field, n] : a) {
    EXPECT_EQ(n.L1, b.at(field).L1) << field;
    EXPECT_EQ(n.Linf, b.at(field).Linf) << field;
  }
  // Bad rows are errors naming the line and the column.
  {
    std::ofstream out(path);
    out << "# t = 1\nx,vx,m,rho\n0.5,0,1,abc\n";
  }
  try {
    multigrain::readers::read_snapshot(path);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3: column 'rho'"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << "x,vx,m,rho\n0.5,0,1,1\n";
  }
  EXPECT_THROW(multigrain::readers::read_snapshot(path), std::runtime_error);  // no time
  fs::remove(path);
}

}  // namespace
