// Snapshots compared field by field (see snapshot.hpp); the HDF5 format is the readers'
// (readers/multigrain_snapshot.hpp).
#include "multigrain/solver/snapshot.hpp"

#include <vector>

namespace multigrain::solver {
std::string first_difference(const Snapshot& a, const Snapshot& b) {
  if (a.t != b.t) return "t";
  if (a.step != b.step) return "step";
  if (a.dim != b.dim) return "dimensions";
  // The fields a set (the gas, or a dust phase) shares.
  const auto set_difference = [](const auto& p, const auto& q,
                                 const std::string& prefix) -> std::string {
    for (int d = 0; d < 3; ++d) {
      if (p.x[d] != q.x[d]) return prefix + "x" + std::to_string(d);
      if (p.v[d] != q.v[d]) return prefix + "v" + std::to_string(d);
    }
    if (p.m != q.m) return prefix + "m";
    if (p.h != q.h) return prefix + "h";
    if (p.rho != q.rho) return prefix + "rho";
    return "";
  };
  if (auto gas = set_difference(a, b, ""); !gas.empty()) return gas;
  if (a.u != b.u) return "u";
  if (a.eps != b.eps) return "eps";
  if (a.dust_phases.size() != b.dust_phases.size()) return "dust phases";
  for (std::size_t j = 0; j < a.dust_phases.size(); ++j)
    if (auto phase = set_difference(a.dust_phases[j], b.dust_phases[j],
                                    "dust phase " + std::to_string(j + 1) + " ");
        !phase.empty())
      return phase;
  for (const auto& [name, values] : a.restart) {
    const auto it = b.restart.find(name);
    if (it == b.restart.end() || it->second != values) return "restart " + name;
  }
  if (a.restart.size() != b.restart.size()) return "restart arrays";
  if (a.restart_numbers != b.restart_numbers) return "restart numbers";
  return "";
}

}  // namespace multigrain::solver
