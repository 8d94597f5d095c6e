// The SPH gas solver for one dimension and kernel: neighbour build, density with the h-rho
// Newton-Raphson iteration (the paper's eq. 37; Price 2012, JCP 231, 759, eqs. 9-11), forces
// (38)-(39) with artificial viscosity (40) and conductivity, external gravity, and leapfrog
// kick-drift-kick with Courant and force time-step limits. Physics options are resolved once
// per pass into template flags, so pair loops carry no runtime branches for absent physics.
// Pair sums are gathers over each particle's sorted neighbour list, so results do not depend
// on the number of OpenMP threads.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "multigrain/solver/box.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/neighbours.hpp"
#include "multigrain/solver/particles.hpp"
#include "multigrain/solver/physics.hpp"

namespace multigrain::solver {

/// Accumulates wall time per pass name.
class PassTimer {
 public:
  class Scope {
   public:
    Scope(PassTimer& t, const char* name)
        : timer_(t), name_(name), start_(std::chrono::steady_clock::now()) {}
    ~Scope() {
      timer_.seconds[name_] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PassTimer& timer_;
    const char* name_;
    std::chrono::steady_clock::time_point start_;
  };
  std::map<std::string, double> seconds;
};

/// Below this many particles the passes run on one thread: the fork/join cost would dominate.
inline constexpr std::size_t kSerialBelow = 4096;

template <int Dim, class Shape>
class Sph {
 public:
  using K = Kernel<Shape, Dim>;

  Sph(Physics physics, Box<Dim> box, Particles<Dim> particles)
      : phys_(std::move(physics)), box_(box), p_(std::move(particles)) {
    phys_.validate();
    hfact_ = phys_.hfact > 0 ? phys_.hfact : Shape::default_hfact;
    if (phys_.threads > 0) omp_set_num_threads(phys_.threads);
    if (const auto* iso = std::get_if<Isothermal>(&phys_.gas)) cs_iso_ = iso->cs;
    if (const auto* ad = std::get_if<Adiabatic>(&phys_.gas)) gamma_ = ad->gamma;
    const std::size_t species = phys_.dust ? phys_.dust->species() : 0;
    if (p_.species != species || p_.dust.size() != p_.size() * species)
      throw std::invalid_argument("particles carry " + std::to_string(p_.species) +
                                  " dust species, the physics asks for " +
                                  std::to_string(species));
  }

  Particles<Dim>& particles() { return p_; }
  const Particles<Dim>& particles() const { return p_; }
  const Box<Dim>& box() const { return box_; }
  const NeighbourList& neighbours() const { return list_; }
  const Physics& physics() const { return phys_; }
  PassTimer& timer() { return timer_; }
  double hfact() const { return hfact_; }
  double time() const { return t_; }
  long steps() const { return steps_; }

  // ---- passes -------------------------------------------------------------------------------

  /// Wraps positions into the box, sorts particles by cell and rebuilds the neighbour list.
  void build_neighbours_pass() {
    PassTimer::Scope s(timer_, "neighbours");
    {
      PassTimer::Scope sort(timer_, "neighbours.sort");
      wrap_positions();
      sort_by_cell(p_, box_, neighbour_cell_size(p_, K::radius, phys_.neighbour_skin));
    }
    PassTimer::Scope build(timer_, "neighbours.build");
    rebuild_list();
  }

  /// Rebuilds the list only when some particle's h and the drift since the last build have
  /// used up the skin (a missed pair is then impossible; see NeighbourList::covers).
  void update_neighbours_pass() {
    bool covered = list_.offsets.size() == p_.size() + 1;
    {
      PassTimer::Scope s(timer_, "neighbours");
      const std::size_t n = p_.size();
      if (covered) {
#pragma omp parallel for schedule(static) reduction(&& : covered) if (n > kSerialBelow)
        for (std::size_t a = 0; a < n; ++a) covered = covered && list_.covers(a, p_.h[a]);
      }
    }
    if (!covered) build_neighbours_pass();
  }

  /// Number of neighbour-list builds so far (the initial one included).
  [[nodiscard]] long neighbour_builds() const { return neighbour_builds_; }
  /// Whether the last density pass left the force loop to the list's core.
  [[nodiscard]] bool core_only() const { return core_only_; }

  /// Density and grad-h term by Newton-Raphson on rho_sum(h) = m (hfact/h)^nu (eq. 37), with
  /// relative tolerance h_tolerance on h. Rebuilds the list if an h outgrows it; throws
  /// std::runtime_error naming the particle if the iteration does not converge.
  void density_pass() {
    PassTimer::Scope s(timer_, "density");
    const std::size_t n = p_.size();
    // Scratch kept between passes: fresh allocations here page-faulted on every pass.
    auto& outgrown = outgrown_;
    auto& todo = todo_;
    outgrown.assign(n, 0);
    todo.resize(n);
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) todo[a] = a;
    for (int rebuild = 0; rebuild < 20; ++rebuild) {
      bool any_outgrown = false;
      long failed = -1;
#pragma omp parallel for schedule(guided) reduction(|| : any_outgrown) if (n > kSerialBelow)
      for (std::size_t k = 0; k < todo.size(); ++k) {
        const std::size_t a = todo[k];
        const int status = iterate_h(a);
        if (status == 1) {
          outgrown[a] = 1;
          any_outgrown = true;
        } else if (status == 2) {
#pragma omp critical
          failed = std::max(failed, long(a));
        }
      }
      if (failed >= 0) {
        const auto a = std::size_t(failed);
        std::string where;
        for (int d = 0; d < Dim; ++d) where += (d ? ", " : "") + std::to_string(p_.x[d][a]);
        throw std::runtime_error("density: h-rho iteration did not converge for particle " +
                                 std::to_string(p_.id[a]) + " at (" + where + "), h = " +
                                 std::to_string(p_.h[a]));
      }
      if (!any_outgrown) {
        // Pair loops may stay in the list's core if it covers every particle's h.
        bool core = true;
#pragma omp parallel for schedule(static) reduction(&& : core) if (n > kSerialBelow)
        for (std::size_t a = 0; a < n; ++a) core = core && list_.core_covers(a, p_.h[a]);
        core_only_ = core;
        return;
      }
      // Grow the outgrown h and rebuild the list (without re-sorting: the integrator's
      // half-step scratch is in the current order), then redo only the outgrown particles.
      todo.clear();
      for (std::size_t a = 0; a < n; ++a)
        if (outgrown[a]) {
          p_.h[a] *= 1.0 + phys_.neighbour_skin;
          todo.push_back(a);
        }
      {
        PassTimer::Scope s2(timer_, "neighbours");
        wrap_positions();
        rebuild_list();
      }
      std::fill(outgrown.begin(), outgrown.end(), 0);
    }
    throw std::runtime_error("density: neighbour list rebuilt 20 times without covering h");
  }

  /// Pressure, sound speed and the per-particle factors the force loop gathers.
  void eos_pass() {
    PassTimer::Scope s(timer_, "eos");
    const std::size_t n = p_.size();
    P_.resize(n);
    cs_.resize(n);
    pfac_.resize(n);
    qfac_.resize(n);
    inv_h_.resize(n);
    gnorm_.resize(n);
    const double adiabatic = phys_.adiabatic();
    const std::size_t ns = p_.species;
    if (ns > 0) dust_state();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double rho = p_.rho[a];
      if (adiabatic) {
        P_[a] = (gamma_ - 1.0) * rho * p_.u[a];
        cs_[a] = std::sqrt(gamma_ * P_[a] / rho);
      } else {
        // With dust, P = c_s^2 rho_g = c_s^2 (1 - eps) rho (the paper's eq. 24, isothermal).
        const double gas_fraction = ns > 0 ? 1.0 - eps_[a] : 1.0;
        P_[a] = cs_iso_ * cs_iso_ * gas_fraction * rho;
        cs_[a] = cs_iso_;
      }
      pfac_[a] = P_[a] / (p_.omega[a] * rho * rho);
      qfac_[a] = 1.0 / (p_.omega[a] * rho);
      inv_h_[a] = 1.0 / p_.h[a];
      gnorm_[a] = K::norm() / (K::h_power(p_.h[a]) * p_.h[a]);
    }
  }

  /// dtheta_j/dt of one-fluid dust by the paper's eq. 41 (Hutchison, Price & Laibe 2018, eq. 43
  /// in their notation), in the regular form: sin(theta_a)/sin(2 theta_a) = 1/(2 cos theta_a),
  ///   dtheta_j,a/dt = -1/(2 cos theta_j,a) sum_b m_b sin(theta_j,b)/(rho_a rho_b)
  ///                   (t~_j,a + t~_j,b) (P_a - P_b) Fbar_ab / |r_ab|,
  /// Fbar_ab = (F_ab(h_a) + F_ab(h_b))/2. The pair term of m_a deps_a/dt is antisymmetric, so
  /// each species' dust mass is conserved by the rates to round-off.
  /// Also the stability rate of the explicit update: deps_j,a/dt is linear in the pressure
  /// differences, and P_b depends on eps_b through -c_s^2 rho_b, so the rate matrix of the total
  /// eps has the row sum w_a = (c_s^2/rho_a) sum_b m_b |Fbar_ab|/|r_ab| sum_j sin(theta_j,a)
  /// sin(theta_j,b) (t~_j,a + t~_j,b); by Gershgorin its eigenvalues lie in [-2 max w, 0], so
  /// dt <= 1/max w keeps Heun (and the leapfrog's predictor) stable. This replaces the
  /// h^2/(eps t~ c_s^2) form of the paper's eq. 42, whose C0 = 0.25 is above the bound (about
  /// h^2/(6 eps t~ c_s^2) on a 3D cubic-spline lattice; a 1D run at 0.25 blows up).
  void dust_pass() {
    PassTimer::Scope s(timer_, "dust");
    const std::size_t n = p_.size(), ns = p_.species;
    const double knorm = K::norm();
    const auto period = image_periods(box_);
    const std::uint64_t* offsets = list_.offsets.data();
    const std::uint64_t* ends = core_only_ ? list_.core_end.data() : offsets + 1;
    dust_stiffness_.resize(n);
    const std::uint32_t* idx = list_.indices.data();
    const std::uint32_t* img = list_.images.data();
    std::array<const double*, Dim> pos;
    for (int d = 0; d < Dim; ++d) pos[d] = p_.x[d].data();
    const double *inv_h = inv_h_.data(), *mass = p_.m.data();
#pragma omp parallel if (n > kSerialBelow)
    {
      std::vector<double> rate(ns), weight;
#pragma omp for schedule(guided)
      for (std::size_t a = 0; a < n; ++a) {
        std::fill(rate.begin(), rate.end(), 0.0);
        double stiffness = 0.0;
        const double* sin_a = sin_theta_.data() + a * ns;
        const double inv_ha = inv_h[a], gna = gnorm_[a], Pa = P_[a], rho_a = p_.rho[a];
        const double* tts_a = tts_.data() + a * ns;
        std::array<double, Dim> xa;
        for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
        const std::uint64_t begin = offsets[a];
        const std::size_t count = ends[a] - begin;
        if (weight.size() < count) weight.resize(count);
        double* const w = weight.data();
        // Stage 1, vectorised over the neighbours (as in the force loop): m_b Fbar_ab / |r_ab|,
        // zero outside both supports.
#pragma omp simd
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = idx[begin + j];
          double dx[Dim];
          const double r2 = separation(xa, pos, b, img[begin + j], period, dx);
          const double inv_hb = inv_h[b];
          const bool inside = in_either_support(r2, inv_ha, inv_hb);
          const double r = std::sqrt(r2);
          const double Fbar = 0.5 * (gna * Shape::df(r * inv_ha) +
                                     gradient_norm(knorm, inv_hb) * Shape::df(r * inv_hb));
          const double mb = mass[b];  // loaded unconditionally: a masked load stops vectorising
          w[j] = inside ? mb * Fbar / r : 0.0;
        }
        // Stage 2: the species sums.
        for (std::size_t j = 0; j < count; ++j) {
          const double mF = w[j];
          if (mF == 0.0) continue;
          const std::uint32_t b = idx[begin + j];
          const double c = mF / (rho_a * p_.rho[b]) * (Pa - P_[b]);
          const double* sin_b = sin_theta_.data() + b * ns;
          const double* tts_b = tts_.data() + b * ns;
          double coupling = 0.0;
#pragma omp simd reduction(+ : coupling)
          for (std::size_t k = 0; k < ns; ++k) {
            const double g = sin_b[k] * (tts_a[k] + tts_b[k]);
            rate[k] += g * c;
            coupling += sin_a[k] * g;
          }
          stiffness -= mF * coupling;  // Fbar <= 0
        }
        const double* theta = p_.dust_of(a);
        for (std::size_t k = 0; k < ns; ++k)
          p_.ddust[a * ns + k] = -rate[k] / (2.0 * std::cos(theta[k]));
        dust_stiffness_[a] = cs_iso_ * cs_iso_ / rho_a * stiffness;
      }
    }
  }

  /// Accelerations (38) with viscosity (40), gravity, and du/dt (39) with conductivity; also the
  /// signal speeds for the Courant limit.
  void force_pass() {
    PassTimer::Scope s(timer_, "force");
    const bool visc = phys_.viscosity && (phys_.viscosity->alpha > 0 || phys_.viscosity->beta > 0);
    const bool cond = phys_.adiabatic() && phys_.conductivity && phys_.conductivity->alpha_u > 0;
    if (phys_.adiabatic()) {
      if (visc && cond) force_loop<true, true, true>();
      else if (visc) force_loop<true, true, false>();
      else if (cond) force_loop<true, false, true>();
      else force_loop<true, false, false>();
    } else {
      if (visc) force_loop<false, true, false>();
      else force_loop<false, false, false>();
    }
    if (phys_.gravity) {
      const double w2 = phys_.gravity->omega * phys_.gravity->omega;
      constexpr int z = Dim - 1;
      const std::size_t n = p_.size();
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) p_.a[z][a] -= w2 * p_.x[z][a];
    }
  }

  /// Velocity gradients dv^alpha/dx^beta = -(1/(Omega_a rho_a)) sum_b m_b v_ab^alpha
  /// grad^beta W_ab(h_a) (the paper's eq. 47; Price & Laibe 2020), stored row-major per
  /// particle: velocity_gradient(a)[alpha * Dim + beta].
  void gradient_pass() {
    PassTimer::Scope s(timer_, "gradients");
    const std::size_t n = p_.size();
    grad_v_.resize(n * Dim * Dim);
    const auto period = image_periods(box_);
    std::array<const double*, Dim> pos;
    for (int d = 0; d < Dim; ++d) pos[d] = p_.x[d].data();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      double g[Dim * Dim] = {};
      const double h = p_.h[a], inv_h = 1.0 / h;
      const double gnorm = K::norm() / (K::h_power(h) * h);
      const std::uint64_t end = list_.core_covers(a, h) ? list_.core_end[a] : list_.offsets[a + 1];
      std::array<double, Dim> xa;
      for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
      for (std::uint64_t k = list_.offsets[a]; k < end; ++k) {
        const std::uint32_t b = list_.indices[k];
        double dx[Dim];
        const double r2 = separation(xa, pos, b, list_.images[k], period, dx);
        if (r2 >= (K::radius * h) * (K::radius * h) || r2 == 0.0) continue;
        const double r = std::sqrt(r2);
        const double w = p_.m[b] * gnorm * Shape::df(r * inv_h) / r;  // m_b F_ab / |r_ab|
        for (int i = 0; i < Dim; ++i) {
          const double dv = p_.v[i][a] - p_.v[i][b];
          for (int j = 0; j < Dim; ++j) g[i * Dim + j] += w * dv * dx[j];
        }
      }
      const double factor = -1.0 / (p_.omega[a] * p_.rho[a]);
      for (int i = 0; i < Dim * Dim; ++i) grad_v_[a * Dim * Dim + i] = factor * g[i];
    }
  }
  /// The gradients of the last gradient_pass (empty unless physics asks for them).
  [[nodiscard]] const double* velocity_gradient(std::size_t a) const {
    return grad_v_.data() + a * Dim * Dim;
  }

  /// All derivative passes at the current positions and velocities.
  void derivatives() {
    build_neighbours_pass();
    density_pass();
    if (phys_.velocity_gradients) gradient_pass();
    eos_pass();
    if (!phys_.fixed_particles) force_pass();
    if (phys_.dust) dust_pass();
  }

  /// Global time step: min over particles of C_cour h/v_sig and C_force sqrt(h/|a|).
  double timestep() const {
    double dt = std::numeric_limits<double>::infinity();
    const std::size_t n = p_.size();
#pragma omp parallel for schedule(static) reduction(min : dt) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double h = p_.h[a];
      double dta = std::numeric_limits<double>::infinity();
      if (!phys_.fixed_particles) {
        double a2 = 0.0;
        for (int d = 0; d < Dim; ++d) a2 += p_.a[d][a] * p_.a[d][a];
        dta = phys_.courant * h / vsig_[a];
        if (a2 > 0) dta = std::min(dta, phys_.force_factor * std::sqrt(h / std::sqrt(a2)));
      }
      if (!dust_stiffness_.empty() && dust_stiffness_[a] > 0)
        // Parabolic limit of the dust diffusion (see dust_pass; the paper's eq. 42).
        dta = std::min(dta, phys_.dust_factor / dust_stiffness_[a]);
      dt = std::min(dt, dta);
    }
    return dt;
  }

  void initialise() {
    if (p_.u.empty() && phys_.adiabatic())
      throw std::invalid_argument("adiabatic gas needs initial thermal energies u");
    derivatives();
  }

  /// One kick-drift-kick step of size dt (Price et al. 2018, PASA 35, e031, eqs. 48-51):
  /// velocity-dependent terms use the predicted v = v^n + dt a^n.
  void step(double dt) {
    if (phys_.fixed_particles) {
      dust_only_step(dt);
      return;
    }
    const std::size_t n = p_.size();
    const bool energy = phys_.adiabatic();
    const std::size_t dust_values = p_.dust.size();
    {
      PassTimer::Scope s(timer_, "integrate");
      // The half-step v (and u) are stored in p_.a (and p_.du), so that they travel with the
      // particles through the spatial sort of the neighbour pass; they are moved aside after it.
      double d2max = 0.0;  // largest displacement since the list build; a max: thread-independent
#pragma omp parallel for schedule(static) reduction(max : d2max) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        double d2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          const double acc = p_.a[d][a];
          const double vh = p_.v[d][a] + 0.5 * dt * acc;
          // Not wrapped into the box: the list's periodic images stay valid until the next build.
          p_.x[d][a] += dt * vh;
          displacement_[d][a] += dt * vh;
          d2 += displacement_[d][a] * displacement_[d][a];
          p_.v[d][a] = vh + 0.5 * dt * acc;  // predictor
          p_.a[d][a] = vh;
        }
        d2max = std::max(d2max, d2);
        if (energy) {
          const double dudt = p_.du[a];
          const double uh = p_.u[a] + 0.5 * dt * dudt;
          p_.u[a] = uh + 0.5 * dt * dudt;
          p_.du[a] = uh;
        }
      }
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t i = 0; i < dust_values; ++i) {  // theta like u: half step, predictor
        const double half = p_.dust[i] + 0.5 * dt * p_.ddust[i];
        p_.dust[i] = half + 0.5 * dt * p_.ddust[i];
        p_.ddust[i] = half;
      }
      list_.drift = 2.0 * std::sqrt(d2max);
    }
    update_neighbours_pass();
    {
      PassTimer::Scope s(timer_, "integrate");
      v_half_.resize(Dim * n);
      if (energy) u_half_.resize(n);
      const std::size_t ns = p_.species;
      dust_half_.resize(dust_values);
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        for (int d = 0; d < Dim; ++d) v_half_[d * n + a] = p_.a[d][a];
        if (energy) u_half_[a] = p_.du[a];
        for (std::size_t j = a * ns; j < (a + 1) * ns; ++j) dust_half_[j] = p_.ddust[j];
      }
    }
    density_pass();
    if (phys_.velocity_gradients) gradient_pass();
    eos_pass();
    force_pass();
    if (dust_values > 0) dust_pass();
    {
      PassTimer::Scope s(timer_, "integrate");
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) {
        for (int d = 0; d < Dim; ++d) p_.v[d][a] = v_half_[d * n + a] + 0.5 * dt * p_.a[d][a];
        if (energy) p_.u[a] = u_half_[a] + 0.5 * dt * p_.du[a];
      }
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t i = 0; i < dust_values; ++i)
        p_.dust[i] = dust_half_[i] + 0.5 * dt * p_.ddust[i];
    }
    t_ += dt;
    ++steps_;
  }

 private:
  // ---- pair geometry shared by the pair loops (small, inlined into the vectorised stages) ----

  /// r_a - r_b of the list entry (b, image) for a particle at xa, per axis into dx; returns
  /// |r_ab|^2.
  static double separation(const std::array<double, Dim>& xa,
                           const std::array<const double*, Dim>& pos, std::uint32_t b,
                           std::uint32_t image, const std::array<double, Dim>& period,
                           double (&dx)[Dim]) {
    double r2 = 0.0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = xa[d] - pos[d][b] - NeighbourList::image(image, d) * period[d];
      r2 += dx[d] * dx[d];
    }
    return r2;
  }
  /// Within the support of h_a or of h_b, and not a particle's own entry. Bitwise, not
  /// short-circuit, logic: branch-free, so the loops using it vectorise.
  static bool in_either_support(double r2, double inv_ha, double inv_hb) {
    constexpr double R2 = K::radius * K::radius;
    return ((r2 * inv_ha * inv_ha < R2) | (r2 * inv_hb * inv_hb < R2)) & (r2 > 0.0);
  }
  /// C/h^(nu+1), the factor of F_ab(h) = C/h^(nu+1) f'(r/h), from 1/h (one gather fewer than a
  /// stored per-particle factor); knorm = K::norm(), hoisted by the caller.
  static double gradient_norm(double knorm, double inv_h) {
    double g = knorm * inv_h;
    for (int d = 0; d < Dim; ++d) g *= inv_h;
    return g;
  }

  /// Heun (the leapfrog's kick-drift-kick reduced to a first-order system) on theta alone, for
  /// fixed particles: density, h and the neighbour list stay as initialise() left them.
  void dust_only_step(double dt) {
    const std::size_t m = p_.dust.size();
    {
      PassTimer::Scope s(timer_, "integrate");
      dust_half_.resize(m);
#pragma omp parallel for schedule(static) if (m > kSerialBelow)
      for (std::size_t i = 0; i < m; ++i) {
        dust_half_[i] = p_.dust[i] + 0.5 * dt * p_.ddust[i];
        p_.dust[i] = dust_half_[i] + 0.5 * dt * p_.ddust[i];
      }
    }
    eos_pass();
    dust_pass();
    {
      PassTimer::Scope s(timer_, "integrate");
#pragma omp parallel for schedule(static) if (m > kSerialBelow)
      for (std::size_t i = 0; i < m; ++i) p_.dust[i] = dust_half_[i] + 0.5 * dt * p_.ddust[i];
    }
    t_ += dt;
    ++steps_;
  }

  /// eps = sum_j sin^2 theta_j, sin theta_j and t~_s,j per particle (scratch for the dust
  /// pass). Throws if the dust fractions leave
  /// [0, 1) (a time step far too long, or a bad initial state).
  void dust_state() {
    const std::size_t n = p_.size(), ns = p_.species;
    const OneFluidDust& dust = *phys_.dust;
    eps_.resize(n);
    sin_theta_.resize(n * ns);
    tts_.resize(n * ns);
    long bad = -1;
#pragma omp parallel for schedule(static) reduction(max : bad) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double* theta = p_.dust_of(a);
      double* sn = sin_theta_.data() + a * ns;
      double* tt = tts_.data() + a * ns;
      double eps = 0.0;
      for (std::size_t j = 0; j < ns; ++j) {
        sn[j] = std::sin(theta[j]);
        eps += sn[j] * sn[j];
      }
      if (!(eps < 1.0)) bad = std::max(bad, long(a));
      eps_[a] = eps;
      // Stopping times (physics.md, "stopping-time conventions"; eq. 33 in the tau form).
      double mean_tau = 0.0;  // sum_k eps_k tau_k
      for (std::size_t j = 0; j < ns; ++j) {
        const double eps_j = sn[j] * sn[j];
        if (dust.law == OneFluidDust::Law::kTs) tt[j] = dust.value[j];
        else tt[j] = dust.law == OneFluidDust::Law::kTau ? dust.value[j]
                                                         : eps_j * p_.rho[a] / dust.value[j];
        if (dust.law != OneFluidDust::Law::kTs) mean_tau += eps_j * tt[j];
      }
      for (std::size_t j = 0; j < ns; ++j) tt[j] -= mean_tau;
    }
    if (bad >= 0)
      throw std::runtime_error("dust: the dust fraction of particle " +
                               std::to_string(p_.id[std::size_t(bad)]) +
                               " left [0, 1) (sum of sin^2 theta_j = " +
                               std::to_string(eps_[std::size_t(bad)]) + ")");
  }

  void wrap_positions() {
    const std::size_t n = p_.size();
    for (int d = 0; d < Dim; ++d) {
      if (!box_.periodic[d]) continue;
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
      for (std::size_t a = 0; a < n; ++a) p_.x[d][a] = box_.wrap(d, p_.x[d][a]);
    }
  }
  /// A new list at the current positions (which must be wrapped) and h.
  void rebuild_list() {
    build_neighbours(p_, box_, K::radius, phys_.neighbour_skin, list_, phys_.neighbour_core_skin);
    for (auto& disp : displacement_) disp.assign(p_.size(), 0.0);
    core_only_ = false;
    ++neighbour_builds_;
  }

  /// Newton-Raphson for h_a. Returns 0 converged, 1 outgrew the neighbour list, 2 failed.
  int iterate_h(std::size_t a) {
    const double ma = p_.m[a];
    double h = p_.h[a];
    double lo = 0.0, hi = std::numeric_limits<double>::infinity();  // bracket of the root
    const std::uint64_t begin = list_.offsets[a];
    const auto period = image_periods(box_);
    std::array<double, Dim> xa;
    for (int d = 0; d < Dim; ++d) xa[d] = p_.x[d][a];
    for (int it = 0; it < phys_.h_max_iterations; ++it) {
      if (!list_.covers(a, h)) {
        p_.h[a] = h;
        return 1;
      }
      // The core alone while it covers h (see NeighbourList).
      const std::uint64_t end = list_.core_covers(a, h) ? list_.core_end[a] : list_.offsets[a + 1];
      const double inv_h = 1.0 / h;
      const double r2max = (K::radius * h) * (K::radius * h);
      double w_sum = Shape::f(0.0) * ma;  // self contribution
      double dwdh_sum = -Dim * Shape::f(0.0) * ma;
      // Raw pointers and a SIMD reduction: the sum order is fixed by the build (vector width),
      // never by the thread count.
      const std::uint32_t* idx = list_.indices.data();
      const std::uint32_t* img = list_.images.data();
      const double* mass = p_.m.data();
      std::array<const double*, Dim> pos;
      for (int d = 0; d < Dim; ++d) pos[d] = p_.x[d].data();
#pragma omp simd reduction(+ : w_sum, dwdh_sum)
      for (std::uint64_t k = begin; k < end; ++k) {
        const std::uint32_t b = idx[k];
        double dx[Dim];
        const double r2 = separation(xa, pos, b, img[k], period, dx);
        const double q = std::sqrt(r2) * inv_h;
        const double inside = r2 < r2max ? mass[b] : 0.0;
        const double f = Shape::f(q), df = Shape::df(q);
        w_sum += inside * f;
        dwdh_sum += -inside * (Dim * f + q * df);
      }
      const double norm = K::norm() / K::h_power(h);
      const double rho_sum = norm * w_sum;
      const double drho_dh = norm * inv_h * dwdh_sum;
      const double rho_h = ma * K::h_power(hfact_ * inv_h);  // integer power: libm pow cost 10%
      const double fun = rho_h - rho_sum;
      const double dfun = -Dim * rho_h * inv_h - drho_dh;
      // Safeguarded Newton: rho_sum h^nu never decreases with h (f(q) is non-increasing), so
      // fun > 0 means h is below the unique root; keep a bracket and bisect whenever Newton would
      // leave it (or jump by more than 2x), and expand towards the root while one side is open.
      if (fun > 0) lo = std::max(lo, h);
      else hi = std::min(hi, h);
      double h_new = h - fun / dfun;
      if (!(std::isfinite(h_new) && h_new > lo && h_new < hi && h_new > 0.5 * h &&
            h_new < 2.0 * h)) {
        if (lo > 0.0 && std::isfinite(hi)) h_new = 0.5 * (lo + hi);
        else h_new = fun > 0 ? 1.3 * h : h / 1.3;
      }
      if (!std::isfinite(h_new) || !(h_new > 0.0)) return 2;
      const bool converged = std::abs(h_new - h) < phys_.h_tolerance * h;
      h = h_new;
      if (converged) {
        if (!list_.covers(a, h)) {
          p_.h[a] = h;
          return 1;
        }
        // Density consistent with h (eq. 37), Omega from the last sums (Price 2012, eq. 10).
        p_.h[a] = h;
        p_.rho[a] = ma * K::h_power(hfact_ / h);
        p_.omega[a] = 1.0 + h / (Dim * rho_sum) * drho_dh;
        return 0;
      }
    }
    p_.h[a] = h;
    return 2;
  }

  template <bool kAdiabatic, bool kViscosity, bool kConductivity>
  void force_loop() {
    const std::size_t n = p_.size();
    vsig_.resize(n);
    const double alpha = kViscosity ? phys_.viscosity->alpha : 0.0;
    const double beta = kViscosity ? phys_.viscosity->beta : 0.0;
    const double alpha_u = kConductivity ? phys_.conductivity->alpha_u : 0.0;
    // Hoisted: K::norm() is a function-local static, whose guard check inside the pair loop
    // cost a load and a branch per pair and kept pointers from staying in registers.
    const double knorm = K::norm();
    const auto period = image_periods(box_);
    // Raw pointers and scalar accumulators keep the loop's state in registers (an accumulator
    // array is kept in memory by GCC, chaining every iteration through a store and a load).
    const std::uint32_t* idx = list_.indices.data();
    const std::uint32_t* img = list_.images.data();
    std::array<const double*, Dim> pos, vel;
    for (int d = 0; d < Dim; ++d) {
      pos[d] = p_.x[d].data();
      vel[d] = p_.v[d].data();
    }
    const double *mass = p_.m.data(), *inv_h = inv_h_.data(), *gnorm = gnorm_.data(), *pfac = pfac_.data(),
                 *qfac = qfac_.data(), *cs = cs_.data(), *rho = p_.rho.data(),
                 *omega = p_.omega.data(), *press = P_.data(), *u = p_.u.data();
    const std::uint64_t* offsets = list_.offsets.data();
    // Every pair within the support of max(h_a, h_b) is in the core if the core covers every h.
    const std::uint64_t* ends = core_only_ ? list_.core_end.data() : offsets + 1;
#pragma omp parallel if (n > kSerialBelow)
    {
      // Per-thread scratch for the geometry of one particle's neighbours (see stage 1).
      std::vector<double> scratch;
#pragma omp for schedule(guided)
      for (std::size_t a = 0; a < n; ++a) {
        double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0;
        double du = 0.0, min_approach = 0.0;  // most negative v_ab.r_hat: the signal speed
        const double inv_ha = inv_h[a], gna = gnorm[a], pfa = pfac[a], qfa = qfac[a];
        const double ca = cs[a];
        std::array<double, Dim> xa, va;
        for (int d = 0; d < Dim; ++d) {
          xa[d] = pos[d][a];
          va[d] = vel[d][a];
        }
        const std::uint64_t begin = offsets[a];
        const std::size_t count = ends[a] - begin;
        if (scratch.size() < (Dim + 3) * count) scratch.resize((Dim + 3) * count);
        std::array<double*, Dim> sep;
        for (int d = 0; d < Dim; ++d) sep[d] = scratch.data() + d * count;
        double* const inv_r_of = scratch.data() + Dim * count;
        double* const Fa_of = inv_r_of + count;
        double* const Fb_of = Fa_of + count;
        // Stage 1, vectorised over the neighbours: separations, 1/r (0 outside both supports)
        // and the kernel gradients F_ab(h_a), F_ab(h_b). Taking the square root and division
        // out of the scalar stage removes their latency from its dependency chain.
#pragma omp simd
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = idx[begin + j];
          double dx[Dim];
          const double r2 = separation(xa, pos, b, img[begin + j], period, dx);
          for (int d = 0; d < Dim; ++d) sep[d][j] = dx[d];
          const double inv_hb = inv_h[b];
          const double r = std::sqrt(r2);
          inv_r_of[j] = in_either_support(r2, inv_ha, inv_hb) ? 1.0 / r : 0.0;
          Fa_of[j] = gna * Shape::df(r * inv_ha);
          Fb_of[j] = gradient_norm(knorm, inv_hb) * Shape::df(r * inv_hb);
        }
        // Stage 2, scalar: velocities, pressures, viscosity and the sums.
        for (std::size_t j = 0; j < count; ++j) {
          const double inv_r = inv_r_of[j];
          if (inv_r == 0.0) continue;
          const std::uint32_t b = idx[begin + j];
          double dx[Dim];
          for (int d = 0; d < Dim; ++d) dx[d] = sep[d][j];
          double vdotr = 0.0;
          for (int d = 0; d < Dim; ++d) vdotr += (va[d] - vel[d][b]) * dx[d];
          vdotr *= inv_r;
          const double Fa = Fa_of[j], Fb = Fb_of[j];
          double ta = pfa, tb = pfac[b];
          if constexpr (kViscosity) {
            // q_ab^a/(Omega_a rho_a^2) = -1/2 v_sig,a v_ab.r_hat/(Omega_a rho_a) when approaching.
            const double approach = std::min(vdotr, 0.0);
            const double vsa = alpha * ca - beta * approach;
            const double vsb = alpha * cs[b] - beta * approach;
            ta -= 0.5 * vsa * approach * qfa;
            tb -= 0.5 * vsb * approach * qfac[b];
            min_approach = std::min(min_approach, approach);
          } else {
            min_approach = std::min(min_approach, vdotr);
          }
          const double mb = mass[b];
          const double fscalar = mb * (ta * Fa + tb * Fb) * inv_r;
          acc0 -= fscalar * dx[0];
          if constexpr (Dim > 1) acc1 -= fscalar * dx[1];
          if constexpr (Dim > 2) acc2 -= fscalar * dx[2];
          if constexpr (kAdiabatic) {
            du += mb * ta * vdotr * Fa;
            if constexpr (kConductivity) {
              const double rho_bar = 0.5 * (rho[a] + rho[b]);
              const double vsu = std::sqrt(std::abs(press[a] - press[b]) / rho_bar);
              const double Fbar = 0.5 * (Fa / omega[a] + Fb / omega[b]);
              du += mb * alpha_u * vsu * (u[a] - u[b]) * Fbar / rho_bar;
            }
          }
        }
        const double acc[3] = {acc0, acc1, acc2};
        for (int d = 0; d < Dim; ++d) p_.a[d][a] = acc[d];
        if constexpr (kAdiabatic) p_.du[a] = du;
        // v_sig = max over pairs of max(alpha c_a - beta v.r, c_a - beta v.r) for approaching
        // pairs (c_a - 2 v.r without viscosity), and at least c_a: one min per pair suffices.
        if constexpr (kViscosity) vsig_[a] = std::max(alpha, 1.0) * ca - beta * min_approach;
        else vsig_[a] = ca - 2.0 * min_approach;
      }
    }
  }

  Physics phys_;
  Box<Dim> box_;
  Particles<Dim> p_;
  NeighbourList list_;
  PassTimer timer_;
  double hfact_ = 1.2;
  double cs_iso_ = 1.0;
  double gamma_ = 5.0 / 3.0;
  double t_ = 0.0;
  long steps_ = 0;
  long neighbour_builds_ = 0;
  bool core_only_ = false;  // the force loop may visit only the list's core
  std::array<std::vector<double>, Dim> displacement_;  // since the last list build
  std::vector<char> outgrown_;
  std::vector<std::size_t> todo_;
  // Scratch of the passes (not persistent state).
  std::vector<double> P_, cs_, pfac_, qfac_, inv_h_, gnorm_, vsig_, v_half_, u_half_, grad_v_;
  std::vector<double> eps_, sin_theta_, tts_, dust_stiffness_, dust_half_;  // one-fluid dust
};

}  // namespace multigrain::solver
