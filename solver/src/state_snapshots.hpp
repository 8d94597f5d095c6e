// Internal to the solver library (run.cpp): the solver's state as a Snapshot in original
// particle order, and the exact arrays and numbers a checkpoint adds so that a restart
// continues bit for bit (its HDF5 form: readers/multigrain_snapshot.hpp).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "multigrain/solver/run.hpp"
#include "multigrain/solver/solver.hpp"

namespace multigrain::solver::detail {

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
  const auto dust = dust_variable::find(p);
  const std::size_t species = dust ? dust->first->components : 0;
  std::vector<double> root(species);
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
    if (species == 0) continue;
    dust_variable::fractions(dust->second, dust->first->of(a), species, p.rho[a], root.data());
    for (std::size_t j = 0; j < species; ++j) s.eps[j][i] = root[j] * root[j];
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

/// A set's per-particle array (`components` values each) in original particle order.
template <int Dim>
std::vector<double> in_original_order(const ParticleSet<Dim>& p, const std::vector<double>& v,
                                      std::size_t components) {
  std::vector<double> out(v.size());
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t c = 0; c < components; ++c)
      out[p.id[a] * components + c] = v[a * components + c];
  return out;
}

/// The exact arrays a set needs beyond its snapshot: accelerations, field values and rates.
template <int Dim>
void add_restart_arrays(const ParticleSet<Dim>& p, const std::string& prefix, Snapshot& s) {
  for (int d = 0; d < Dim; ++d)
    s.restart[prefix + ".a" + std::to_string(d)] = in_original_order(p, p.a[d], 1);
  s.restart[prefix + ".rho"] = in_original_order(p, p.rho, 1);
  s.restart[prefix + ".omega"] = in_original_order(p, p.omega, 1);
  for (const auto& f : p.fields) {
    s.restart[prefix + ".value." + f.name] = in_original_order(p, f.value, f.components);
    s.restart[prefix + ".rate." + f.name] = in_original_order(p, f.rate, f.components);
  }
}

/// Puts a checkpoint's arrays back into a set that holds its particles in original order.
template <int Dim>
void restore_restart_arrays(ParticleSet<Dim>& p, const std::string& prefix, const Snapshot& s) {
  const auto take = [&](const std::string& name, std::vector<double>& into) {
    const auto it = s.restart.find(prefix + "." + name);
    if (it == s.restart.end() || it->second.size() != into.size())
      throw std::invalid_argument("checkpoint: restart array '" + prefix + "." + name +
                                  "' is missing or of the wrong length");
    into = it->second;
  };
  for (int d = 0; d < Dim; ++d) take("a" + std::to_string(d), p.a[d]);
  take("rho", p.rho);
  take("omega", p.omega);
  for (auto& f : p.fields) {
    take("value." + f.name, f.value);
    take("rate." + f.name, f.rate);
  }
}

inline double restart_number(const Snapshot& s, const std::string& name) {
  const auto it = s.restart_numbers.find(name);
  if (it == s.restart_numbers.end())
    throw std::invalid_argument("checkpoint: restart number '" + name + "' is missing");
  return it->second;
}

inline void add_totals(const Totals& t, Snapshot& s) {
  s.restart_numbers["totals.mass"] = t.mass;
  for (int d = 0; d < 3; ++d)
    s.restart_numbers["totals.momentum" + std::to_string(d)] = t.momentum[d];
  s.restart_numbers["totals.energy"] = t.energy;
  s.restart_numbers["totals.momentum_scale"] = t.momentum_scale;
  s.restart_numbers["totals.dust_species"] = double(t.dust_mass.size());
  for (std::size_t j = 0; j < t.dust_mass.size(); ++j)
    s.restart_numbers["totals.dust_mass" + std::to_string(j)] = t.dust_mass[j];
}

inline Totals totals_of_checkpoint(const Snapshot& s) {
  Totals t;
  t.mass = restart_number(s, "totals.mass");
  for (int d = 0; d < 3; ++d)
    t.momentum[d] = restart_number(s, "totals.momentum" + std::to_string(d));
  t.energy = restart_number(s, "totals.energy");
  t.momentum_scale = restart_number(s, "totals.momentum_scale");
  t.dust_mass.resize(std::size_t(restart_number(s, "totals.dust_species")));
  for (std::size_t j = 0; j < t.dust_mass.size(); ++j)
    t.dust_mass[j] = restart_number(s, "totals.dust_mass" + std::to_string(j));
  return t;
}

}  // namespace multigrain::solver::detail
