// Writes the fuzzers' seed corpus (verification/fuzz/corpus): small Phantom dumps in the
// layout of the real fixtures (two-fluid with u, one-fluid with three dust fractions and no
// itype, one with a dead particle), CSV files of each documented column set, and parameter
// lines of each kind. Run once when the formats change: make_corpus <corpus dir>.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../readers/phantom_writer.hpp"

namespace {

namespace fs = std::filesystem;
using multigrain::testing::PhantomDump;

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

PhantomDump small_dump(int gas, int dust, int nsmall, bool with_u) {
  PhantomDump d;
  std::map<int, std::int64_t> count = {{1, gas}};
  if (dust > 0) count[7] = dust;
  d.set_types(count, {{1, 1e-3}, {7, 1e-3}}, dust > 0 ? 1 : 0, nsmall);
  d.int4s = {{"iexternalforce", 0}, {"ieos", with_u ? 2 : 1}};
  d.reals.insert(
      d.reals.begin(),
      {{"gamma", 5.0 / 3.0}, {"RK2", 1.5}, {"time", 0.1}, {"hfact", 1.0}, {"rhozero", 1.0}});
  for (const char* axis : {"x", "y", "z"}) {
    d.reals.emplace_back(std::string(axis) + "min", -0.5);
    d.reals.emplace_back(std::string(axis) + "max", 0.5);
  }
  d.reals.insert(d.reals.end(), {{"mtot_in", 2e-3 * gas},
                                 {"mdust_in", 1e-3 * dust},
                                 {"totmom_in", 1e-3},
                                 {"grainsize", 1e-5},
                                 {"graindens", 3.0}});
  d.real8s = {{"udist", 1.0}, {"umass", 1.0}, {"utime", 1.0}};
  const int n = gas + dust;
  std::vector<double> x(n), zero(n, 0.0), u(n, 0.9), eps(n, 0.01);
  for (int a = 0; a < n; ++a) x[a] = -0.5 + (a % gas + 0.5) / gas;
  if (dust > 0)
    for (int a = 0; a < n; ++a) d.itype.push_back(std::int8_t(a < gas ? 1 : 7));
  d.h.assign(n, 0.3f);
  d.arrays = {{"x", x}, {"y", zero}, {"z", zero}};
  for (int j = 0; j < nsmall; ++j) d.arrays.emplace_back("dustfrac", eps);
  d.arrays.insert(d.arrays.end(), {{"vx", x}, {"vy", zero}, {"vz", zero}});
  if (with_u) d.arrays.emplace_back("u", u);
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_corpus <corpus dir>\n");
    return 2;
  }
  const fs::path dir = argv[1];
  write(dir / "phantom" / "twofluid_adiabatic", small_dump(8, 8, 0, true).bytes());
  write(dir / "phantom" / "onefluid_three_species", small_dump(8, 0, 3, false).bytes());
  PhantomDump dead = small_dump(4, 4, 0, true);
  dead.h[2] = -0.3f;
  write(dir / "phantom" / "dead_particle", dead.bytes());
  write(dir / "csv" / "gas_1d.csv",
        "# t = 0.5\nx,vx,m,rho,h\n0.1,0.2,0.01,1,0.02\n0.2,0.1,0.01,1.1,0.02\n");
  write(dir / "csv" / "twofluid_3d.csv",
        "# t = 0.1\ntype,x,y,z,vx,vy,vz,m,rho,h,u\n0,0,0,0,1e-4,0,0,1,1,0.1,0.9\n"
        "1,0.5,0,0,-1e-4,0,0,1,1,0.1,0\n");
  write(dir / "csv" / "onefluid.csv",
        "# comment\n# t = "
        "2\nx,y,vx,vy,m,rho,eps1,eps2\n0,0,0,0,1,1,0.01,0.02\n1,1,0,0,1,1,0.03,0.04\n");
  write(dir / "params" / "numbers", "K=1e3\ncdrag=1\nvd=-2.5\nn=32\nalpha=0\n");
  write(dir / "params" / "lists", "rhod=0.1,1,10\nx=-0.5:0.5:11\n");
  write(dir / "params" / "choice", "eos=adiabatic\nn=4\n");
  return 0;
}
