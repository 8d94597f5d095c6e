// What a run is judged by: error norms of compared fields (against the exact solution, the
// lattice's own offset removed where it applies) and a shock's oscillations.
#include "scene_support.hpp"

#include "multigrain/solver/dust_variables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace multigrain::scenes {

using namespace multigrain::solver;

namespace detail {

std::map<std::string, std::vector<double>> velocity_oscillations(
    const Comparisons& compared, const std::vector<std::string>& fields) {
  std::map<std::string, std::vector<double>> out;
  for (const std::string& field : fields) {
    const FieldComparison& f = compared.at(field);
    std::vector<std::size_t> order(f.coordinate.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return f.coordinate[a] < f.coordinate[b]; });
    double plateau = 0.0, top = -INFINITY, tv_sim = 0.0, tv_exact = 0.0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      plateau = std::max(plateau, f.exact[order[k]]);
      top = std::max(top, f.simulated[order[k]]);
      if (k > 0) {
        tv_sim += std::abs(f.simulated[order[k]] - f.simulated[order[k - 1]]);
        tv_exact += std::abs(f.exact[order[k]] - f.exact[order[k - 1]]);
      }
    }
    const bool ok = plateau > 0 && order.size() > 1;
    out["shock_overshoot"].push_back(ok ? (top - plateau) / plateau : NAN);
    out["shock_tv_excess"].push_back(ok ? (tv_sim - tv_exact) / plateau : NAN);
  }
  return out;
}

}  // namespace detail

Norms error_norms(const std::vector<double>& simulated, const std::vector<double>& exact) {
  Norms nrm;
  nrm.count = simulated.size();
  for (std::size_t i = 0; i < simulated.size(); ++i) {
    const double e = std::abs(simulated[i] - exact[i]);
    nrm.L1 += e;
    nrm.L2 += e * e;
    nrm.Linf = std::max(nrm.Linf, e);
  }
  if (nrm.count > 0) {
    nrm.L1 /= double(nrm.count);
    nrm.L2 = std::sqrt(nrm.L2 / double(nrm.count));
  }
  return nrm;
}

std::map<std::string, Norms> error_norms(const Comparisons& comparisons) {
  std::map<std::string, Norms> norms;
  for (const auto& [name, c] : comparisons) {
    Norms n = error_norms(c.simulated, c.exact);
    n.offset = c.offset;
    n.expected_offset = c.expected_offset;
    n.offset_error = c.offset_error;
    norms[name] = n;
  }
  return norms;
}

FieldComparison compare_unbiased(std::vector<double> coordinate, std::vector<double> simulated,
                                 std::vector<double> exact, double expected_bias) {
  // The lattice's SPH density is its background times (1 + b), and so is the perturbation on
  // it: the perturbation relative to the unperturbed SPH density is compared with the exact
  // one relative to its background, rho_sim -> mean_exact + (rho_sim - mean_sim) mean_exact /
  // mean_sim. (Removing only the offset left b A, 1.8e-7 for A = 1e-4 in 1D: the floor of
  // the sound wave's density convergence.)
  const double count = double(std::max<std::size_t>(simulated.size(), 1));
  double mean_sim = 0.0, mean_exact = 0.0;
  for (std::size_t i = 0; i < simulated.size(); ++i) {
    mean_sim += simulated[i];
    mean_exact += exact[i];
  }
  mean_sim /= count;
  mean_exact /= count;
  const double scale = mean_sim != 0.0 ? mean_exact / mean_sim : 1.0;
  for (double& x : simulated) x = mean_exact + (x - mean_sim) * scale;
  FieldComparison c{std::move(coordinate), std::move(simulated), std::move(exact),
                    mean_sim - mean_exact};
  if (std::isfinite(expected_bias) && mean_exact != 0.0) {
    c.expected_offset = expected_bias * mean_exact;
    c.offset_error = std::abs(c.offset - c.expected_offset) / std::abs(mean_exact);
  }
  return c;
}

void SceneSetup::set_compare(std::function<Comparisons(const Snapshot&)> comparison) {
  compare = std::move(comparison);
  errors = [c = compare](const Snapshot& snap) { return error_norms(c(snap)); };
}

}  // namespace multigrain::scenes
