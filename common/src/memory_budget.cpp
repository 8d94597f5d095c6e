// The size check before allocation (memory_budget.hpp).
#include "multigrain/common/memory_budget.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "multigrain/common/params.hpp"

namespace multigrain {

double available_memory_bytes() {
  double available = std::numeric_limits<double>::infinity();
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.starts_with("MemAvailable:")) {
      std::istringstream in(line.substr(13));
      double kb = 0;
      if (in >> kb && kb > 0) available = kb * 1024.0;
    }
  if (const char* limit = std::getenv("MULTIGRAIN_MAX_MEMORY")) {
    char* end = nullptr;
    const double bytes = std::strtod(limit, &end);
    if (end == limit || *end != '\0' || !std::isfinite(bytes) || bytes <= 0)
      throw ParameterError(fmt::format(
          "environment MULTIGRAIN_MAX_MEMORY: '{}' is not a number of bytes in (0, inf)", limit));
    available = std::min(available, bytes);
  }
  return available;
}

void check_particle_budget(double particles, int dim, const std::string& what) {
  check_run_budget(particles, 0.0, dim, what);
}

void check_run_budget(double particles, double species_particles, int dim,
                      const std::string& what) {
  const double need =
      particles * bytes_per_particle(dim) + species_particles * kBytesPerParticleSpecies;
  const double have = available_memory_bytes();
  if (std::isgreater(need, have))
    throw ParameterError(fmt::format(
        "{}: {:.3g} particles would need about {:.3g} GB of memory, more than the {:.3g} GB "
        "available (estimated at {:.0f} bytes per particle and {:.0f} per particle and one-fluid "
        "species; MULTIGRAIN_MAX_MEMORY lowers the limit)",
        what, particles, need / 1e9, have / 1e9, bytes_per_particle(dim),
        kBytesPerParticleSpecies));
}

}  // namespace multigrain
