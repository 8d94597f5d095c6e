// Particle state as a structure of arrays. Persistent state only: what the integrator needs from
// one step to the next. Scratch of individual passes lives with the passes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace multigrain::solver {

template <int Dim>
struct Particles {
  std::array<std::vector<double>, Dim> x;   // position
  std::array<std::vector<double>, Dim> v;   // velocity
  std::array<std::vector<double>, Dim> a;   // acceleration (last evaluation)
  std::vector<double> m;                    // mass
  std::vector<double> h;                    // smoothing length
  std::vector<double> rho;                  // density (from the h-rho iteration)
  std::vector<double> omega;                // grad-h term Omega (Price 2012, eq. 9)
  std::vector<double> u;                    // specific thermal energy (adiabatic only)
  std::vector<double> du;                   // du/dt (adiabatic only)
  // One-fluid dust (empty without it): theta_j = asin(sqrt(eps_j)) of each species and its rate,
  // particle-major (species j of particle a at a * species + j), so a pair visits one run.
  std::size_t species = 0;
  std::vector<double> dust;
  std::vector<double> ddust;
  std::vector<std::uint32_t> id;            // original index, kept through spatial sorting

  [[nodiscard]] std::size_t size() const { return m.size(); }
  /// theta_j of particle a (species values, contiguous).
  [[nodiscard]] double* dust_of(std::size_t i) { return dust.data() + i * species; }
  [[nodiscard]] const double* dust_of(std::size_t i) const { return dust.data() + i * species; }
  void resize(std::size_t n, bool with_energy, std::size_t dust_species = 0) {
    species = dust_species;
    for (int d = 0; d < Dim; ++d) {
      x[d].resize(n);
      v[d].resize(n);
      a[d].resize(n);
    }
    m.resize(n);
    h.resize(n);
    rho.resize(n);
    omega.resize(n, 1.0);
    u.resize(with_energy ? n : 0);
    du.resize(with_energy ? n : 0);
    id.resize(n);
    dust.resize(n * species);
    ddust.resize(n * species);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  }
};

}  // namespace multigrain::solver
