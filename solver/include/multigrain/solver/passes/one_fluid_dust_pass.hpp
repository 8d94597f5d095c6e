// One-fluid (MULTIGRAIN) dust: dtheta_j/dt for every species by the paper's eq. 41 in its
// regular form (pairs/one_fluid.hpp), or the rate of another dust variable from the same flux, or
// deps_j/dt by the eps variable's own flux (dust_variables.hpp), and the time-step bound of its
// explicit integration (for eps also a positivity bound).
//
// The bound. deps/dt is linear in the pressure differences, and P depends on eps (eq. 24), so
// the rate of the total eps has a Jacobian whose eigenvalues lie in [-Lambda, 0], Lambda =
// max_a c_s^2 sum_b |w_ab| g_ab (rho_a + rho_b) (Gershgorin with the diagonal; see
// dust_stiffness_term). Per species the Jacobian factors through the total eps, so it has the
// same non-zero eigenvalues. An explicit integrator stable on [-span/dt, 0] of the real axis
// then needs dt <= span/Lambda: span = 2 for Heun (fixed particles), 1 for the leapfrog, which
// reuses the rate of the previous step's predicted state in its first half-kick (linear
// analysis: amplification matrix of trace 1 + 3z/2 and determinant z/2, stable for z = -dt
// Lambda >= -1). The bound returned is dust_factor span/Lambda, so dust_factor <= 1 is stable.
// This replaces the h^2/(eps t~ c_s^2) form of the paper's eq. 42, whose C0 = 0.25 is above the
// bound (about h^2/(6 eps t~ c_s^2) on a 3D cubic-spline lattice; a 1D run at 0.25 blows up).
//
// Adiabatic mixtures. The gas moves against the dust relative to the barycentre, rho_g (v_g - v)
// = -sum_j eps_j t~_s,j grad P =: -F (eq. 28). Its energy equation rho_g (du/dt + (v_g - v).grad
// u) = -P div v_g + (drag heating K |v_d - v_g|^2 = eps t_s |grad P|^2/rho_g for one species)
// gives, with u~ = (1 - eps) u and P div(F/rho_g) + F.grad P/rho_g = div(P F/rho_g),
//   rho du~/dt = -P div v + div((u + P/rho_g) F),
// the gas's enthalpy flux (OneFluid::energy_flux_enthalpy; u + P/rho_g = gamma u). Price &
// Laibe 2015 (MNRAS 451, 813, their thermal energy equation; Phantom) keep only div(u F): they
// drop the pressure work of the relative motion (linear in the perturbation) and the drag
// heating (quadratic), an error of first order in t_s (the one-fluid adiabatic DUSTYWAVE: at K =
// 100, 15x the enthalpy form's). The first term is eq. 39 (the force pass); the second is the
// dust flux of eq. 41 weighted by the pair's mean gas enthalpy (or energy): du~_a/dt += sum_j
// sum_b D_ab,j f (u_a + u_b)/2 (f = gamma or 1), where deps_j,a/dt = -sum_b D_ab,j. m_a D_ab,j is
// antisymmetric, so the total energy is conserved by it to round-off. Here P = (gamma - 1) rho u~
// depends on u~, not on eps: the stiff mode is u~'s, with the same Gershgorin bound and c_s^2
// replaced per pair by (gamma - 1) f (u_a + u_b)/2.
//
// This file: the pass and its sub-passes (the gas energies, the kernel moments, the kappa
// gradients, the density rates, the species rates); the species sums of the rates:
// one_fluid_species_sums.hpp.
// Over 400 lines: the derivations of the time-step bound and of the adiabatic energy flux above
// are the reasons for the code below, and stay beside it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <variant>
#include <vector>

#include "multigrain/solver/dust_variables.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/pairs/geometry.hpp"
#include "multigrain/solver/pairs/one_fluid.hpp"
#include "multigrain/solver/passes/eos_pass.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"
#include "multigrain/solver/passes/one_fluid_species_sums.hpp"
#include "multigrain/solver/passes/one_fluid_state_pass.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class OneFluidDustPass {
 public:
  using K = Kernel<Shape, Dim>;
  static PassInfo info() {
    return {"dust",
            {"x", "v", "m", "rho", "omega", "theta", "u", "eos.P", "eos.inv_h", "eos.gnorm",
             "one_fluid.sin_theta", "one_fluid.tts", "neighbours.list"},
            {"theta.rate", "u.rate"}};
  }

  /// span: the stability interval of the integrator (above). energy_accumulates: an adiabatic
  /// gas's du~/dt was set by an earlier pass (the force pass), so the dust term adds to it;
  /// else the dust term is all of it (fixed particles).
  /// enthalpy_flux: OneFluid::energy_flux_enthalpy; normalise_moment: OneFluid::
  /// normalise_moment; variable: OneFluid::variable (moving particles are those whose energy
  /// accumulates: S then needs drho/dt).
  OneFluidDustPass(GasLaw gas, double dust_factor, double span, bool energy_accumulates,
                   bool enthalpy_flux, bool normalise_moment = false,
                   DustVariable variable = DustVariable::kTheta,
                   DustFlux dust_flux = DustFlux::kMean)
      : gas_(gas),
        dust_factor_(dust_factor),
        span_(span),
        energy_accumulates_(energy_accumulates),
        enthalpy_flux_(enthalpy_flux),
        normalise_moment_(normalise_moment),
        flux_(variable != DustVariable::kEps    ? Flux::kGeometric
              : dust_flux == DustFlux::kDonor   ? Flux::kDonor
              : dust_flux == DustFlux::kLimited ? Flux::kLimited
                                                : Flux::kMean),
        variable_(variable) {}

  double run(ParticleSet<Dim>& p, const Box<Dim>& box, const NeighbourPass<Dim>& nb,
             const EosPass<Dim, Shape>& eos, const OneFluidStatePass<Dim>& state,
             PassTimer& timer) {
    PassTimer::Scope s(timer, "dust");
    const Neighbours nv = neighbours(p, box, nb, eos);
    if (std::holds_alternative<Adiabatic>(gas_)) gas_energies(p, state);
    const double* moment = normalise_moment_ ? kernel_moments(nv) : nullptr;
    const double* grad_kappa = flux_ == Flux::kLimited ? kappa_gradients(nv, state) : nullptr;
    const bool moving_density = variable_ == DustVariable::kSqrtEpsRho && energy_accumulates_;
    const double* rho_rate = moving_density ? density_rates(nv, p) : nullptr;
    const auto [lambda, positivity] =
        species_rates(p, nv, eos, state, moment, grad_kappa, rho_rate);
    const double stable = lambda > 0 ? dust_factor_ * span_ / lambda : kNoBound;
    // A forward-Euler stage below 1/positivity keeps every eps_j >= 0; dust_factor (<= 1) leaves
    // the margin for the later stages' states.
    return positivity > 0 ? std::min(stable, dust_factor_ / positivity) : stable;
  }

 private:
  using Sums = OneFluidSpeciesSums<Dim>;
  using Flux = DustPairFlux;
  using PairFactors = typename Sums::PairFactors;
  using Species = typename Sums::Species;

  /// What every sub-pass reads of the particles and their neighbour list.
  struct Neighbours {
    std::size_t n;
    std::array<const double*, Dim> pos;
    std::array<double, Dim> period;
    const std::uint64_t *offsets, *ends;
    const std::uint32_t *idx, *img;
    const double *inv_h, *gnorm, *mass, *rho;
    double knorm;
  };
  static Neighbours neighbours(const ParticleSet<Dim>& p, const Box<Dim>& box,
                               const NeighbourPass<Dim>& nb, const EosPass<Dim, Shape>& eos) {
    const NeighbourList& list = nb.list();
    Neighbours nv{p.size(),           {},
                  image_periods(box), list.offsets.data(),
                  nb.ends(),          list.indices.data(),
                  list.images.data(), eos.inv_h.data(),
                  eos.gnorm.data(),   p.m.data(),
                  p.rho.data(),       K::norm()};
    for (int d = 0; d < Dim; ++d) nv.pos[d] = p.x[d].data();
    return nv;
  }

  /// The sum over particle a's neighbours b of term(b, r_ab^2, r_a - r_b (its image)),
  /// vectorised over the neighbours. (kernel_moments keeps its loop written out: through this
  /// helper its sums changed in the last bits, and the settling digests with them.)
  template <class Term>
  [[gnu::always_inline]] static double neighbour_sum(const Neighbours& nv, std::size_t a,
                                                     const Term& term) {
    const auto& pos = nv.pos;
    const auto& period = nv.period;
    const std::uint32_t *idx = nv.idx, *img = nv.img;
    std::array<double, Dim> xa;
    for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
    const std::uint64_t begin = nv.offsets[a], end = nv.ends[a];
    double sum = 0.0;
#pragma omp simd reduction(+ : sum)
    for (std::uint64_t j = begin; j < end; ++j) {
      const std::uint32_t b = idx[j];
      double dx[Dim];
      const double r2 = pairs::separation<Dim>(xa, pos, b, img[j], period, dx);
      sum += term(b, r2, dx);
    }
    return sum;
  }

  /// Adiabatic: the gas's own thermal energy u = u~/(1 - eps) per particle, into gas_energy_.
  void gas_energies(ParticleSet<Dim>& p, const OneFluidStatePass<Dim>& state) {
    const std::size_t n = p.size();
    const Field& energy = p.field(kThermalEnergy);
    gas_energy_.resize(n);
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) gas_energy_[a] = energy.value[a] / (1.0 - state.eps[a]);
  }

  /// The moment-normalised operator (OneFluid::normalise_moment): each particle's second moment
  /// of the kernel gradient, M_a = -(1/nu) sum_b (m_b/rho_b) Fbar_ab |r_ab| (1 in the
  /// continuum; 1.022 on a 1D lattice at hfact 1.2, so the plain operator diffuses 2 % fast
  /// there), and every pair weight divided by (M_a + M_b)/2: exact for a quadratic on a
  /// lattice, still symmetric, so each species' dust mass stays conserved to round-off. (Its
  /// Fbar is written out as in stage 1: shared through a function, the 1-species step was
  /// 2.7 % slower, A/B.)
  const double* kernel_moments(const Neighbours& nv) {
    const std::size_t n = nv.n;
    const auto& pos = nv.pos;
    const auto& period = nv.period;
    const std::uint64_t *offsets = nv.offsets, *ends = nv.ends;
    const std::uint32_t *idx = nv.idx, *img = nv.img;
    const double *inv_h = nv.inv_h, *gnorm = nv.gnorm, *mass = nv.mass, *rho = nv.rho;
    const double knorm = nv.knorm;
    moment_.resize(n);
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double inv_ha = inv_h[a], gna = gnorm[a];
      std::array<double, Dim> xa;
      for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
      double sum = 0.0;
#pragma omp simd reduction(+ : sum)
      for (std::uint64_t j = offsets[a]; j < ends[a]; ++j) {
        const std::uint32_t b = idx[j];
        double dx[Dim];
        const double r2 = pairs::separation<Dim>(xa, pos, b, img[j], period, dx);
        const double inv_hb = inv_h[b];
        const bool inside = pairs::in_either_support(r2, inv_ha, inv_hb, K::radius);
        const double r = std::sqrt(r2);
        const double Fbar =
            0.5 * (gna * Shape::df(r * inv_ha) +
                   pairs::gradient_norm<Dim>(knorm, inv_hb) * Shape::df(r * inv_hb));
        sum += inside ? mass[b] / rho[b] * Fbar * r : 0.0;
      }
      moment_[a] = -sum / Dim;
    }
    return moment_.data();
  }

  /// The limited donor cell (pairs::dust_limited_diffusivity): every particle's gradient of
  /// kappa_j = eps_j t~_s,j, sum_b (m_b/rho_b) (kappa_b - kappa_a) grad_a W_ab(h_a) over its
  /// own second moment (exact for a linear kappa on a lattice), laid out [a][dim][species] so
  /// that the species sums read a vector of species at a time.
  const double* kappa_gradients(const Neighbours& nv, const OneFluidStatePass<Dim>& state) {
    const std::size_t n = nv.n, stride = state.stride;
    const double *sin_theta = state.sin_theta.data(), *tts = state.tts.data();
    kappa_.resize(n * stride);
    grad_kappa_.resize(n * Dim * stride);
#pragma omp parallel for schedule(static) if (n > kSerialBelow)
    for (std::size_t q = 0; q < n * stride; ++q) kappa_[q] = sin_theta[q] * sin_theta[q] * tts[q];
    gradients(n, stride, nv.pos, nv.period, nv.offsets, nv.ends, nv.idx, nv.img, nv.inv_h, nv.gnorm,
              nv.mass, nv.rho);
    return grad_kappa_.data();
  }

  /// S = sqrt(eps rho) moves with the density (dust_variables.hpp): drho_a/dt = (1/Omega_a)
  /// sum_b m_b v_ab . grad_a W_ab(h_a) (the SPH continuity equation with the grad-h term, the
  /// exact time derivative of the summation density; Price 2012, JCP 231, 759, eq. 32).
  const double* density_rates(const Neighbours& nv, const ParticleSet<Dim>& p) {
    const std::size_t n = nv.n;
    const double *inv_h = nv.inv_h, *gnorm = nv.gnorm, *mass = nv.mass;
    rho_rate_.resize(n);
    std::array<const double*, Dim> vel;
    for (int d = 0; d < Dim; ++d) vel[d] = p.v[d].data();
    const double* omega = p.omega.data();
#pragma omp parallel for schedule(guided) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) {
      const double inv_ha = inv_h[a], gna = gnorm[a];
      std::array<double, Dim> va;
      for (int d = 0; d < Dim; ++d) va[d] = vel[d][a];
      const double sum = neighbour_sum(nv, a, [&](std::uint32_t b, double r2, const double* dx) {
        const bool inside = (r2 * inv_ha * inv_ha < K::radius * K::radius) & (r2 > 0.0);
        const double r = std::sqrt(r2);
        double vdotr = 0.0;
        for (int d = 0; d < Dim; ++d) vdotr += (va[d] - vel[d][b]) * dx[d];
        const double F = gna * Shape::df(r * inv_ha);
        return inside ? mass[b] * vdotr * F / r : 0.0;
      });
      rho_rate_[a] = sum / omega[a];
    }
    return rho_rate_.data();
  }

  /// Every species' rate of the dust variable (into its field's rate), the dust term of an
  /// adiabatic mixture's du~/dt, and the two rates of the time-step bound: the largest
  /// Gershgorin bound (lambda) and, for the eps variable, the largest rate of its positivity
  /// bound. Three stages per particle: the pair weights vectorised over the neighbours, the
  /// pairs inside a support with their factors, the species sums (OneFluidSpeciesSums).
  std::pair<double, double> species_rates(ParticleSet<Dim>& p, const Neighbours& nv,
                                          const EosPass<Dim, Shape>& eos,
                                          const OneFluidStatePass<Dim>& state, const double* moment,
                                          const double* grad_kappa, const double* rho_rate) {
    Field& theta_field = p.field(dust_variable::field_name(variable_));
    const std::size_t n = nv.n, ns = theta_field.components;
    const auto& pos = nv.pos;
    const auto& period = nv.period;
    const std::uint64_t *offsets = nv.offsets, *ends = nv.ends;
    const std::uint32_t *idx = nv.idx, *img = nv.img;
    const double *inv_h = nv.inv_h, *gnorm = nv.gnorm, *mass = nv.mass, *rho = nv.rho,
                 *press = eos.P.data();
    const double knorm = nv.knorm;
    const double *sin_theta = state.sin_theta.data(), *tts = state.tts.data();
    const std::size_t stride = state.stride;
    const auto* adiabatic = std::get_if<Adiabatic>(&gas_);
    double* const energy_rate = adiabatic ? p.field(kThermalEnergy).rate.data() : nullptr;
    double cs2 = 1.0;
    if (const auto* iso = std::get_if<Isothermal>(&gas_)) cs2 = iso->cs * iso->cs;
    const double* u_gas = gas_energy_.data();
    const double gamma_minus_1 = adiabatic ? adiabatic->gamma - 1.0 : 0.0;
    const double flux_factor = adiabatic && enthalpy_flux_ ? adiabatic->gamma : 1.0;
    double lambda = 0.0;  // largest Gershgorin bound over particles (a max: thread-independent)
    // The eps variable: its own pair flux, and the largest rate of its positivity bound.
    const bool mean_flux = variable_ == DustVariable::kEps;
    double positivity = 0.0;
#pragma omp parallel if (n > kSerialBelow) reduction(max : lambda, positivity)
    {
      std::vector<double> rate(2 * stride), weight, separations, pair_c, pair_d, pair_cu, pair_dx;
      std::vector<std::size_t> pair_row;
#pragma omp for schedule(guided)
      for (std::size_t a = 0; a < n; ++a) {
        const double* sin_a = sin_theta + a * stride;
        const double inv_ha = inv_h[a], gna = gnorm[a], Pa = press[a], rho_a = rho[a];
        const double* tts_a = tts + a * stride;
        std::array<double, Dim> xa;
        for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
        const std::uint64_t begin = offsets[a];
        const std::size_t count = ends[a] - begin;
        if (weight.size() < count) {
          weight.resize(count);
          pair_c.resize(count);
          pair_d.resize(count);
          pair_cu.resize(count);
          pair_row.resize(count);
          if (grad_kappa) {
            separations.resize(count * Dim);
            pair_dx.resize(count * Dim);
          }
        }
        double* const w = weight.data();
        double* const dxs = separations.data();  // [Dim][count] (kLimited)
        // Stage 1, vectorised over the neighbours (as in the force loop): m_b Fbar_ab / |r_ab|,
        // zero outside both supports.
#pragma omp simd
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = idx[begin + j];
          double dx[Dim];
          const double r2 = pairs::separation<Dim>(xa, pos, b, img[begin + j], period, dx);
          const double inv_hb = inv_h[b];
          const bool inside = pairs::in_either_support(r2, inv_ha, inv_hb, K::radius);
          const double r = std::sqrt(r2);
          const double Fbar =
              0.5 * (gna * Shape::df(r * inv_ha) +
                     pairs::gradient_norm<Dim>(knorm, inv_hb) * Shape::df(r * inv_hb));
          const double mb = mass[b];  // loaded unconditionally: a masked load stops vectorising
          w[j] = inside ? mb * Fbar / r : 0.0;
          if (grad_kappa)
            for (int d = 0; d < Dim; ++d) dxs[std::size_t(d) * count + j] = dx[d];
        }
        // Stage 2: the pairs inside a support, with their two pair factors: c for the rates
        // and d (the weight's share of the Gershgorin bound) for the stiffness.
        std::size_t live = 0;  // compacted without a branch, as in gradients()
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = idx[begin + j];
          const double rho_b = rho[b];
          double pair_weight = pairs::dust_pair_weight(w[j], rho_a, rho_b);
          if (moment) pair_weight /= 0.5 * (moment[a] + moment[b]);
          pair_c[live] = pairs::dust_pair_factor(pair_weight, Pa, press[b]);
          pair_d[live] = pairs::dust_stiffness_term(pair_weight, rho_a, rho_b, 1.0);
          if (adiabatic) {
            const double u_mean = flux_factor * 0.5 * (u_gas[a] + u_gas[b]);
            pair_cu[live] = pair_c[live] * u_mean;
            pair_d[live] *= gamma_minus_1 * u_mean;
          }
          pair_row[live] = std::size_t(b) * stride;
          if (grad_kappa)
            for (int d = 0; d < Dim; ++d)
              pair_dx[live * Dim + std::size_t(d)] = dxs[std::size_t(d) * count + j];
          live += w[j] != 0.0;
        }
        // Stage 3: the species sums, a vector of species at a time over the pairs, so the
        // sums stay in registers: rate_k = sum_b c_b g_bk and the stiffness sum_k sin theta_k,a
        // sum_b d_b g_bk (= sum_b d_b sum_k sin theta_k,a g_bk: the coupling of eq. 41's
        // Jacobian, pairs::dust_coupling_term, summed in the other order).
        const PairFactors f{live,          pair_row.data(), pair_c.data(),
                            pair_d.data(), pair_cu.data(),  grad_kappa ? pair_dx.data() : nullptr};
        const Species sp{sin_theta,
                         tts,
                         stride,
                         tts_a,
                         sin_a,
                         grad_kappa,
                         grad_kappa ? grad_kappa + a * Dim * stride : nullptr};
        const bool energy = adiabatic != nullptr;
        std::pair<double, double> sums;
        switch (flux_) {
          case Flux::kLimited:
            sums = Sums::template species_sums_of<Flux::kLimited>(f, sp, energy, rate.data());
            break;
          case Flux::kDonor:
            sums = Sums::template species_sums_of<Flux::kDonor>(f, sp, energy, rate.data());
            break;
          case Flux::kMean:
            sums = Sums::template species_sums_of<Flux::kMean>(f, sp, energy, rate.data());
            break;
          case Flux::kGeometric:
            sums = Sums::template species_sums_of<Flux::kGeometric>(f, sp, energy, rate.data());
            break;
        }
        const auto [stiffness, energy_sum] = sums;
        if (mean_flux) {
          // The eps variable's positivity bound (pairs::dust_mean_diffusivity or
          // pairs::dust_donor_diffusivity).
          double c_sum = 0.0, tts_max = 0.0;
          for (std::size_t q = 0; q < live; ++q) c_sum += std::abs(pair_c[q]);
          for (std::size_t k = 0; k < ns; ++k) tts_max = std::max(tts_max, std::abs(tts_a[k]));
          const double factor =
              flux_ == Flux::kDonor ? pairs::kDustDonorCellFactor : pairs::kDustDonorCap;
          positivity = std::max(positivity, factor * tts_max * c_sum);
        }
        if (adiabatic) {
          // du~_a/dt += sum_j sum_b D_ab,j u_ab with D_ab,j = sin theta_j,a c_b g_bj (above).
          if (energy_accumulates_)
            energy_rate[a] += energy_sum;
          else
            energy_rate[a] = energy_sum;
        }
        dust_variable::rates(variable_, theta_field.of(a), sin_a, state.eps[a], rate.data(), ns,
                             rho_a, rho_rate ? rho_rate[a] : 0.0, theta_field.rate.data() + a * ns);
        lambda = std::max(lambda, cs2 * stiffness);
      }
    }
    return {lambda, positivity};
  }

  /// Every particle's gradient of kappa_j = eps_j t~_s,j (kappa_ filled) for the limited donor
  /// cell, into grad_kappa_: sum_b (m_b/rho_b) (kappa_b - kappa_a) grad_a W_ab(h_a) over its
  /// own second moment, -(1/nu) sum_b (m_b/rho_b) F_ab(h_a) |r_ab| (exact for a linear kappa on
  /// a lattice). Two stages as the rates' loop: the pair weights (m_b/rho_b) F_ab r_ab/|r_ab|
  /// vectorised over the neighbours, then the species sums Lanes species at a time over the
  /// pairs inside h_a, Dim x Lanes accumulators in registers (the species-inner form,
  /// re-reading and re-writing Dim rows of the gradient per pair, took about as long as all of
  /// the mean flux's pass).
  void gradients(std::size_t n, std::size_t stride, const std::array<const double*, Dim>& pos,
                 const std::array<double, Dim>& period, const std::uint64_t* offsets,
                 const std::uint64_t* ends, const std::uint32_t* idx, const std::uint32_t* img,
                 const double* inv_h, const double* gnorm, const double* mass, const double* rho) {
    const double* kappa = kappa_.data();
#pragma omp parallel if (n > kSerialBelow)
    {
      std::vector<double> weight, pair_w;
      std::vector<std::size_t> pair_row;
#pragma omp for schedule(guided)
      for (std::size_t a = 0; a < n; ++a) {
        const double inv_ha = inv_h[a], gna = gnorm[a];
        std::array<double, Dim> xa;
        for (int d = 0; d < Dim; ++d) xa[d] = pos[d][a];
        const std::uint64_t begin = offsets[a];
        const std::size_t count = ends[a] - begin;
        if (weight.size() < count * (Dim + 1)) {
          weight.resize(count * (Dim + 1));
          pair_w.resize(count * Dim);
          pair_row.resize(count);
        }
        double* const w = weight.data();  // [Dim + 1][count]: w dx_d, then w
        double second = 0.0;
#pragma omp simd reduction(+ : second)
        for (std::size_t j = 0; j < count; ++j) {
          const std::uint32_t b = idx[begin + j];
          double dx[Dim];
          const double r2 = pairs::separation<Dim>(xa, pos, b, img[begin + j], period, dx);
          const bool inside = (r2 * inv_ha * inv_ha < K::radius * K::radius) & (r2 > 0.0);
          const double r = std::sqrt(r2);
          const double wj = inside ? mass[b] / rho[b] * gna * Shape::df(r * inv_ha) / r : 0.0;
          second -= wj * r2;
          for (int d = 0; d < Dim; ++d) w[std::size_t(d) * count + j] = wj * dx[d];
          w[Dim * count + j] = wj;
        }
        std::size_t live = 0;  // compacted without a branch: which pairs are inside is random
        for (std::size_t j = 0; j < count; ++j) {
          for (int d = 0; d < Dim; ++d)
            pair_w[live * Dim + std::size_t(d)] = w[std::size_t(d) * count + j];
          pair_row[live] = std::size_t(idx[begin + j]) * stride;
          live += w[Dim * count + j] != 0.0;
        }
        const double scale = second > 0.0 ? Dim / second : 0.0;
        double* const g = grad_kappa_.data() + a * Dim * stride;
        if (stride == 1) {
          Sums::template gradient_sums<1>(live, pair_row.data(), pair_w.data(), kappa, stride, a, 0,
                                          scale, g);
          continue;
        }
        Sums::template species_blocks<Sums::kWidestBlock>(stride, [&](auto lanes, std::size_t k0) {
          Sums::template gradient_sums<decltype(lanes)::value>(live, pair_row.data(), pair_w.data(),
                                                               kappa, stride, a, k0, scale, g);
        });
      }
    }
  }

  GasLaw gas_;
  double dust_factor_, span_;
  bool energy_accumulates_, enthalpy_flux_, normalise_moment_;
  Flux flux_;
  DustVariable variable_;
  std::vector<double> rho_rate_;    // drho/dt per particle (S with moving particles)
  std::vector<double> gas_energy_;  // u = u~/(1 - eps) per particle (adiabatic)
  std::vector<double> moment_;      // M_a (normalise_moment)
  std::vector<double> grad_kappa_;  // grad kappa_j per particle, [a][dim][species] (kLimited)
  std::vector<double> kappa_;       // kappa_j = eps_j t~_s,j per particle (kLimited)
};

}  // namespace multigrain::solver