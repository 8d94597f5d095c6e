// Debug builds of the tests trap floating-point exceptions: an invalid operation (a NaN made
// from numbers), a division by zero or an overflow stops the test with SIGFPE at the
// instruction that made it, instead of a NaN surfacing later. Linked into every test program
// when MULTIGRAIN_FP_TRAPS is on (the debug preset); a test that makes a NaN on purpose
// suspends the traps around it (FpTrapsSuspended).
#include <fenv.h>

#include "fp_traps.hpp"

namespace multigrain::test_support {
namespace {
constexpr int kTrapped = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;
const bool kTrapsOn = [] { return feenableexcept(kTrapped) != -1; }();
}  // namespace

FpTrapsSuspended::FpTrapsSuspended() : previous_(fedisableexcept(kTrapped)) {}
FpTrapsSuspended::~FpTrapsSuspended() {
  feclearexcept(FE_ALL_EXCEPT);
  if (previous_ > 0) feenableexcept(previous_);
}
bool fp_traps_on() {
  return kTrapsOn;
}

}  // namespace multigrain::test_support
