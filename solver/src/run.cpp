// Dispatch from a runtime initial state to the templated solver, and run diagnostics.
#include "multigrain/solver/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "multigrain/solver/solver.hpp"

namespace multigrain::solver {
namespace {

template <int Dim>
Snapshot snapshot_of(const ParticleSet<Dim>& p, const Box<Dim>& box, double t, long step) {
  // Original particle order, so that snapshots compare across runs and thread counts; positions
  // wrapped into the box (the solver leaves them unwrapped between neighbour builds).
  Snapshot s;
  s.dim = Dim;
  s.t = t;
  s.step = step;
  const std::size_t n = p.size();
  for (int d = 0; d < Dim; ++d) {
    s.x[d].resize(n);
    s.v[d].resize(n);
  }
  s.m.resize(n);
  s.h.resize(n);
  s.rho.resize(n);
  const Field* u = p.find(kThermalEnergy);
  const Field* theta = p.find(kDustTheta);
  const std::size_t species = theta ? theta->components : 0;
  s.u.resize(u ? n : 0);
  s.eps.assign(species, std::vector<double>(n));
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t i = p.id[a];
    for (int d = 0; d < Dim; ++d) {
      s.x[d][i] = box.wrap(d, p.x[d][a]);
      s.v[d][i] = p.v[d][a];
    }
    s.m[i] = p.m[a];
    s.h[i] = p.h[a];
    s.rho[i] = p.rho[a];
    if (u) s.u[i] = u->value[a];
    for (std::size_t j = 0; j < species; ++j) {
      const double sn = std::sin(theta->of(a)[j]);
      s.eps[j][i] = sn * sn;  // eps_j = sin^2 theta_j (the paper's eq. 36)
    }
  }
  return s;
}

/// The snapshot of a solver's gas (or mixture) set with its two-fluid dust phases.
template <int Dim, class Solver>
Snapshot snapshot_of(const Solver& sph) {
  Snapshot s = snapshot_of(sph.particles(), sph.box(), sph.time(), sph.steps());
  for (std::size_t j = 0; j < sph.dust_phases(); ++j) {
    const Snapshot d = snapshot_of(sph.dust_phase(j), sph.box(), sph.time(), sph.steps());
    Snapshot::Phase phase;
    phase.x = d.x;
    phase.v = d.v;
    phase.m = d.m;
    phase.h = d.h;
    phase.rho = d.rho;
    s.dust_phases.push_back(std::move(phase));
  }
  return s;
}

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
    for (std::size_t a = 0; a < n; ++a) {
      const double e = init.eps[j][a];
      if (!(e >= 0.0 && e < 1.0))
        throw std::invalid_argument("initial state: dust fractions must be in [0, 1)");
      p.field(kDustTheta).of(a)[j] = std::asin(std::sqrt(e));  // theta_j (the paper's eq. 36)
    }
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
  const auto start = std::chrono::steady_clock::now();
  Solver<Dim, Shape> sph(physics, box, std::move(p), std::move(dust));
  sph.initialise();
  RunResult result;
  result.initial = snapshot_of<Dim>(sph);
  result.totals_initial = totals(result.initial, physics);
  if (opt.on_snapshot) opt.on_snapshot(result.initial);
  double next_output = opt.output_every > 0 ? opt.output_every : INFINITY;
  result.dt_min = INFINITY;
  auto wall = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Snapshot last_good = result.initial;
  double floor = opt.dt_floor;  // 0: set from the first step (below)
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
      if (checkpoint && opt.on_failure) last_good = snapshot_of<Dim>(sph);
      if (opt.on_step) opt.on_step(sph.time(), sph.steps(), wall());
      if (sph.time() >= next_output * (1.0 - 1e-14)) {
        sph.synchronise();  // (a no-op: such a step lands)
        if (opt.on_snapshot) opt.on_snapshot(snapshot_of<Dim>(sph));
        next_output += opt.output_every;
      }
    }
  } catch (const std::runtime_error& e) {
    if (opt.on_failure) opt.on_failure(last_good, e.what());
    throw;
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

RunResult run(const Physics& physics, const InitialState& initial, const RunOptions& options) {
  physics.validate();
  if (initial.dim != physics.dim) throw std::invalid_argument("initial state dimension mismatch");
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
