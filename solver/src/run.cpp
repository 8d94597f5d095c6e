// Dispatch from a runtime initial state to the templated solver, and run diagnostics.
#include "multigrain/solver/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>

#include "multigrain/common/memory_budget.hpp"
#include "multigrain/solver/solver.hpp"
#include "state_snapshots.hpp"

namespace multigrain::solver {
namespace {

using namespace detail;

template <int Dim, class Shape>
RunResult run_with(const Physics& physics, const InitialState& init, const RunOptions& opt) {
  Box<Dim> box;
  ParticleSet<Dim> p;
  const std::size_t n = init.size();
  const std::size_t species = physics.dust_species();
  if (init.eps.size() != species)
    throw std::invalid_argument("initial state: " + std::to_string(init.eps.size()) +
                                " dust fractions given for " + std::to_string(species) +
                                " species");
  register_fields(physics, p);
  p.resize(n);
  for (std::size_t j = 0; j < species; ++j) {
    if (init.eps[j].size() != n)
      throw std::invalid_argument("initial state: dust fractions must be given per particle");
    for (std::size_t a = 0; a < n; ++a)
      if (const double e = init.eps[j][a]; !(e >= 0.0 && e < 1.0))
        throw std::invalid_argument("initial state: dust fractions must be in [0, 1)");
  }
  for (std::size_t a = 0; a < n && species > 0; ++a) {
    double total = 0.0;
    for (std::size_t j = 0; j < species; ++j) total += init.eps[j][a];
    if (!(total < 1.0))
      throw std::invalid_argument("initial state: the total dust fraction must be below 1");
  }
  for (int d = 0; d < Dim; ++d) {
    box.lo[d] = init.lo[d];
    box.hi[d] = init.hi[d];
    box.periodic[d] = init.periodic[d];
    p.x[d] = init.x[d];
    p.v[d] = init.v[d];
  }
  p.m = init.m;
  p.h = init.h;
  if (physics.adiabatic()) {
    if (init.u.size() != n)
      throw std::invalid_argument("initial state: adiabatic gas needs u for every particle");
    p.field(kThermalEnergy).value = init.u;
  }
  for (std::size_t a = 0; a < n; ++a)
    if (!(p.h[a] > 0) || !(p.m[a] > 0) || !std::isfinite(p.m[a]))
      throw std::invalid_argument("initial state: particle masses and h must be positive");

  std::vector<ParticleSet<Dim>> dust;
  for (const auto& phase : init.dust_phases) {
    ParticleSet<Dim> d;
    d.resize(phase.size());
    for (int k = 0; k < Dim; ++k) {
      d.x[k] = phase.x[k];
      d.v[k] = phase.v[k];
    }
    d.m = phase.m;
    d.h = phase.h;
    for (std::size_t a = 0; a < d.size(); ++a)
      if (!(d.h[a] > 0) || !(d.m[a] > 0))
        throw std::invalid_argument("initial state: dust masses and h must be positive");
    dust.push_back(std::move(d));
  }
  // Non-finite positions, velocities, h or fields, named by particle (as after each step).
  std::string broken_start = first_non_finite(p, "gas");
  for (std::size_t j = 0; broken_start.empty() && j < dust.size(); ++j)
    broken_start = first_non_finite(dust[j], "dust phase " + std::to_string(j + 1));
  if (!broken_start.empty()) throw std::invalid_argument("initial state: " + broken_start);
  const Snapshot* resume = opt.resume;
  if (resume) {
    restore_restart_arrays(p, "gas", *resume);
    for (std::size_t j = 0; j < dust.size(); ++j)
      restore_restart_arrays(dust[j], "dust" + std::to_string(j + 1), *resume);
  }
  const auto start = std::chrono::steady_clock::now();
  Solver<Dim, Shape> sph(physics, box, std::move(p), std::move(dust));
  RunResult result;
  double next_output = opt.output_every > 0 ? opt.output_every : INFINITY;
  double floor = opt.dt_floor;  // 0: set from the first step (below)
  result.dt_min = INFINITY;
  result.dt_max = 0.0;
  if (resume) {
    std::map<std::string, double> bounds;
    for (const auto& [name, value] : resume->restart_numbers)
      if (name.starts_with("bound.")) bounds[name.substr(6)] = value;
    std::vector<double> dust_mass;
    for (std::size_t j = 0;
         resume->restart_numbers.contains("dust_initial_mass" + std::to_string(j)); ++j)
      dust_mass.push_back(resume->restart_numbers.at("dust_initial_mass" + std::to_string(j)));
    sph.resume(resume->t, resume->step, std::move(bounds), std::move(dust_mass));
    result.initial = snapshot_of<Dim>(sph);
    result.totals_initial = totals_of_checkpoint(*resume);
    if (opt.dt_floor <= 0) floor = restart_number(*resume, "run.dt_floor");
    if (opt.output_every > 0) next_output = restart_number(*resume, "run.next_output");
    result.dt_min = restart_number(*resume, "run.dt_min");
    result.dt_max = restart_number(*resume, "run.dt_max");
  } else {
    sph.set_dust_fractions(init.eps);  // the dust variables (for S after a density pass)
    sph.initialise();
    result.initial = snapshot_of<Dim>(sph);
    result.totals_initial = totals(result.initial, physics);
    if (opt.on_snapshot) opt.on_snapshot(result.initial);
  }
  // The state at a checkpoint, with what a resumed run needs beyond the snapshot.
  const auto checkpoint_of = [&] {
    Snapshot c = snapshot_of<Dim>(sph);
    add_restart_arrays(sph.particles(), "gas", c);
    for (std::size_t j = 0; j < sph.dust_phases(); ++j)
      add_restart_arrays(sph.dust_phase(j), "dust" + std::to_string(j + 1), c);
    for (const auto& [name, value] : sph.bounds()) c.restart_numbers["bound." + name] = value;
    const auto dust_mass = sph.dust_initial_mass();
    for (std::size_t j = 0; j < dust_mass.size(); ++j)
      c.restart_numbers["dust_initial_mass" + std::to_string(j)] = dust_mass[j];
    add_totals(result.totals_initial, c);
    c.restart_numbers["run.dt_floor"] = floor;
    c.restart_numbers["run.next_output"] = next_output;
    c.restart_numbers["run.dt_min"] = result.dt_min;
    c.restart_numbers["run.dt_max"] = result.dt_max;
    return c;
  };
  auto wall = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Snapshot last_good = result.initial;
  bool first_step = true;
  try {
    while (sph.time() < opt.tmax * (1.0 - 1e-14) && sph.steps() < opt.max_steps) {
      if (opt.max_wall_seconds > 0 && wall() >= opt.max_wall_seconds) {
        result.stopped_by = "max-wall";
        break;
      }
      const auto [bound, limited_by] = sph.timestep_limit();
      double dt = bound;
      // By default a collapse is a step nine orders of magnitude below the first.
      if (floor <= 0 && dt > 0 && std::isfinite(dt)) floor = 1e-9 * dt;
      if (!(dt > 0) || !std::isfinite(dt))
        throw std::runtime_error(
            "time step is not positive and finite (dt = " + std::to_string(dt) + ", set by the " +
            limited_by + " bound) at t = " + std::to_string(sph.time()));
      if (dt < floor && sph.time() + dt < std::min(opt.tmax, next_output) * (1.0 - 1e-14)) {
        char text[160];
        std::snprintf(text, sizeof text, "dt = %.3g, below the floor %.3g", dt, floor);
        throw std::runtime_error(std::string("time step collapsed: ") + text + " (set by the " +
                                 limited_by + " bound) at t = " + std::to_string(sph.time()) +
                                 " after " + std::to_string(sph.steps()) + " steps");
      }
      if (first_step && opt.refuse_projected_steps > 0) {
        const double projected = (opt.tmax - sph.time()) / dt;
        if (projected > opt.refuse_projected_steps) {
          char text[200];
          std::snprintf(text, sizeof text,
                        "the first step, dt = %.3g (set by the %s bound), needs about %.2g steps "
                        "to tmax = %.6g, more than %.2g: a run that cannot finish",
                        dt, limited_by.c_str(), projected, opt.tmax, opt.refuse_projected_steps);
          throw CannotFinish(text);
        }
      }
      first_step = false;
      // Land exactly on tmax (and output times) without a tiny final step.
      const double remaining = std::min(opt.tmax, next_output) - sph.time();
      const bool lands = dt >= remaining;
      if (lands)
        dt = remaining;
      else if (dt > 0.5 * remaining)
        dt = 0.5 * remaining;
      result.dt_min = std::min(result.dt_min, dt);
      result.dt_max = std::max(result.dt_max, dt);
      // Only a step whose state is read completes its drag relaxation (Solver::step). A wall-time
      // stop completes it after the loop.
      const bool checkpoint = (sph.steps() + 1) % kCheckpointEvery == 0;
      sph.step(dt, lands || checkpoint || sph.steps() + 1 >= opt.max_steps);
      std::string broken = first_non_finite(sph.particles(), "gas");
      for (std::size_t j = 0; broken.empty() && j < sph.dust_phases(); ++j)
        broken = first_non_finite(sph.dust_phase(j), "dust phase " + std::to_string(j + 1));
      if (!broken.empty())
        throw std::runtime_error(broken + " after step " + std::to_string(sph.steps()) +
                                 " (t = " + std::to_string(sph.time()) +
                                 ", dt = " + std::to_string(dt) + "): the run went unstable");
      const bool stop = opt.stop_requested && opt.stop_requested->load();
      if (checkpoint) {
        sph.prepare_checkpoint();
        // One snapshot serves both: the checkpoint is also the last good state.
        if (opt.on_checkpoint) {
          Snapshot c = checkpoint_of();
          opt.on_checkpoint(c);
          if (opt.on_failure) {
            c.restart.clear();  // the failure snapshot stays a plain snapshot
            c.restart_numbers.clear();
            last_good = std::move(c);
          }
        } else if (opt.on_failure) {
          last_good = snapshot_of<Dim>(sph);
        }
        sph.refresh();  // as a run resumed from this checkpoint starts
      }
      if (opt.on_step) opt.on_step(sph.time(), sph.steps(), wall());
      if (stop && (checkpoint || !opt.on_checkpoint)) {
        result.stopped_by = "signal";
        break;
      }
      if (sph.time() >= next_output * (1.0 - 1e-14)) {
        sph.synchronise();  // (a no-op: such a step lands)
        if (opt.on_snapshot) opt.on_snapshot(snapshot_of<Dim>(sph));
        next_output += opt.output_every;
      }
    }
  } catch (const CannotFinish&) {
    throw;  // refused before the first step: nothing to keep
  } catch (const std::runtime_error& e) {
    if (opt.on_failure) opt.on_failure(last_good, e.what());
    throw;
  } catch (const std::bad_alloc&) {
    // Out of memory in a serial part of a pass: a message and the last good state, as any
    // runtime failure (the last good state is already held).
    const std::string what = "out of memory at t = " + std::to_string(sph.time()) + ", step " +
                             std::to_string(sph.steps()) +
                             ": the run outgrew this machine's memory";
    if (opt.on_failure) opt.on_failure(last_good, what);
    throw std::runtime_error(what);
  }
  sph.synchronise();
  if (result.stopped_by.empty() && sph.time() < opt.tmax * (1.0 - 1e-14))
    result.stopped_by = "max-steps";
  result.final = snapshot_of<Dim>(sph);
  result.wall_seconds = wall();
  result.totals_final = totals(result.final, physics);
  if (opt.on_snapshot && opt.output_every <= 0) opt.on_snapshot(result.final);
  result.steps = sph.steps();
  result.pass_seconds = sph.timer().seconds;
  result.neighbour_pairs = sph.neighbours().pairs();
  result.neighbour_builds = sph.neighbour_builds();
  if (result.steps > 0 && sph.particles().size() > 0)
    result.density_sums_per_particle_step =
        double(sph.density_sums_total()) / (double(result.steps) * double(sph.particles().size()));
  return result;
}

template <int Dim>
RunResult run_dim(const Physics& physics, const InitialState& init, const RunOptions& opt) {
  switch (physics.kernel) {
    case KernelKind::kCubic:
      return run_with<Dim, CubicSpline>(physics, init, opt);
    case KernelKind::kQuintic:
      return run_with<Dim, QuinticSpline>(physics, init, opt);
    case KernelKind::kWendlandC2:
      return run_with<Dim, WendlandC2>(physics, init, opt);
    case KernelKind::kWendlandC4:
      return run_with<Dim, WendlandC4>(physics, init, opt);
  }
  throw std::logic_error("unknown kernel");
}

}  // namespace

Totals totals(const Snapshot& s, const Physics& physics) {
  Totals t;
  const double w2 = physics.gravity ? physics.gravity->omega * physics.gravity->omega : 0.0;
  // One set's mass, momentum, kinetic and potential energy, and thermal energy if it has u.
  auto add = [&](const std::array<std::vector<double>, 3>& x,
                 const std::array<std::vector<double>, 3>& v, const std::vector<double>& mass,
                 const std::vector<double>& u) {
    for (std::size_t a = 0; a < mass.size(); ++a) {
      const double m = mass[a];
      t.mass += m;
      double v2 = 0.0;
      for (int d = 0; d < s.dim; ++d) {
        t.momentum[d] += m * v[d][a];
        v2 += v[d][a] * v[d][a];
      }
      t.momentum_scale += m * std::sqrt(v2);
      t.energy += 0.5 * m * v2;
      if (!u.empty()) t.energy += m * u[a];
      if (w2 > 0) t.energy += 0.5 * m * w2 * x[s.dim - 1][a] * x[s.dim - 1][a];
    }
  };
  add(s.x, s.v, s.m, s.u);
  for (const auto& phase : s.dust_phases) add(phase.x, phase.v, phase.m, {});  // two-fluid dust
  t.dust_mass.assign(s.eps.size(), 0.0);
  for (std::size_t j = 0; j < s.eps.size(); ++j)
    for (std::size_t a = 0; a < s.size(); ++a) t.dust_mass[j] += s.m[a] * s.eps[j][a];
  return t;
}

void take_checkpoint_particles(const Snapshot& c, InitialState& state) {
  if (c.dim != state.dim || c.size() != state.size() ||
      c.dust_phases.size() != state.dust_phases.size() || c.eps.size() != state.eps.size())
    throw std::invalid_argument(
        "the checkpoint's particles do not match its own scene and parameters (a file from "
        "another version of multigrain?)");
  for (int d = 0; d < c.dim; ++d) {
    state.x[d] = c.x[d];
    state.v[d] = c.v[d];
  }
  state.m = c.m;
  state.h = c.h;
  state.u = c.u;
  state.eps = c.eps;
  for (std::size_t j = 0; j < c.dust_phases.size(); ++j) {
    const auto& from = c.dust_phases[j];
    auto& to = state.dust_phases[j];
    if (from.size() != to.size())
      throw std::invalid_argument("dust phase sizes differ from the scene's");
    for (int d = 0; d < c.dim; ++d) {
      to.x[d] = from.x[d];
      to.v[d] = from.v[d];
    }
    to.m = from.m;
    to.h = from.h;
  }
}

RunResult run(const Physics& physics, const InitialState& initial, const RunOptions& options) {
  physics.validate();
  if (initial.dim != physics.dim) throw std::invalid_argument("initial state dimension mismatch");
  // The whole state against memory before the solver's lists and scratch are allocated: each
  // lattice was checked alone, but many phases or species can sum past what the machine has.
  double particles = double(initial.size());
  for (const auto& phase : initial.dust_phases) particles += double(phase.size());
  check_run_budget(
      particles, double(initial.size()) * double(initial.eps.size()), physics.dim,
      fmt::format("the run's {} particles ({} gas or mixture, {} dust phase(s), {} "
                  "one-fluid species)",
                  particles, initial.size(), initial.dust_phases.size(), initial.eps.size()));
  switch (physics.dim) {
    case 1:
      return run_dim<1>(physics, initial, options);
    case 2:
      return run_dim<2>(physics, initial, options);
    case 3:
      return run_dim<3>(physics, initial, options);
    default:
      throw std::invalid_argument("dimension must be 1, 2 or 3");
  }
}

}  // namespace multigrain::solver
