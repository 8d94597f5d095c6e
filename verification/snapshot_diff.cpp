// snapshot_diff A.h5 B.h5: compares two multigrain snapshots value for value (time, step,
// every particle field, dust phases, restart data) and names the first difference; exit 0 when
// they are identical, 1 when they differ, 2 on bad input. For the restart tests.
#include <cstdio>
#include <exception>

#include "multigrain/readers/readers.hpp"

namespace {

template <class A>
bool same(const char* what, const A& a, const A& b) {
  if (a == b) return true;
  std::printf("differ: %s\n", what);
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: snapshot_diff A.h5 B.h5\n");
    return 2;
  }
  try {
    const auto a = multigrain::readers::read_multigrain_hdf5(argv[1]).snapshot;
    const auto b = multigrain::readers::read_multigrain_hdf5(argv[2]).snapshot;
    bool ok = same("t", a.t, b.t) && same("step", a.step, b.step) && same("dim", a.dim, b.dim);
    for (int d = 0; ok && d < 3; ++d) ok = same("x", a.x[d], b.x[d]) && same("v", a.v[d], b.v[d]);
    ok = ok && same("m", a.m, b.m) && same("h", a.h, b.h) && same("rho", a.rho, b.rho) &&
         same("u", a.u, b.u) && same("eps", a.eps, b.eps) &&
         same("dust phases", a.dust_phases.size(), b.dust_phases.size());
    for (std::size_t j = 0; ok && j < a.dust_phases.size(); ++j) {
      const auto &p = a.dust_phases[j], &q = b.dust_phases[j];
      for (int d = 0; ok && d < 3; ++d)
        ok = same("dust x", p.x[d], q.x[d]) && same("dust v", p.v[d], q.v[d]);
      ok = ok && same("dust h", p.h, q.h) && same("dust rho", p.rho, q.rho);
    }
    for (const auto& [name, values] : a.restart) {
      if (!ok) break;
      const auto it = b.restart.find(name);
      ok = same(name.c_str(), values, it == b.restart.end() ? decltype(values){} : it->second);
    }
    if (ok) std::printf("identical\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "snapshot_diff: %s\n", e.what());
    return 2;
  }
}
