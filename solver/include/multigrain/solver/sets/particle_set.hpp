// A generic SPH particle set as a structure of arrays: what every SPH particle has (position,
// velocity, acceleration, mass, h, density, grad-h term) plus the evolved fields its physics
// registers (thermal energy, dust variables, ...), each with its rate. Persistent state only:
// what the integrator needs from one step to the next. Scratch of a pass lives with the pass.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace multigrain::solver {

/// Names of the fields the built-in physics registers.
inline constexpr std::string_view kThermalEnergy = "u";  // specific thermal energy, adiabatic gas
inline constexpr std::string_view kDustTheta = "theta";  // one-fluid theta_j = asin sqrt(eps_j)

/// An evolved per-particle field and its time derivative, `components` values per particle,
/// particle-major (component j of particle a at a * components + j, so a pair visits one run).
struct Field {
  std::string name;
  std::size_t components = 1;
  std::vector<double> value;
  std::vector<double> rate;
  /// The integrators keep every value at or above this (theta_j >= 0; see register_fields).
  double lower_bound = -std::numeric_limits<double>::infinity();
  [[nodiscard]] double* of(std::size_t a) { return value.data() + a * components; }
  [[nodiscard]] const double* of(std::size_t a) const { return value.data() + a * components; }
};

template <int Dim>
struct ParticleSet {
  std::array<std::vector<double>, Dim> x;  // position
  std::array<std::vector<double>, Dim> v;  // velocity
  std::array<std::vector<double>, Dim> a;  // acceleration (last evaluation)
  std::vector<double> m;                   // mass
  std::vector<double> h;                   // smoothing length
  std::vector<double> rho;                 // density (from the h-rho iteration)
  std::vector<double> omega;               // grad-h term Omega (Price 2012, eq. 9)
  std::vector<std::uint32_t> id;           // original index, kept through spatial sorting
  std::vector<Field> fields;               // registered by the physics

  [[nodiscard]] std::size_t size() const { return m.size(); }

  /// Sizes the common arrays for n particles (ids 0..n-1) and every registered field.
  void resize(std::size_t n) {
    for (int d = 0; d < Dim; ++d) {
      x[d].resize(n);
      v[d].resize(n);
      a[d].resize(n);
    }
    m.resize(n);
    h.resize(n);
    rho.resize(n);
    omega.resize(n, 1.0);
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
    for (auto& f : fields) {
      f.value.resize(n * f.components);
      f.rate.resize(n * f.components);
    }
  }
  /// Registers an evolved field (sized to the current particle count); returns it.
  Field& add_field(std::string_view name, std::size_t components) {
    if (find(name)) throw std::logic_error("field '" + std::string(name) + "' registered twice");
    fields.push_back({std::string(name), components, std::vector<double>(size() * components),
                      std::vector<double>(size() * components)});
    return fields.back();
  }
  [[nodiscard]] Field* find(std::string_view name) {
    for (auto& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
  [[nodiscard]] const Field* find(std::string_view name) const {
    for (const auto& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
  [[nodiscard]] Field& field(std::string_view name) {
    if (Field* f = find(name)) return *f;
    throw std::logic_error("particle set has no field '" + std::string(name) + "'");
  }
  [[nodiscard]] const Field& field(std::string_view name) const {
    if (const Field* f = find(name)) return *f;
    throw std::logic_error("particle set has no field '" + std::string(name) + "'");
  }
};

/// The first non-finite value in a set (position, velocity, h, density, any evolved field), as
/// "<field> of <which> particle <id> is <value>" with the particle's original index, or "" if
/// there is none. run() scans every set after each step, so a run that goes unstable stops at
/// the step it happened and never writes a NaN out.
template <int Dim>
std::string first_non_finite(const ParticleSet<Dim>& p, const std::string& which) {
  auto bad = [&](const std::string& field, std::size_t a, double value) {
    return field + " of " + which + " particle " + std::to_string(p.id[a]) + " is " +
           std::to_string(value);
  };
  for (std::size_t a = 0; a < p.size(); ++a) {
    for (int d = 0; d < Dim; ++d) {
      if (!std::isfinite(p.x[d][a])) return bad("x" + std::to_string(d), a, p.x[d][a]);
      if (!std::isfinite(p.v[d][a])) return bad("v" + std::to_string(d), a, p.v[d][a]);
    }
    if (!std::isfinite(p.h[a])) return bad("h", a, p.h[a]);
    if (!std::isfinite(p.rho[a])) return bad("rho", a, p.rho[a]);
  }
  for (const Field& f : p.fields)
    for (std::size_t i = 0; i < f.value.size(); ++i)
      if (!std::isfinite(f.value[i])) return bad(f.name, i / f.components, f.value[i]);
  return "";
}

}  // namespace multigrain::solver
