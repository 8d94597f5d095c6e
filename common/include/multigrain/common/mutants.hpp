// Mutants: deliberate faults that the verification studies must catch (mutation testing,
// verification/mutation_test.sh). They exist only in a build configured with
// -DMULTIGRAIN_MUTANTS=ON (the `mutants` preset, built beside the release one); there the
// environment variable MULTIGRAIN_MUTANT names the one fault a process runs with. Every other
// build has no mutant: its factors are compile-time ones and fold away.
#pragma once

#include <string_view>
#include <vector>

namespace multigrain::mutants {

/// Every mutant, by name, with what it breaks.
struct Mutant {
  std::string_view name, what;
};
const std::vector<Mutant>& catalogue();

#if defined(MULTIGRAIN_MUTANTS)
/// True when this process runs as mutant `name` (MULTIGRAIN_MUTANT, read once; a name that is
/// not in the catalogue stops the process with a message and exit status 2).
bool active(std::string_view name);
/// `wrong` when this process runs as mutant `name`, else exactly 1.
inline double factor(std::string_view name, double wrong) { return active(name) ? wrong : 1.0; }
#endif

/// The mutant this process runs as ("" when none, and always in a build without mutants).
std::string_view current();

}  // namespace multigrain::mutants
