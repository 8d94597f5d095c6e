// bench_counts <pass> <repetitions> [per_side]: one solver pass repeated on a 3D lattice (22^3
// ~ 10^4 particles by default, one thread), for counting under cachegrind. The instructions
// and simulated cache misses of the pass alone are the difference between two repetition
// counts, divided by the extra repetitions and the pairs; benchmarks/compare.py does that. A
// count noise cannot move, for the regression check. Prints the pairs and particles as JSON.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "solver_setup.hpp"

namespace {

using namespace multigrain::bench;

int usage() {
  std::fprintf(stderr,
               "usage: bench_counts <neighbours|density|force|gas-step|onefluid-step-1|"
               "onefluid-step-10|twofluid-step> <repetitions >= 0> [per_side >= 6]\n");
  return 2;
}

template <class Sph, class Work>
int run(Sph& sph, long repetitions, double pairs, Work work) {
  for (long r = 0; r < repetitions; ++r) work(sph);
  std::printf("{\"pairs\": %.0f, \"particles\": %zu, \"repetitions\": %ld}\n", pairs,
              sph.particles().size(), repetitions);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) return usage();
  const std::string pass = argv[1];
  char* end = nullptr;
  const long repetitions = std::strtol(argv[2], &end, 10);
  const int per_side = argc == 4 ? std::atoi(argv[3]) : 22;
  if (*end != '\0' || repetitions < 0 || per_side < 6) return usage();
  const auto step = [](auto& sph) { sph.step(0.5 * sph.timestep()); };
  if (pass == "twofluid-step") {
    auto sph = make_two_fluid_solver(per_side, 1, true, true);
    return run(sph, repetitions, double(sph.neighbours().pairs()), step);
  }
  const std::size_t species = pass == "onefluid-step-1" ? 1 : pass == "onefluid-step-10" ? 10 : 0;
  auto sph = make_solver<3>(per_side, 1, false, species);
  const double pairs = support_pairs(sph);
  if (pass == "neighbours")
    return run(sph, repetitions, pairs, [](auto& s) { s.build_neighbours_pass(); });
  if (pass == "density") return run(sph, repetitions, pairs, [](auto& s) { s.density_pass(); });
  if (pass == "force") return run(sph, repetitions, pairs, [](auto& s) { s.force_pass(); });
  if (pass == "gas-step" || species > 0) return run(sph, repetitions, pairs, step);
  return usage();
}
