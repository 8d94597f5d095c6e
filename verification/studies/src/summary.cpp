// The JSON summary of a run (design.md's keys) and the compared fields behind a profile figure.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "multigrain/studies/studies.hpp"

namespace multigrain::studies {

nlohmann::json errors_json(const scenes::SceneSetup& setup, const solver::Snapshot& snap) {
  nlohmann::json errors = nlohmann::json::object();
  if (setup.errors)
    for (const auto& [name, n] : setup.errors(snap)) {
      if (n.count == 0)  // no particle in the measured region: no error, not a zero error
        errors[name] = {{"L1", nullptr}, {"L2", nullptr}, {"Linf", nullptr}, {"points", 0}};
      else
        errors[name] = {{"L1", n.L1}, {"L2", n.L2}, {"Linf", n.Linf}, {"points", n.count}};
      if (n.offset != 0.0) errors[name]["offset"] = n.offset;
    }
  return errors;
}

nlohmann::json output_summary(const scenes::SceneSetup& setup, const solver::Snapshot& snap) {
  nlohmann::json j;
  j["t"] = snap.t;
  j["step"] = snap.step;
  j["errors"] = errors_json(setup, snap);
  if (setup.extra_results)
    for (const auto& [name, list] : setup.extra_results(snap)) j[name] = list;
  return j;
}

nlohmann::json run_summary(const std::string& scene, const ParamValues& values,
                           const scenes::SceneSetup& setup, const solver::RunResult& r) {
  nlohmann::json j;
  j["scene"] = scene;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [k, v] : values.as_text()) params[k] = v;
  j["params"] = params;
  j["dim"] = setup.physics.dim;
  j["kernel"] = solver::kernel_name(setup.physics.kernel);
  j["particles"] = r.final.size();
  j["steps"] = r.steps;
  j["t_end"] = r.final.t;
  j["wall_seconds"] = r.wall_seconds;
  j["pass_seconds"] = r.pass_seconds;
  j["neighbour_pairs"] = r.neighbour_pairs;
  j["neighbour_builds"] = r.neighbour_builds;
  j["density_sums_per_particle_step"] = r.density_sums_per_particle_step;
  j["seconds_per_particle_step"] =
      r.steps > 0 ? r.wall_seconds / (double(r.steps) * double(r.final.size())) : 0.0;
  j["dt_min"] = r.dt_min;
  j["dt_max"] = r.dt_max;
  j["stopped_by"] = r.stopped_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.stopped_by);
  j["errors"] = errors_json(setup, r.final);
  j["warnings"] = setup.warnings;
  if (setup.extra_results)
    for (const auto& [name, list] : setup.extra_results(r.final)) j[name] = list;
  const auto& a = r.totals_initial;
  const auto& b = r.totals_final;
  double dp = 0.0;
  for (int d = 0; d < 3; ++d) dp = std::max(dp, std::abs(b.momentum[d] - a.momentum[d]));
  const double pscale = a.momentum_scale > 0 ? a.momentum_scale : 1.0;
  nlohmann::json cons;
  cons["mass"] = std::abs(b.mass - a.mass) / a.mass;
  cons["momentum"] = dp / pscale;  // relative to sum m|v| at t = 0
  if (setup.physics.adiabatic())
    cons["energy"] = std::abs(b.energy - a.energy) / std::abs(a.energy);
  else
    cons["energy"] = nullptr;  // isothermal gas: total energy is not conserved
  cons["dust_mass"] = nlohmann::json::array();
  for (std::size_t s = 0; s < a.dust_mass.size(); ++s)  // relative drift per species
    cons["dust_mass"].push_back(a.dust_mass[s] > 0
                                    ? std::abs(b.dust_mass[s] - a.dust_mass[s]) / a.dust_mass[s]
                                    : std::abs(b.dust_mass[s] - a.dust_mass[s]));
  j["conservation"] = cons;
  if (!r.final.eps.empty()) {
    // One-fluid dust at the end: the smallest eps_j (positivity) and the largest total eps.
    double lowest = 1.0, highest_total = 0.0;
    for (std::size_t i = 0; i < r.final.size(); ++i) {
      double total = 0.0;
      for (const auto& eps_j : r.final.eps) {
        lowest = std::min(lowest, eps_j[i]);
        total += eps_j[i];
      }
      highest_total = std::max(highest_total, total);
    }
    j["dust_fractions"] = {{"min_eps", lowest}, {"max_total", highest_total}};
  }
  return j;
}

nlohmann::json profile_json(const scenes::SceneSetup& setup, const solver::Snapshot& snap,
                            const std::vector<std::string>& fields, std::size_t max_points) {
  nlohmann::json out;
  out["coordinate"] = setup.coordinate;
  out["t"] = snap.t;
  out["fields"] = nlohmann::json::object();
  const scenes::Comparisons all = setup.compare(snap);
  for (const std::string& name : fields) {
    const auto it = all.find(name);
    if (it == all.end()) continue;
    const scenes::FieldComparison& c = it->second;
    std::vector<std::size_t> order(c.coordinate.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return c.coordinate[a] < c.coordinate[b];
    });
    const std::size_t stride =
        std::max<std::size_t>(1, (order.size() + max_points - 1) / max_points);
    nlohmann::json coordinate = nlohmann::json::array(), simulated = nlohmann::json::array(),
                   exact = nlohmann::json::array();
    for (std::size_t k = 0; k < order.size(); k += stride) {
      coordinate.push_back(c.coordinate[order[k]]);
      // The simulated field as the run has it (the removed lattice offset added back is not
      // wanted: the figure shows what the norms measured).
      simulated.push_back(c.simulated[order[k]]);
      exact.push_back(c.exact[order[k]]);
    }
    out["fields"][name] = {{"coordinate", coordinate},
                           {"simulated", simulated},
                           {"exact", exact},
                           {"offset", c.offset}};
  }
  return out;
}

}  // namespace multigrain::studies
