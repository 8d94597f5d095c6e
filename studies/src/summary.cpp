// The JSON summary of a run (design.md's keys) and the compared fields behind a profile figure.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "multigrain/common/build_info.hpp"
#include "multigrain/studies/studies.hpp"

namespace multigrain::studies {

namespace {

/// FNV-1a over the bytes of a snapshot's particle arrays (time, positions, velocities, masses,
/// h, rho, u, eps_j, the dust phases): equal digests mean the same bits, to a collision
/// probability of 2^-64.
std::string state_digest(const solver::Snapshot& s) {
  std::uint64_t hash = 14695981039346656037ull;
  const auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) {
      hash ^= p[i];
      hash *= 1099511628211ull;
    }
  };
  const auto array = [&](const std::vector<double>& a) {
    const std::size_t n = a.size();
    mix(&n, sizeof n);
    if (n > 0) mix(a.data(), n * sizeof(double));
  };
  mix(&s.t, sizeof s.t);
  for (int d = 0; d < 3; ++d) {
    array(s.x[d]);
    array(s.v[d]);
  }
  for (const auto* a : {&s.m, &s.h, &s.rho, &s.u}) array(*a);
  for (const auto& e : s.eps) array(e);
  for (const auto& p : s.dust_phases) {
    for (int d = 0; d < 3; ++d) {
      array(p.x[d]);
      array(p.v[d]);
    }
    for (const auto* a : {&p.m, &p.h, &p.rho}) array(*a);
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace

nlohmann::json errors_json(const scenes::SceneSetup& setup, const solver::Snapshot& snap) {
  nlohmann::json errors = nlohmann::json::object();
  if (setup.errors)
    for (const auto& [name, n] : setup.errors(snap)) {
      if (n.count == 0)  // no particle in the measured region: no error, not a zero error
        errors[name] = {{"L1", nullptr}, {"L2", nullptr}, {"Linf", nullptr}, {"points", 0}};
      else
        errors[name] = {{"L1", n.L1}, {"L2", n.L2}, {"Linf", n.Linf}, {"points", n.count}};
      if (n.offset != 0.0) errors[name]["offset"] = n.offset;
      if (std::isfinite(n.expected_offset)) {
        // The offset an independent brute-force lattice sum predicts, and the difference
        // relative to the background: a kernel off in its normalisation shows here.
        errors[name]["offset_expected"] = n.expected_offset;
        errors[name]["offset_error"] = n.offset_error;
      }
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
  // The parameters given (the rest are the scene's defaults, in "params"): a run is reproduced
  // by `multigrain run <scene>` with exactly these.
  nlohmann::json given = nlohmann::json::object();
  for (const auto& [k, v] : values.as_text())
    if (values.was_given(k)) given[k] = v;
  j["given"] = given;
  // What ran, resolved: the physics the scene set up (defaults and "auto" choices as taken)
  // and the binary that ran it, so that the verdict can be reproduced from this JSON alone.
  const solver::Physics& phys = setup.physics;
  nlohmann::json resolved;
  resolved["dim"] = phys.dim;
  resolved["kernel"] = solver::kernel_name(phys.kernel);
  resolved["hfact"] = phys.hfact > 0 ? phys.hfact : solver::default_hfact(phys.kernel);
  resolved["h_tolerance"] = phys.h_tolerance;
  resolved["courant"] = phys.courant;
  resolved["force_factor"] = phys.force_factor;
  resolved["dust_factor"] = phys.dust_factor;
  resolved["drag_factor"] = phys.drag_factor;
  resolved["eos"] = phys.adiabatic() ? "adiabatic" : "isothermal";
  resolved["viscosity_alpha"] =
      phys.viscosity ? nlohmann::json(phys.viscosity->alpha) : nlohmann::json(nullptr);
  resolved["conductivity_alpha_u"] =
      phys.conductivity ? nlohmann::json(phys.conductivity->alpha_u) : nlohmann::json(nullptr);
  resolved["fixed_particles"] = phys.fixed_particles;
  resolved["tmax"] = setup.tmax;
  if (const solver::OneFluid* one = phys.one_fluid()) {
    resolved["dust"] = "onefluid";
    resolved["limit_flux"] = one->limit_flux;
    resolved["stopping_time_cap"] = std::isfinite(one->stopping_time_cap)
                                        ? nlohmann::json(one->stopping_time_cap)
                                        : nlohmann::json(nullptr);
  } else if (std::holds_alternative<solver::TwoFluid>(phys.dust)) {
    resolved["dust"] = "twofluid";
  } else {
    resolved["dust"] = nullptr;
  }
  j["resolved"] = resolved;
  const BuildInfo& build = build_info();
  j["build"] = {{"version", build.version}, {"commit", build.commit}, {"flags", build.flags}};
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
  j["state_digest"] = state_digest(r.final);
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
  // A 3D one-fluid run: a cross-section through the middle of the box in y (the particles
  // within half a mean spacing of it), x, the vertical and each species' dust density rho
  // eps_j, as the paper's Fig. 2 draws the settled column.
  if (snap.dim == 3 && !snap.eps.empty() && snap.size() > 0) {
    double y_lo = snap.x[1][0], y_hi = y_lo, volume = 0.0;
    for (std::size_t i = 0; i < snap.size(); ++i) {
      y_lo = std::min(y_lo, snap.x[1][i]);
      y_hi = std::max(y_hi, snap.x[1][i]);
      volume += snap.m[i] / snap.rho[i];
    }
    const double spacing = std::cbrt(volume / double(snap.size()));
    const double y_mid = 0.5 * (y_lo + y_hi);
    nlohmann::json x = nlohmann::json::array(), z = nlohmann::json::array(),
                   rho_d = nlohmann::json::array();
    std::vector<nlohmann::json> per_species(snap.eps.size(), nlohmann::json::array());
    for (std::size_t i = 0; i < snap.size(); ++i) {
      if (std::abs(snap.x[1][i] - y_mid) > 0.5 * spacing) continue;
      x.push_back(snap.x[0][i]);
      z.push_back(snap.x[2][i]);
      for (std::size_t j = 0; j < snap.eps.size(); ++j)
        per_species[j].push_back(snap.rho[i] * snap.eps[j][i]);
    }
    for (auto& r : per_species) rho_d.push_back(std::move(r));
    out["section"] = {{"y", y_mid}, {"x", x}, {"z", z}, {"rho_d", rho_d}};
  }
  return out;
}

}  // namespace multigrain::studies
