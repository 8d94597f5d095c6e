// `multigrain check` on Phantom dumps of the problems its fixtures do not cover (dustybox, the
// shock tubes, diffusion): synthetic native dumps in Phantom's layout whose particles carry the
// exact solution, so that every error is at the level of Phantom's float32 h when the header's
// parameters are mapped right (and far above it when one is wrong, which each test also shows).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include "multigrain/check/check.hpp"

#include "multigrain/analytic/problem.hpp"
#include "multigrain/common/params.hpp"
#include "phantom_writer.hpp"

namespace {

namespace fs = std::filesystem;
using multigrain::testing::PhantomDump;
using nlohmann::json;

/// A dump written to the test's temporary directory.
fs::path write_dump(const PhantomDump& dump, const std::string& name) {
  const fs::path path = fs::path(::testing::TempDir()) / name;
  std::ofstream(path, std::ios::binary) << dump.bytes();
  return path;
}

multigrain::Table exact(const std::string& problem, const std::map<std::string, std::string>& p,
                        double t, const std::vector<double>& x) {
  const auto& spec = multigrain::analytic::find_problem(problem);
  return spec.evaluate(multigrain::ParamValues::parse(spec.params, p), t, x);
}

void set_box(PhantomDump& d, double half) {
  for (const char* axis : {"x", "y", "z"}) {
    d.reals.emplace_back(std::string(axis) + "min", -half);
    d.reals.emplace_back(std::string(axis) + "max", half);
  }
}

/// Appends one particle set at positions (x, y, z) of type `type`.
struct Particles {
  std::vector<double> x, y, z, vx, u;
  std::vector<float> h;
  std::vector<std::int8_t> type;
  void add(std::int8_t t, double px, double py, double pz, double v, double h_value,
           double u_value) {
    type.push_back(t);
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    vx.push_back(v);
    h.push_back(float(h_value));
    u.push_back(u_value);
  }
  void into(PhantomDump& d, bool with_u) const {
    d.itype = type;
    d.h = h;
    d.arrays = {{"x", x},
                {"y", y},
                {"z", z},
                {"vx", vx},
                {"vy", std::vector<double>(x.size(), 0.0)},
                {"vz", std::vector<double>(x.size(), 0.0)}};
    if (with_u) d.arrays.emplace_back("u", u);
  }
};

double param(const json& j, const std::string& name) {
  return std::stod(j.at("params").at(name).get<std::string>());
}

double error_of(const json& j, const std::string& field) {
  return j.at("errors").at(field).at("L1").get<double>();
}

// ---- dustybox: densities from the masses over the box, initial velocities from the header ----

PhantomDump dustybox_dump(double t, double totmom) {
  // Two phases with K = 1 and 10 in a unit box of 6^3 particles per set, gas at rest and the
  // dust at v = 1 initially (Phantom's setup_dustybox), so |P| = (0.5 + 1.5) * 1.
  const int n = 6;
  const double rho_g = 1.0, rho_d[2] = {0.5, 1.5}, hfact = 1.2, dx = 1.0 / n;
  const auto v = exact(
      "dustybox", {{"rhog", "1"}, {"rhod", "0.5,1.5"}, {"K", "1,10"}, {"vg", "0"}, {"vd", "1"}}, t,
      {0.0});
  PhantomDump d;
  const double m_g = rho_g / (n * n * n);
  d.set_types({{1, n * n * n}, {7, n * n * n}, {8, n * n * n}},
              {{1, m_g}, {7, rho_d[0] / (n * n * n)}, {8, rho_d[1] / (n * n * n)}}, 2, 0);
  d.int4s = {{"iexternalforce", 0}, {"ieos", 1}};
  d.reals.insert(d.reals.begin(), {{"gamma", 1.0}, {"RK2", 1.5}, {"time", t}, {"hfact", hfact}});
  set_box(d, 0.5);
  d.reals.emplace_back("totmom_in", totmom);
  d.real8s = {{"udist", 1.0}, {"umass", 1.0}, {"utime", 1.0}};
  Particles p;
  const char* columns[3] = {"v_g", "v_d1", "v_d2"};
  for (int set = 0; set < 3; ++set) {
    const double rho = set == 0 ? rho_g : rho_d[set - 1];
    const double m = rho / (n * n * n), h = hfact * std::cbrt(m / rho);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          p.add(std::int8_t(set == 0 ? 1 : 6 + set), -0.5 + (i + 0.5) * dx, -0.5 + (j + 0.5) * dx,
                -0.5 + (k + 0.5) * dx, v.column(columns[set])[0], h, 0.0);
  }
  p.into(d, false);
  return d;
}

TEST(CheckPhantom, DustyboxTakesDensitiesAndTheInitialDustVelocityFromTheDump) {
  const auto path = write_dump(dustybox_dump(0.5, 2.0), "dustybox_00001");
  const json j = multigrain::check::check_snapshot("dustybox", {{"K", "1,10"}}, path, "phantom");
  EXPECT_NEAR(param(j, "rhog"), 1.0, 1e-14);
  EXPECT_NEAR(param(j, "vd"), 1.0, 1e-14);
  EXPECT_EQ(j.at("params").at("tmax"), "0.5");
  EXPECT_TRUE(j.at("param_sources").at("vd").get<std::string>().starts_with("file (totmom_in"));
  EXPECT_EQ(j.at("param_sources").at("K"), "given");
  for (const char* field : {"v_g", "v_d1", "v_d2"}) EXPECT_LT(error_of(j, field), 1e-14) << field;
  // A wrong initial velocity is seen: the mapping is what makes the errors vanish.
  const json wrong = multigrain::check::check_snapshot("dustybox", {{"K", "1,10"}, {"vd", "0.9"}},
                                                       path, "phantom");
  EXPECT_GT(error_of(wrong, "v_d2"), 1e-3);
}

TEST(CheckPhantom, DustyboxAtTimeZeroTakesEachPhasesMeanVelocity) {
  const auto path = write_dump(dustybox_dump(0.0, 2.0), "dustybox_00000");
  const json j = multigrain::check::check_snapshot("dustybox", {{"K", "1,10"}}, path, "phantom");
  EXPECT_EQ(param(j, "vg"), 0.0);
  EXPECT_EQ(j.at("param_sources").at("vd"), "file (mean velocities at t = 0)");
  for (const char* field : {"v_g", "v_d1", "v_d2"}) EXPECT_EQ(error_of(j, field), 0.0) << field;
}

// ---- shock tubes: gamma (and the dust-to-gas ratio) from the header, the interface at 0 ------

/// A 3D tube along x in [-0.75, 0.75] (beyond 0.5 Phantom's boundary particles, not compared),
/// particles spaced evenly with the exact state at t; h from the exact density, in float32.
PhantomDump shock_dump(const std::string& problem, double gamma, double dtg, double t,
                       bool with_dust) {
  const double hfact = 1.2, m = 1e-3;
  std::map<std::string, std::string> p = {{"gamma", fmt::format("{}", gamma)}};
  if (problem == "dustyshock") p["dtg"] = fmt::format("{}", dtg);
  std::vector<double> x;
  for (int i = 0; i < 600; ++i) x.push_back(-0.75 + (i + 0.5) * 1.5 / 600);
  const auto ref = exact(problem, p, t, x);
  PhantomDump d;
  const auto count = std::int64_t(x.size());
  d.set_types(with_dust ? std::map<int, std::int64_t>{{1, count}, {7, count}}
                        : std::map<int, std::int64_t>{{1, count}},
              {{1, m}, {7, m}}, with_dust ? 1 : 0, 0);
  d.int4s = {{"iexternalforce", 0}, {"ieos", 2}};
  d.reals.insert(d.reals.begin(), {{"gamma", gamma}, {"RK2", 0.0}, {"time", t}, {"hfact", hfact}});
  d.reals.insert(d.reals.end(), {{"xmin", -0.75},
                                 {"xmax", 0.75},
                                 {"ymin", -0.05},
                                 {"ymax", 0.05},
                                 {"zmin", -0.05},
                                 {"zmax", 0.05}});
  // The header's initial masses carry the dust-to-gas ratio (the particle masses here do not).
  d.reals.emplace_back("mtot_in", 1.0 + dtg);
  d.reals.emplace_back("mdust_in", with_dust ? dtg : 0.0);
  d.real8s = {{"udist", 1.0}, {"umass", 1.0}, {"utime", 1.0}};
  Particles parts;
  for (std::size_t i = 0; i < x.size(); ++i)
    parts.add(1, x[i], 0.0, 0.0, ref.column("v_g")[i],
              hfact * std::cbrt(m / ref.column("rho_g")[i]), ref.column("u_g")[i]);
  if (with_dust)
    for (std::size_t i = 0; i < x.size(); ++i)
      parts.add(7, x[i], 0.0, 0.0, ref.column("v_d")[i],
                hfact * std::cbrt(m / ref.column("rho_d")[i]), 0.0);
  parts.into(d, true);
  return d;
}

TEST(CheckPhantom, SodTakesGammaFromTheDumpAndPutsTheInterfaceAtZero) {
  const auto path = write_dump(shock_dump("sod", 5.0 / 3.0, 0.0, 0.15, false), "sod_00001");
  const json j = multigrain::check::check_snapshot("sod", {}, path, "phantom");
  EXPECT_EQ(j.at("param_sources").at("gamma"), "file");
  EXPECT_EQ(j.at("param_sources").at("tmax"), "file (time)");
  // float32 h: rho to ~3e-7 relative; the velocity and u are stored exactly.
  EXPECT_LT(error_of(j, "rho_g"), 1e-6);
  EXPECT_LT(error_of(j, "v_g"), 1e-15);
  EXPECT_LT(error_of(j, "u_g"), 1e-15);
  const json wrong = multigrain::check::check_snapshot("sod", {{"gamma", "1.4"}}, path, "phantom");
  EXPECT_GT(error_of(wrong, "u_g"), 1e-3);
}

TEST(CheckPhantom, DustyshockTakesTheDustToGasRatioFromTheHeadersMasses) {
  const auto path = write_dump(shock_dump("dustyshock", 1.4, 0.5, 0.1, true), "dustyshock_00001");
  const json j = multigrain::check::check_snapshot("dustyshock", {}, path, "phantom");
  EXPECT_EQ(j.at("params").at("dtg"), "0.5");
  EXPECT_EQ(j.at("params").at("gamma"), "1.4");
  for (const char* field : {"rho_g", "rho_d"}) EXPECT_LT(error_of(j, field), 1e-6) << field;
  for (const char* field : {"v_g", "v_d"}) EXPECT_LT(error_of(j, field), 1e-15) << field;
  const json wrong =
      multigrain::check::check_snapshot("dustyshock", {{"dtg", "1"}}, path, "phantom");
  EXPECT_GT(error_of(wrong, "rho_d"), 1e-3);
}

TEST(CheckPhantom, AnAdiabaticProblemRefusesADumpWithoutInternalEnergy) {
  PhantomDump d = shock_dump("sod", 5.0 / 3.0, 0.0, 0.15, false);
  d.arrays.pop_back();  // no u, as an isothermal Phantom build writes
  const auto path = write_dump(d, "sod_isothermal_00001");
  try {
    multigrain::check::check_snapshot("sod", {}, path, "phantom");
    FAIL() << "no error";
  } catch (const multigrain::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("no internal energy"), std::string::npos) << e.what();
  }
}

// ---- diffusion: the box side, the isothermal sound speed and the species from the dump ------

TEST(CheckPhantom, DiffusionTakesTheBoxAndTheSoundSpeedFromTheDump) {
  // One-fluid, two species sharing eps (Phantom's dustfrac per species), c_s = 2 (RK2 = 3/2
  // polyk = 6), box side 1.5, t = 0.05.
  const int n = 12;
  const double L = 1.5, dx = L / n, t = 0.05, hfact = 1.2, rho = 1.0;
  const double m = rho * L * L * L / (n * n * n);
  PhantomDump d;
  d.set_types({{1, n * n * n}}, {{1, m}}, 0, 2);
  d.int4s = {{"iexternalforce", 0}, {"ieos", 1}};
  d.reals.insert(d.reals.begin(), {{"gamma", 1.0}, {"RK2", 6.0}, {"time", t}, {"hfact", hfact}});
  set_box(d, 0.5 * L);
  d.real8s = {{"udist", 1.0}, {"umass", 1.0}, {"utime", 1.0}};
  std::vector<double> x, y, z, r;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        x.push_back(-0.5 * L + (i + 0.5) * dx);
        y.push_back(-0.5 * L + (j + 0.5) * dx);
        z.push_back(-0.5 * L + (k + 0.5) * dx);
        r.push_back(std::sqrt(x.back() * x.back() + y.back() * y.back() + z.back() * z.back()));
      }
  const auto eps = exact("diffusion", {{"dim", "3"}, {"cs", "2"}, {"ts", "0.1"}}, t, r);
  std::vector<double> half = eps.column("eps");
  for (double& e : half) e *= 0.5;
  d.itype.clear();  // one type: Phantom writes no itype array
  d.h.assign(x.size(), float(hfact * std::cbrt(m / rho)));
  d.arrays = {{"x", x},
              {"y", y},
              {"z", z},
              {"dustfrac", half},
              {"dustfrac", half},
              {"vx", std::vector<double>(x.size(), 0.0)},
              {"vy", std::vector<double>(x.size(), 0.0)},
              {"vz", std::vector<double>(x.size(), 0.0)}};
  const auto path = write_dump(d, "dustydiffuse_00001");
  const json j = multigrain::check::check_snapshot("diffusion", {{"ts", "0.1"}}, path, "phantom");
  EXPECT_NEAR(param(j, "L"), 1.5, 1e-14);
  EXPECT_NEAR(param(j, "cs"), 2.0, 1e-14);
  EXPECT_EQ(param(j, "species"), 2.0);
  EXPECT_EQ(j.at("param_sources").at("cs"), "file (sqrt(2/3 RK2), Phantom's polyk)");
  EXPECT_LT(error_of(j, "eps"), 1e-15);
  const json wrong =
      multigrain::check::check_snapshot("diffusion", {{"ts", "0.1"}, {"cs", "1"}}, path, "phantom");
  EXPECT_GT(error_of(wrong, "eps"), 1e-5);
}

}  // namespace
