// snapshot_diff A.h5 B.h5: compares two multigrain snapshots value for value (time, step,
// every particle field, dust phases, restart data) and names the first difference; exit 0 when
// they are identical, 1 when they differ, 2 on bad input. For the restart tests.
#include <cstdio>
#include <exception>
#include <string>

#include "multigrain/readers/readers.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: snapshot_diff A.h5 B.h5\n");
    return 2;
  }
  try {
    const auto a = multigrain::readers::read_multigrain_hdf5(argv[1]).snapshot;
    const auto b = multigrain::readers::read_multigrain_hdf5(argv[2]).snapshot;
    const std::string difference = multigrain::solver::first_difference(a, b);
    if (difference.empty()) {
      std::printf("identical\n");
      return 0;
    }
    std::printf("differ: %s\n", difference.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "snapshot_diff: %s\n", e.what());
    return 2;
  }
}
