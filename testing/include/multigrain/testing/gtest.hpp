// GoogleTest helpers for a user's own tests of their SPH dust code: "this snapshot matches this
// exact solution within a bound" and "these errors converge at order p", as assertion results
// whose failure message gives the measured numbers. Header-only; the caller links GoogleTest.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "multigrain/check/check.hpp"
#include "multigrain/studies/studies.hpp"

namespace multigrain::testing {

/// Whether the snapshot at `path`, checked against `problem` with `params` (multigrain::check,
/// the norms of `multigrain check`), has the error `norm` (L1, L2 or Linf) of `field` at most
/// `bound`. A field that is missing or compared at no particle is a failure, never a pass.
inline ::testing::AssertionResult SnapshotMatches(const std::string& problem,
                                                  const std::map<std::string, std::string>& params,
                                                  const std::string& path, const std::string& field,
                                                  const std::string& norm, double bound,
                                                  const std::string& format = "auto") {
  const nlohmann::json result = check::check_snapshot(problem, params, path, format);
  const auto& errors = result.at("errors");
  if (!errors.contains(field))
    return ::testing::AssertionFailure() << path << ": no field '" << field << "' compared with "
                                         << problem << " (fields: " << errors.dump() << ")";
  const nlohmann::json& f = errors.at(field);
  const double value = f.at(norm).get<double>();
  const auto points = f.at("points").get<long>();
  std::ostringstream what;
  what << path << ": " << norm << "(" << field << ") = " << value << " against " << problem
       << " over " << points << " particles; bound " << bound;
  if (points > 0 && std::isfinite(value) && value <= bound)
    return ::testing::AssertionSuccess() << what.str();
  return ::testing::AssertionFailure() << what.str();
}

/// Whether `errors` fall with `resolution` at order `order` +- `tolerance`: the order is minus
/// the least-squares slope of log(error) against log(resolution) (studies::fit_order). At least two
/// points, all positive and finite; the message gives the fitted order and its standard error.
inline ::testing::AssertionResult ConvergesAtOrder(const std::vector<double>& resolution,
                                                   const std::vector<double>& errors, double order,
                                                   double tolerance) {
  const std::size_t n = resolution.size();
  if (n < 2 || errors.size() != n)
    return ::testing::AssertionFailure() << "need two or more resolutions with one error each ("
                                         << n << " resolutions, " << errors.size() << " errors)";
  for (std::size_t i = 0; i < n; ++i)
    if (!(resolution[i] > 0) || !(errors[i] > 0) || !std::isfinite(errors[i]))
      return ::testing::AssertionFailure() << "resolution " << resolution[i] << " has error "
                                           << errors[i] << ": not positive and finite";
  // The studies' own fit (multigrain verify's order checks), so both judge alike.
  const auto [fitted, sigma] = studies::fit_order(resolution, errors);
  std::ostringstream what;
  what << "fitted order " << fitted << " +- " << sigma << " over " << n << " resolutions; expected "
       << order << " +- " << tolerance;
  if (std::abs(fitted - order) <= tolerance) return ::testing::AssertionSuccess() << what.str();
  return ::testing::AssertionFailure() << what.str();
}

}  // namespace multigrain::testing
