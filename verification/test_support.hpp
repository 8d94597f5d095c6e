// Small helpers shared by the verification tests: convergence-order fits and error messages.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "multigrain/common/params.hpp"

namespace multigrain::test_support {

/// Least-squares slope of log(err) against log(n), negated: the convergence order in n.
inline double fitted_order(const std::vector<double>& n, const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = static_cast<double>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double x = std::log(n[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return -(m * sxy - sx * sy) / (m * sxx - sx * sx);
}

/// The ParameterError message thrown by f(), or "(no ParameterError)" if none is thrown.
template <class F>
std::string parameter_error_message(F&& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "(no ParameterError)";
}

}  // namespace multigrain::test_support
