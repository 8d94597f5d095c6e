// A run's size against the machine before anything is allocated: a particle count that cannot
// fit is refused with the memory it would need, instead of allocating until std::bad_alloc.
#pragma once

#include <string>

namespace multigrain {

/// Bytes a particle costs a run in `dim` dimensions, all arrays and its neighbour-list entries
/// included: an upper estimate (~60 neighbours with a skin in 3D, 8-byte fields, scratch), so
/// that a refusal is never of a run that fits: 512, 1024, 2048.
inline double bytes_per_particle(int dim) {
  return dim <= 1 ? 512.0 : dim == 2 ? 1024.0 : 2048.0;
}
/// Bytes each one-fluid dust species adds to a mixture particle: its dust variable, rates,
/// predictor and flux scratch, 16 fields of 8 bytes (an upper estimate, as above).
inline constexpr double kBytesPerParticleSpecies = 128.0;

/// The memory this process may use: MemAvailable of /proc/meminfo, or $MULTIGRAIN_MAX_MEMORY
/// (bytes) when set and smaller. Infinity when neither can be read.
double available_memory_bytes();

/// Throws ParameterError when `particles` (as a double: a count that overflows an int is
/// caught too) would need more than the available memory; `what` names the parameters that set
/// the count (e.g. "--n 100000 in 3D").
void check_particle_budget(double particles, int dim, const std::string& what);
/// The same for a whole run: `particles` of every set, `species_particles` the mixture
/// particles times their one-fluid species (each costs kBytesPerParticleSpecies more).
void check_run_budget(double particles, double species_particles, int dim, const std::string& what);

}  // namespace multigrain
