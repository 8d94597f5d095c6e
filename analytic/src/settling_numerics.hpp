// Internal: what the two settling-column solvers (settling.cpp, settling_mixture.cpp) share:
// the slope limiters of their upwind reconstruction (van Leer 1974, JCP 14, 361) and owners of
// GSL's odeiv2 objects.
#pragma once

#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>

#include "multigrain/analytic/settling.hpp"

namespace multigrain::analytic::detail {

// Outflow of species j from a cell is switched off below this fraction of its initial content.
inline constexpr double kDryFraction = 1e-13;

// Limited slope (as a difference across one cell) from the backward and forward differences.
inline double limited_slope(SlopeLimiter limiter, double a, double b) {
  if (limiter == SlopeLimiter::kNone || a * b <= 0) return 0.0;
  switch (limiter) {
    case SlopeLimiter::kMinmod:
      return std::abs(a) < std::abs(b) ? a : b;
    case SlopeLimiter::kVanLeer:
      return 2 * a * b / (a + b);
    case SlopeLimiter::kMC: {
      const double m = std::min({2 * std::abs(a), 2 * std::abs(b), 0.5 * std::abs(a + b)});
      return std::copysign(m, a);
    }
    case SlopeLimiter::kNone:
      break;
  }
  return 0.0;
}

struct StepDeleter {
  void operator()(gsl_odeiv2_step* p) const { gsl_odeiv2_step_free(p); }
};
struct ControlDeleter {
  void operator()(gsl_odeiv2_control* p) const { gsl_odeiv2_control_free(p); }
};
struct EvolveDeleter {
  void operator()(gsl_odeiv2_evolve* p) const { gsl_odeiv2_evolve_free(p); }
};

}  // namespace multigrain::analytic::detail
