// The pass-order check of the solver (see solver.hpp).
#include "multigrain/solver/solver.hpp"

#include <set>

namespace multigrain::solver {

void check_pass_order(const std::vector<PassInfo>& order) {
  std::set<std::string_view> present, done;
  for (const auto& pass : order) present.insert(pass.name);
  for (const auto& pass : order) {
    for (std::string_view read : pass.reads) {
      const auto dot = read.find('.');
      if (dot == std::string_view::npos) continue;  // persistent state of the set
      const std::string_view producer = read.substr(0, dot);
      if (present.count(producer) && !done.count(producer) && producer != pass.name)
        throw std::logic_error("pass order: '" + std::string(pass.name) + "' reads '" +
                               std::string(read) + "' before '" + std::string(producer) +
                               "' has run");
    }
    done.insert(pass.name);
  }
}

}  // namespace multigrain::solver
