// A dimension-independent copy of the particle state in original particle order, for output,
// error norms and conservation diagnostics (its HDF5 form: readers/multigrain_snapshot.hpp).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

namespace multigrain::solver {

struct Snapshot {
  int dim = 1;
  double t = 0.0;
  long step = 0;
  std::array<std::vector<double>, 3> x, v;  // only the first `dim` are filled
  std::vector<double> m, h, rho, u;         // u empty when isothermal
  std::vector<std::vector<double>> eps;     // one-fluid dust fraction per species (or none)
  /// Two-fluid dust phases, each in its original particle order (empty otherwise).
  struct Phase {
    std::array<std::vector<double>, 3> x, v;
    std::vector<double> m, h, rho;
    [[nodiscard]] std::size_t size() const { return m.size(); }
  };
  std::vector<Phase> dust_phases;
  /// Restart data, in checkpoints only (RunOptions::on_checkpoint): exact arrays the fields
  /// above do not hold (accelerations, field rates, theta_j), in original particle order, by
  /// name ("gas.a0", "gas.rate.u", "dust1.a0", ...), and numbers (time-step bounds, the
  /// run's own state). Written to the HDF5 group "restart".
  std::map<std::string, std::vector<double>> restart;
  std::map<std::string, double> restart_numbers;
  [[nodiscard]] std::size_t size() const { return m.size(); }
};

/// The first field in which two snapshots differ, value for value (time, step, dimension,
/// every particle array, the dust phases, the restart data), as a name ("x0", "dust phase 1
/// v0", "restart gas.a0"), or "" when they are identical. For the restart tests.
std::string first_difference(const Snapshot& a, const Snapshot& b);

}  // namespace multigrain::solver
