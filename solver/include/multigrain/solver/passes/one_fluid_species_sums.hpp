// The species sums of the one-fluid dust pass (one_fluid_dust_pass.hpp): for one particle, over
// its pairs inside a support, a block of species at a time so that the sums stay in registers:
// every species' rate, the stiffness of the time-step bound, and the dust term of an adiabatic
// mixture's du~/dt; and the species sums of the kappa gradients of the limited donor cell.
// The block widths and the interleaving were chosen by measurement (benchmarks/README.md).
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "multigrain/solver/pairs/one_fluid.hpp"
#include "multigrain/solver/passes/one_fluid_state_pass.hpp"

namespace multigrain::solver {

/// The pair flux of the species sums: eq. 41's sin theta_a sin theta_b, or the eps variable's
/// mean, donor-cell or limited donor-cell pair diffusivity.
enum class DustPairFlux { kGeometric, kMean, kDonor, kLimited };

template <int Dim>
struct OneFluidSpeciesSums {
  using Flux = DustPairFlux;

  /// One particle's pairs inside a support (stage 2 of the rates): the neighbour's row in the
  /// species arrays (b stride: the species sums then need no multiply per pair), the rate factor c,
  /// the stiffness factor d and, adiabatic, c times the pair's mean gas enthalpy (or energy).
  struct PairFactors {
    std::size_t live;
    const std::size_t* row;
    const double *c, *d, *cu;
    const double* dx;  // r_a - r_b per pair, Dim each (kLimited)
  };
  /// Every particle's species arrays (dust_state's layout) and particle a's own rows.
  struct Species {
    const double *sin_theta, *tts;
    std::size_t stride;
    const double *tts_a, *sin_a;
    const double *grad_kappa, *grad_a;  // [particle][dim][species], a's row (kLimited)
  };

  /// gradients()' species sums for one particle, species k0 to k0 + Lanes, over the pairs in
  /// two interleaved halves with their own accumulators (one chain of dependent adds per
  /// accumulator bounds the loop at a single species: an FMA's latency per pair), summed in a
  /// fixed order.
  template <std::size_t Lanes>
  static void gradient_sums(std::size_t live, const std::size_t* pair_row, const double* pair_w,
                            const double* kappa, std::size_t stride, std::size_t a, std::size_t k0,
                            double scale, double* g) {
    double even[Dim][Lanes] = {}, odd[Dim][Lanes] = {}, ka[Lanes];
    for (std::size_t l = 0; l < Lanes; ++l) ka[l] = kappa[a * stride + k0 + l];
    std::size_t q = 0;
    for (; q + 1 < live; q += 2) {
      const double *k_even = kappa + pair_row[q] + k0, *k_odd = kappa + pair_row[q + 1] + k0;
      const double *w_even = pair_w + q * Dim, *w_odd = w_even + Dim;
#pragma omp simd
      for (std::size_t l = 0; l < Lanes; ++l) {
        const double jump_even = k_even[l] - ka[l], jump_odd = k_odd[l] - ka[l];
        for (int d = 0; d < Dim; ++d) {
          even[d][l] += w_even[d] * jump_even;
          odd[d][l] += w_odd[d] * jump_odd;
        }
      }
    }
    if (q < live) {
      const double* kb = kappa + pair_row[q] + k0;
      const double* wq = pair_w + q * Dim;
#pragma omp simd
      for (std::size_t l = 0; l < Lanes; ++l) {
        const double jump = kb[l] - ka[l];
        for (int d = 0; d < Dim; ++d) even[d][l] += wq[d] * jump;
      }
    }
    for (int d = 0; d < Dim; ++d)
      for (std::size_t l = 0; l < Lanes; ++l)
        g[std::size_t(d) * stride + k0 + l] = (even[d][l] + odd[d][l]) * scale;
  }
  /// The widest block of species the sums take at once: up to this many species per pair are
  /// independent chains of arithmetic in one pass over the pairs. The limited flux's chain per
  /// species is about fifteen dependent operations; four species at a time over the pairs left
  /// the core waiting on them (measured: blocks of 8, 10 species padded to 16, ran faster than
  /// blocks of 4 padded to 12); all of a particle's species at once keep its units busy and read
  /// each neighbour's species rows once (benchmarks/README.md).
  static constexpr std::size_t kWidestBlock = 16;

  /// Calls block(lanes, k0) over a particle's species (the stride a multiple of the lane count)
  /// in blocks of kWidest species at most, lanes a std::integral_constant: kSpeciesLanes times
  /// 1 to kWidest / kSpeciesLanes.
  template <std::size_t kWidest, class Block>
  static void species_blocks(std::size_t stride, Block&& block) {
    constexpr std::size_t kLanes = OneFluidStatePass<Dim>::kSpeciesLanes;
    static_assert(kWidest % kLanes == 0 && kWidest / kLanes <= 4);
    for (std::size_t k0 = 0; k0 < stride; k0 += kWidest) {
      const std::size_t blocks = std::min(stride - k0, kWidest) / kLanes;
      if constexpr (kWidest >= 4 * kLanes)
        if (blocks == 4) {
          block(std::integral_constant<std::size_t, 4 * kLanes>{}, k0);
          continue;
        }
      if constexpr (kWidest >= 3 * kLanes)
        if (blocks == 3) {
          block(std::integral_constant<std::size_t, 3 * kLanes>{}, k0);
          continue;
        }
      if constexpr (kWidest >= 2 * kLanes)
        if (blocks == 2) {
          block(std::integral_constant<std::size_t, 2 * kLanes>{}, k0);
          continue;
        }
      block(std::integral_constant<std::size_t, kLanes>{}, k0);
    }
  }

  /// species_sums with its energy term fixed at compile time and the species in blocks of the
  /// lane count (the stride is 1 or a multiple of it), kWidestBlock at most at a time.
  template <Flux kFlux>
  static std::pair<double, double> species_sums_of(const PairFactors& f, const Species& sp,
                                                   bool energy, double* rate) {
    return energy ? species_sums<true, kFlux>(f, sp, rate)
                  : species_sums<false, kFlux>(f, sp, rate);
  }

  /// Stage 3 of the rates for one particle: fills rate[k] (rate holds 2 stride: the rates, then
  /// scratch for the couplings); returns the stiffness and (kEnergy) sum_j sin theta_j,a sum_b
  /// cu_b g_bj, the dust term of du~_a/dt.
  /// Not inlined: inlined with its four block widths into the rates' loop, it left GCC 12 not
  /// vectorising stage 1's loop (the pass 25 % slower, measured).
  template <bool kEnergy, Flux kFlux>
  [[gnu::noinline]] static std::pair<double, double> species_sums(const PairFactors& f,
                                                                  const Species& sp, double* rate) {
    // Wide blocks for the donor-cell fluxes only: the mean fluxes' few operations per species
    // ran 10 % slower in them (3D, 10 species; measured).
    constexpr std::size_t kWidest = kFlux == Flux::kLimited || kFlux == Flux::kDonor
                                        ? kWidestBlock
                                        : OneFluidStatePass<Dim>::kSpeciesLanes;
    double energy = 0.0;
    double* const coupling = rate + sp.stride;
    if (sp.stride == 1)
      energy = species_block<1, kEnergy, kFlux>(f, sp, 0, rate, coupling);
    else
      species_blocks<kWidest>(sp.stride, [&](auto lanes, std::size_t k0) {
        energy += species_block<decltype(lanes)::value, kEnergy, kFlux>(f, sp, k0, rate, coupling);
      });
    double stiffness = 0.0;
    constexpr bool kMean = kFlux != Flux::kGeometric;
    for (std::size_t k = 0; k < sp.stride; ++k)
      stiffness += pairs::dust_coupling_term(kMean ? 1.0 : sp.sin_a[k], coupling[k]);
    return {stiffness, energy};
  }

  /// The species sums of species k0 to k0 + Lanes over all of one particle's pairs: rate[k] and
  /// coupling[k] (the stiffness sum before its factor sin theta_k,a) for those species; returns
  /// (kEnergy) their share of sum_j sin theta_j,a sum_b cu_b g_bj. kMean: the eps variable's
  /// flux, whose species factor is the capped pair diffusivity kbar_j,ab
  /// (pairs::dust_mean_diffusivity) in place of sin theta_j,a sin theta_j,b (t~_j,a + t~_j,b)
  /// (so the stiffness and energy sums carry no sin theta_j,a).
  template <std::size_t Lanes, bool kEnergy, Flux kFlux>
  static double species_block(const PairFactors& f, const Species& sp, std::size_t k0, double* rate,
                              double* coupling) {
    constexpr bool kMean = kFlux != Flux::kGeometric;
    double sum_rate[Lanes] = {}, sum_coupling[Lanes] = {}, sum_energy[Lanes] = {}, tts_ak[Lanes],
           kappa_ak[Lanes], grad_ak[Dim][Lanes] = {};
    for (std::size_t l = 0; l < Lanes; ++l) {
      tts_ak[l] = sp.tts_a[k0 + l];
      kappa_ak[l] = sp.sin_a[k0 + l] * sp.sin_a[k0 + l] * tts_ak[l];
      if constexpr (kFlux == Flux::kLimited)
        for (int dd = 0; dd < Dim; ++dd)
          grad_ak[dd][l] = sp.grad_a[std::size_t(dd) * sp.stride + k0 + l];
    }
    for (std::size_t q = 0; q < f.live; ++q) {
      const double* sin_b = sp.sin_theta + f.row[q] + k0;
      const double* tts_b = sp.tts + f.row[q] + k0;
      const double c = f.c[q], d = f.d[q], cu = kEnergy ? f.cu[q] : 0.0;
      const double* grad_b =
          kFlux == Flux::kLimited ? sp.grad_kappa + f.row[q] * Dim + k0 : nullptr;
      const double* dxq = kFlux == Flux::kLimited ? f.dx + q * Dim : nullptr;
#pragma omp simd
      for (std::size_t l = 0; l < Lanes; ++l) {
        double g;
        if constexpr (kFlux == Flux::kLimited) {
          // The donors' slopes along the pair: a's towards b, b's towards a (dx = r_a - r_b).
          double slope_a = 0.0, slope_b = 0.0;
          for (int dd = 0; dd < Dim; ++dd) {
            slope_a -= dxq[dd] * grad_ak[dd][l];
            slope_b += dxq[dd] * grad_b[std::size_t(dd) * sp.stride + l];
          }
          g = pairs::dust_limited_diffusivity(kappa_ak[l], sin_b[l] * sin_b[l] * tts_b[l],
                                              tts_ak[l], tts_b[l], c, slope_a, slope_b);
        } else if constexpr (kFlux == Flux::kDonor)
          g = pairs::dust_donor_diffusivity(kappa_ak[l], sin_b[l] * sin_b[l] * tts_b[l], tts_ak[l],
                                            tts_b[l], c);
        else if constexpr (kMean)
          g = pairs::dust_mean_diffusivity(kappa_ak[l], sin_b[l] * sin_b[l] * tts_b[l], c);
        else
          g = pairs::dust_species_factor(sin_b[l], tts_ak[l], tts_b[l]);
        sum_rate[l] += pairs::dust_species_term(g, c);
        sum_coupling[l] += d * (kMean ? std::abs(g) : g);
        if constexpr (kEnergy) sum_energy[l] += pairs::dust_species_term(g, cu);
      }
    }
    double energy = 0.0;
    for (std::size_t l = 0; l < Lanes; ++l) {
      rate[k0 + l] = sum_rate[l];
      coupling[k0 + l] = sum_coupling[l];
      if constexpr (kEnergy) energy += (kMean ? 1.0 : sp.sin_a[k0 + l]) * sum_energy[l];
    }
    return energy;
  }
};

}  // namespace multigrain::solver
