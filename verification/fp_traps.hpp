// Floating-point exception traps of the debug test builds (fp_traps.cpp).
#pragma once

namespace multigrain::test_support {

/// Suspends the traps for its lifetime (a test that makes a NaN or an infinity on purpose).
class FpTrapsSuspended {
 public:
  FpTrapsSuspended();
  ~FpTrapsSuspended();
  FpTrapsSuspended(const FpTrapsSuspended&) = delete;
  FpTrapsSuspended& operator=(const FpTrapsSuspended&) = delete;

 private:
  int previous_;
};

bool fp_traps_on();

}  // namespace multigrain::test_support
