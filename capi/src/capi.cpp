// The C interface (multigrain/multigrain.h) over the analytic library and the error norms.
#include "multigrain/multigrain.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "multigrain/analytic/problem.hpp"
#include "multigrain/scenes/scenes.hpp"

namespace {

thread_local std::string last_error;

/// "K=1000 amp=1e-4" -> {K: 1000, amp: 1e-4}; a word without '=' or with an empty name is an
/// error naming it.
std::map<std::string, std::string> parse_params(const char* text) {
  std::map<std::string, std::string> out;
  if (text == nullptr) return out;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    const auto eq = word.find('=');
    if (eq == std::string::npos || eq == 0)
      throw multigrain::ParameterError("params: '" + word +
                                       "' is not name=value (as on the command line, no --)");
    out[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return out;
}

/// Runs f, turning any exception into a non-zero return with its message kept.
template <class F>
int guarded(F&& f) {
  try {
    f();
    last_error.clear();
    return 0;
  } catch (const std::exception& e) {
    last_error = e.what();
  } catch (...) {
    last_error = "unknown error";
  }
  return 1;
}

}  // namespace

extern "C" int mg_analytic_evaluate(const char* problem, const char* params, double t,
                                    const double* x, size_t n, const char* column, double* out) {
  return guarded([&] {
    if (problem == nullptr || column == nullptr)
      throw multigrain::ParameterError("problem and column must be given (not NULL)");
    if (n > 0 && (x == nullptr || out == nullptr))
      throw multigrain::ParameterError("x and out must point to n values (not NULL)");
    const std::vector<double> xs(x, x + n);
    const multigrain::Table table =
        multigrain::analytic::evaluate(problem, parse_params(params), t, xs);
    const auto it = std::find(table.names.begin(), table.names.end(), column);
    if (it == table.names.end()) {
      std::string names;
      for (const auto& name : table.names) names += (names.empty() ? "" : ", ") + name;
      throw multigrain::ParameterError(std::string("column '") + column + "' is not one of " +
                                       problem + "'s: " + names);
    }
    const auto& values = table.columns[std::size_t(it - table.names.begin())];
    std::copy(values.begin(), values.end(), out);
  });
}

extern "C" int mg_error_norms(const double* simulated, const double* exact, size_t n, double* l1,
                              double* l2, double* linf) {
  return guarded([&] {
    if (n == 0) throw multigrain::ParameterError("n: 0 values have no norm (at least 1)");
    if (simulated == nullptr || exact == nullptr || l1 == nullptr || l2 == nullptr ||
        linf == nullptr)
      throw multigrain::ParameterError("every pointer must be given (not NULL)");
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(simulated[i]) || !std::isfinite(exact[i]))
        throw multigrain::ParameterError(
            "value " + std::to_string(i) + " is not finite (simulated " +
            std::to_string(simulated[i]) + ", exact " + std::to_string(exact[i]) + ")");
    const multigrain::scenes::Norms norms = multigrain::scenes::error_norms(
        std::vector<double>(simulated, simulated + n), std::vector<double>(exact, exact + n));
    *l1 = norms.L1;
    *l2 = norms.L2;
    *linf = norms.Linf;
  });
}

extern "C" const char* mg_last_error(void) {
  return last_error.c_str();
}
