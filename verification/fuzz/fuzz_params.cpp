// Fuzz target: parameter parsing (what every --option of run, analytic and check goes
// through). The input is lines "name=value" for a table holding each kind of parameter (open
// and closed ranges, integers, lists with start:stop:count, choices). A value is accepted only
// if it is finite and in its range, else it throws ParameterError; an accepted NaN, an
// out-of-range value, any other exception or a crash is a finding.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "multigrain/common/params.hpp"

namespace {

const std::vector<multigrain::ParamSpec>& specs() {
  using namespace multigrain;
  static const std::vector<ParamSpec> table = {
      positive("K", "1000", "density/time", "drag coefficient"),
      number("cdrag", "0.9", "", "fraction", 0.0, 1.0, true, false),
      number("vd", "1", "velocity", "velocity", -1e30, 1e30),
      integer("n", "24", "particles per side", 4, 100000),
      list(positive("rhod", "1", "density", "dust density per phase")),
      list(number("x", "0", "length", "positions", -1e30, 1e30)),
      non_negative("alpha", "0", "", "viscosity"),
      choice("eos", "isothermal", {"isothermal", "adiabatic"}, "equation of state"),
  };
  return table;
}

bool in_range(const multigrain::ParamSpec& s, double v) {
  if (!std::isfinite(v)) return false;
  if (s.lo_open ? v <= s.lo : v < s.lo) return false;
  if (s.hi_open ? v >= s.hi : v > s.hi) return false;
  return !s.integer || v == std::floor(v);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::map<std::string, std::string> given;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    const std::size_t eq = line.find('=');
    if (eq != std::string::npos) given[line.substr(0, eq)] = line.substr(eq + 1);
    start = end + 1;
  }
  try {
    const auto values = multigrain::ParamValues::parse(specs(), given);
    for (const auto& s : specs()) {
      if (s.kind == multigrain::ParamKind::kChoice) {
        const auto& c = values.choice(s.name);
        if (std::find(s.choices.begin(), s.choices.end(), c) == s.choices.end()) std::abort();
        continue;
      }
      for (double v : values.list(s.name))
        if (!in_range(s, v)) std::abort();  // accepted out of range: a finding
      if (s.kind == multigrain::ParamKind::kNumber && values.list(s.name).size() != 1) std::abort();
    }
  } catch (const multigrain::ParameterError&) {
    // The right answer to bad input.
  }
  return 0;
}
