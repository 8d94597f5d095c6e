// Hydrodynamic accelerations (the paper's eq. 38) with artificial viscosity (40), and du/dt (39)
// with artificial conductivity for an adiabatic gas, from the pair terms of pairs/hydro.hpp;
// also the signal speeds and the Courant bound C_cour h/v_sig. The options are template flags
// resolved once per pass, so the pair loop carries no branch for absent physics.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "multigrain/solver/fault_injection.hpp"
#include "multigrain/solver/kernels.hpp"
#include "multigrain/solver/pairs/geometry.hpp"
#include "multigrain/solver/pairs/hydro.hpp"
#include "multigrain/solver/passes/eos_pass.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"
#include "multigrain/solver/physics.hpp"

namespace multigrain::solver {

template <int Dim, class Shape>
class ForcePass {
 public:
  using K = Kernel<Shape, Dim>;
  static PassInfo info() {
    return {"force",
            {"x", "v", "m", "rho", "omega", "u", "eos.P", "eos.cs", "eos.pfac", "eos.qfac",
             "eos.inv_h", "eos.gnorm", "neighbours.list"},
            {"a", "u.rate", "force.vsig"}};
  }

  ForcePass(const Physics& phys)
      : adiabatic_(phys.adiabatic()),
        courant_(phys.courant),
        visc_(phys.viscosity && (phys.viscosity->alpha > 0 || phys.viscosity->beta > 0)),
        cond_(phys.adiabatic() && phys.conductivity && phys.conductivity->alpha_u > 0),
        alpha_(visc_ ? fault::kViscosity * phys.viscosity->alpha : 0.0),
        beta_(visc_ ? fault::kViscosity * phys.viscosity->beta : 0.0),
        alpha_u_(cond_ ? phys.conductivity->alpha_u : 0.0) {}

  /// Writes a (overwriting it) and du/dt; returns the Courant bound.
  double run(ParticleSet<Dim>& p, const Box<Dim>& box, const NeighbourPass<Dim>& nb,
             const EosPass<Dim, Shape>& eos, PassTimer& timer) {
    PassTimer::Scope s(timer, "force");
    if (adiabatic_) {
      if (visc_ && cond_)
        loop<true, true, true>(p, box, nb, eos);
      else if (visc_)
        loop<true, true, false>(p, box, nb, eos);
      else if (cond_)
        loop<true, false, true>(p, box, nb, eos);
      else
        loop<true, false, false>(p, box, nb, eos);
    } else {
      if (visc_)
        loop<false, true, false>(p, box, nb, eos);
      else
        loop<false, false, false>(p, box, nb, eos);
    }
    double dt = kNoBound;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(min : dt) if (n > kSerialBelow)
    for (std::size_t a = 0; a < n; ++a) dt = std::min(dt, courant_ * p.h[a] / vsig_[a]);
    return dt;
  }

  /// The signal speed of the last evaluation, per particle.
  [[nodiscard]] const std::vector<double>& signal_speed() const {
    return vsig_;
  }

 private:
  template <bool kAdiabatic, bool kViscosity, bool kConductivity>
  void loop(ParticleSet<Dim>& p, const Box<Dim>& box, const NeighbourPass<Dim>& nb,
            const EosPass<Dim, Shape>& eos) {
    const std::size_t n = p.size();
    vsig_.resize(n);
    const double alpha = alpha_, beta = beta_;
    const Coefficients hydro{alpha_, beta_, alpha_u_};
    // Hoisted: K::norm() is a function-local static, whose guard check inside the pair loop
    // cost a load and a branch per pair and kept pointers from staying in registers.
    const double knorm = K::norm();
    const auto period = image_periods(box);
    const NeighbourList& list = nb.list();
    // Raw pointers and scalar accumulators keep the loop's state in registers (an accumulator
    // array is kept in memory by GCC, chaining every iteration through a store and a load).
    const std::uint32_t* idx = list.indices.data();
    const std::uint32_t* img = list.images.data();
    std::array<const double*, Dim> pos, vel;
    for (int d = 0; d < Dim; ++d) {
      pos[d] = p.x[d].data();
      vel[d] = p.v[d].data();
    }
    Field* energy = kAdiabatic ? &p.field(kThermalEnergy) : nullptr;
    const double *mass = p.m.data(), *inv_h = eos.inv_h.data(), *gnorm = eos.gnorm.data(),
                 *pfac = eos.pfac.data(), *qfac = eos.qfac.data(), *cs = eos.cs.data(),
                 *rho = p.rho.data(), *omega = p.omega.data(), *press = eos.P.data(),
                 *u = kAdiabatic ? energy->value.data() : nullptr;
    double* du_dt = kAdiabatic ? energy->rate.data() : nullptr;
    double* const vsig = vsig_.data();
    std::array<double*, Dim> accel;
    for (int d = 0; d < Dim; ++d) accel[d] = p.a[d].data();
    const std::uint64_t* offsets = list.offsets.data();
    // Every pair within the support of max(h_a, h_b) is in the core if the core covers every h.
    const std::uint64_t* ends = nb.ends();
#pragma omp parallel if (n > kSerialBelow)
    {
      // Per-thread scratch for one particle's neighbours: their values in columns (2D and 3D),
      // the geometry of 1D's two stages.
      std::vector<double> scratch;
#pragma omp for schedule(guided)
      for (std::size_t a = 0; a < n; ++a) {
        double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0;
        double du = 0.0, min_approach = 0.0;  // most negative v_ab.r_hat: the signal speed
        const double inv_ha = inv_h[a], gna = gnorm[a];
        const Particle pa{pfac[a],
                          qfac[a],
                          cs[a],
                          kConductivity ? press[a] : 0.0,
                          kConductivity ? rho[a] : 0.0,
                          kConductivity ? u[a] : 0.0,
                          kConductivity ? omega[a] : 0.0};
        std::array<double, Dim> xa, va;
        for (int d = 0; d < Dim; ++d) {
          xa[d] = pos[d][a];
          va[d] = vel[d][a];
        }
        const std::uint64_t begin = offsets[a];
        const std::size_t count = ends[a] - begin;
        if constexpr (Dim > 1) {
          // The neighbours' values copied into columns, then one vectorised loop over them
          // (neighbour_sums). Without periodic images among a's entries (most particles of a
          // large box), the separations skip the image arithmetic.
          constexpr std::size_t kColumns = Columns<kViscosity, kConductivity>::kCount;
          if (scratch.size() < kColumns * count) scratch.resize(kColumns * count);
          const Arrays in{pos, vel,   idx + begin, img + begin, mass,  inv_h,  pfac, qfac,
                          cs,  press, rho,         u,           omega, period, knorm};
          const Sums sums = list.imaged[a]
                                ? neighbour_sums<true, kAdiabatic, kViscosity, kConductivity>(
                                      in, count, scratch.data(), xa, va, pa, inv_ha, gna, hydro)
                                : neighbour_sums<false, kAdiabatic, kViscosity, kConductivity>(
                                      in, count, scratch.data(), xa, va, pa, inv_ha, gna, hydro);
          acc0 = sums.acc[0];
          acc1 = sums.acc[1];
          acc2 = sums.acc[2];
          du = sums.du;
          min_approach = sums.min_approach;
        } else {
          // About 5 neighbours in 1D: here a single vector loop cost 25 % more than these two
          // stages (10.5 against 8.4 ns per pair).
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
            const double r2 = pairs::separation<Dim>(xa, pos, b, img[begin + j], period, dx);
            for (int d = 0; d < Dim; ++d) sep[d][j] = dx[d];
            const double inv_hb = inv_h[b];
            const double r = std::sqrt(r2);
            inv_r_of[j] = pairs::in_either_support(r2, inv_ha, inv_hb, K::radius) ? 1.0 / r : 0.0;
            Fa_of[j] = gna * Shape::df(r * inv_ha);
            Fb_of[j] = pairs::gradient_norm<Dim>(knorm, inv_hb) * Shape::df(r * inv_hb);
          }
          // Stage 2, scalar: velocities, pressures, viscosity and the sums.
          for (std::size_t j = 0; j < count; ++j) {
            const double inv_r = inv_r_of[j];
            if (inv_r == 0.0) continue;
            const std::uint32_t b = idx[begin + j];
            double dx[Dim];
            for (int d = 0; d < Dim; ++d) dx[d] = sep[d][j];
            const double Fa = Fa_of[j], Fb = Fb_of[j];
            double vdotr = 0.0;
            for (int d = 0; d < Dim; ++d) vdotr += (va[d] - vel[d][b]) * dx[d];
            const PairTerms t = pair_terms<kAdiabatic, kViscosity, kConductivity>(
                pa,
                {pfac[b], qfac[b], cs[b], kConductivity ? press[b] : 0.0,
                 kConductivity ? rho[b] : 0.0, kConductivity ? u[b] : 0.0,
                 kConductivity ? omega[b] : 0.0},
                mass[b], vdotr * inv_r, inv_r, Fa, Fb, hydro);
            min_approach = std::min(min_approach, t.approach);
            acc0 -= t.f * dx[0];
            du += t.du;
          }
        }
        const double acc[3] = {acc0, acc1, acc2};
        for (int d = 0; d < Dim; ++d) accel[d][a] = acc[d];
        if constexpr (kAdiabatic) du_dt[a] = du;
        // v_sig = max over pairs of max(alpha c_a - beta v.r, c_a - beta v.r) for approaching
        // pairs (c_a - 2 v.r without viscosity), and at least c_a: one min per pair suffices.
        if constexpr (kViscosity)
          vsig[a] = std::max(alpha, 1.0) * pa.cs - beta * min_approach;
        else
          vsig[a] = pa.cs - 2.0 * min_approach;
      }
    }
  }

  /// What the pair terms read of one particle: P/(Omega rho^2), 1/(Omega rho), c_s, and for
  /// the conductivity P, rho, u and Omega (0 without it); plain values, gathered by the loop.
  struct Particle {
    double pfac, qfac, cs, P, rho, u, omega;
  };
  struct Coefficients {
    double alpha, beta, alpha_u;
  };
  /// One pair's share, dv_a/dt|_b = -f r_ab, du_a/dt|_b, and the projected velocity the signal
  /// speed takes its minimum over (capped at 0 with viscosity).
  struct PairTerms {
    double f, du, approach;
  };
  /// The pair physics of eqs. 38-40 (pairs/hydro.hpp), from v_ab . r_hat, 1/|r_ab| and the
  /// kernel gradients F_ab(h_a), F_ab(h_b): the 3D and 1D loops share it. The result is built
  /// in one return: filled member by member, it stayed in memory and GCC 12 did not vectorise
  /// the 3D loop (12.5 against 5.2 ns per pair).
  template <bool kAdiabatic, bool kViscosity, bool kConductivity>
  [[gnu::always_inline]] static PairTerms pair_terms(const Particle& pa, const Particle& pb,
                                                     double mb, double vdotr, double inv_r,
                                                     double Fa, double Fb, const Coefficients& c) {
    double approach = vdotr, ta = pa.pfac, tb = pb.pfac, du = 0.0;
    if constexpr (kViscosity) {
      approach = std::min(vdotr, 0.0);
      ta = pairs::pressure_term(ta, pa.qfac, pairs::signal_speed(c.alpha, c.beta, pa.cs, approach),
                                approach);
      tb = pairs::pressure_term(tb, pb.qfac, pairs::signal_speed(c.alpha, c.beta, pb.cs, approach),
                                approach);
    }
    if constexpr (kAdiabatic) {
      du = pairs::energy_rate(mb, ta, vdotr, Fa);
      if constexpr (kConductivity)
        du += pairs::conductivity_rate(mb, c.alpha_u, pa.P, pb.P, pa.rho, pb.rho, pa.u, pb.u,
                                       Fa / pa.omega, Fb / pb.omega);
    }
    return {pairs::force_scalar(mb, ta, Fa, tb, Fb, inv_r), du, approach};
  }

  /// The particle's pointers, gathered so that neighbour_sums can copy them to locals (read
  /// through the OpenMP region's shared data, GCC 12 reloaded them per lane as gathers).
  struct Arrays {
    std::array<const double*, Dim> pos, vel;
    const std::uint32_t *idx, *img;  // the particle's entries
    const double *mass, *inv_h, *pfac, *qfac, *cs, *press, *rho, *u, *omega;
    std::array<double, Dim> period;
    double knorm;
  };
  struct Sums {
    std::array<double, 3> acc;
    double du, min_approach;
  };
  /// The per-neighbour columns of neighbour_sums' first stage: the separation r_ab (Dim), its
  /// square, v_ab . r_ab, then the neighbour's 1/h, m, P/(Omega rho^2), with viscosity its
  /// 1/(Omega rho) and c_s, with conductivity its P, rho, u and Omega; `count` entries each, in
  /// one scratch.
  template <bool kViscosity, bool kConductivity>
  struct Columns {
    static constexpr std::size_t kCount = Dim + 5 + (kViscosity ? 2 : 0) + (kConductivity ? 4 : 0);
    std::array<double*, Dim> dx;
    double *r2, *vdotr, *inv_h, *mass, *pfac, *qfac, *cs, *press, *rho, *u, *omega;
    Columns(double* scratch, std::size_t count) {
      double* next = scratch;
      auto take = [&](bool wanted) {
        double* column = wanted ? next : nullptr;
        if (wanted) next += count;
        return column;
      };
      for (int d = 0; d < Dim; ++d) dx[d] = take(true);
      r2 = take(true);
      vdotr = take(true);
      inv_h = take(true);
      mass = take(true);
      pfac = take(true);
      qfac = take(kViscosity);
      cs = take(kViscosity);
      press = take(kConductivity);
      rho = take(kConductivity);
      u = take(kConductivity);
      omega = take(kConductivity);
    }
  };
  /// The 3D (and 2D) pair sums of one particle over its `count` entries (about 60 in 3D), in two
  /// stages through `scratch` (Columns<...>::kCount * count doubles):
  /// 1. one entry at a time: the separation (image included), v_ab . r_ab and the neighbour's
  ///    values, into contiguous columns;
  /// 2. one vectorised loop over the columns: 1/r (0 outside both supports), the kernel
  ///    gradients F_ab(h_a), F_ab(h_b), pressures, viscosity and the sums. An entry outside both
  ///    supports has 1/r = 0 and F_a = F_b = 0, so every term of it is 0 without a branch.
  /// Why two stages: as one vectorised loop, GCC 12 read each of the 11 neighbour arrays with a
  /// gather (22 per 16 lanes), and on this machine (AMD Zen 4) those cost more than stage 1's
  /// scalar loads and stores. Alternated A/B at 47^3, 1 thread, ns per pair: 5.63-5.97 (one
  /// loop), 4.80-5.02 (these stages); stage 1 as a pure copy, the separations in stage 2, ran as
  /// one loop did; stage 2 scalar cost 7.6 against 5.4 (an earlier measurement). The sums'
  /// order changes with the vector loop's shape, so the bits differ from the single loop's at
  /// round-off (still the same for any thread count). kImages false: no entry refers to a
  /// periodic image (the list's `imaged` flag).
  template <bool kImages, bool kAdiabatic, bool kViscosity, bool kConductivity>
  [[gnu::always_inline]] static Sums neighbour_sums(const Arrays& arrays, std::size_t count,
                                                    double* scratch,
                                                    const std::array<double, Dim>& xa_in,
                                                    const std::array<double, Dim>& va_in,
                                                    const Particle& pa, double inv_ha, double gna,
                                                    const Coefficients& hydro) {
    const auto pos = arrays.pos, vel = arrays.vel;
    const std::uint32_t *const idx = arrays.idx, *const img = arrays.img;
    const double *const mass = arrays.mass, *const inv_h = arrays.inv_h, *const pfac = arrays.pfac,
                        *const qfac = arrays.qfac, *const cs = arrays.cs,
                        *const press = arrays.press, *const rho = arrays.rho, *const u = arrays.u,
                        *const omega = arrays.omega;
    const auto period = arrays.period, xa = xa_in, va = va_in;
    const double knorm = arrays.knorm;
    const Columns<kViscosity, kConductivity> col(scratch, count);
    // Stage 1. safelen(1) keeps it scalar: GCC would otherwise vectorise it with gathers.
#pragma omp simd safelen(1)
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint32_t b = idx[j];
      double dx[Dim];
      col.r2[j] = pairs::separation<Dim, kImages>(xa, pos, b, img[j], period, dx);
      double vdotr = 0.0;
      for (int d = 0; d < Dim; ++d) {
        col.dx[d][j] = dx[d];
        vdotr += (va[d] - vel[d][b]) * dx[d];
      }
      col.vdotr[j] = vdotr;
      col.inv_h[j] = inv_h[b];
      col.mass[j] = mass[b];
      col.pfac[j] = pfac[b];
      if constexpr (kViscosity) {
        col.qfac[j] = qfac[b];
        col.cs[j] = cs[b];
      }
      if constexpr (kConductivity) {
        col.press[j] = press[b];
        col.rho[j] = rho[b];
        col.u[j] = u[b];
        col.omega[j] = omega[b];
      }
    }
    // Stage 2: entry j's values are row j of the columns.
    const double *const col_dx0 = col.dx[0], *const col_dx1 = col.dx[Dim > 1 ? 1 : 0],
                        *const col_dx2 = col.dx[Dim > 2 ? 2 : 0], *const col_r2 = col.r2,
                        *const col_vdotr = col.vdotr, *const col_inv_h = col.inv_h,
                        *const col_mass = col.mass, *const col_pfac = col.pfac,
                        *const col_qfac = col.qfac, *const col_cs = col.cs,
                        *const col_press = col.press, *const col_rho = col.rho,
                        *const col_u = col.u, *const col_omega = col.omega;
    double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0, du = 0.0, min_approach = 0.0;
#pragma omp simd reduction(+ : acc0, acc1, acc2, du) reduction(min : min_approach)
    for (std::size_t j = 0; j < count; ++j) {
      const double r2 = col_r2[j], inv_hb = col_inv_h[j];
      const double r = std::sqrt(r2);
      const double inv_r = pairs::in_either_support(r2, inv_ha, inv_hb, K::radius) ? 1.0 / r : 0.0;
      const double Fa = gna * Shape::df(r * inv_ha);
      const double Fb = pairs::gradient_norm<Dim>(knorm, inv_hb) * Shape::df(r * inv_hb);
      const PairTerms t = pair_terms<kAdiabatic, kViscosity, kConductivity>(
          pa,
          {col_pfac[j], kViscosity ? col_qfac[j] : 0.0, kViscosity ? col_cs[j] : 0.0,
           kConductivity ? col_press[j] : 0.0, kConductivity ? col_rho[j] : 0.0,
           kConductivity ? col_u[j] : 0.0, kConductivity ? col_omega[j] : 0.0},
          col_mass[j], col_vdotr[j] * inv_r, inv_r, Fa, Fb, hydro);
      min_approach = std::min(min_approach, t.approach);
      acc0 -= t.f * col_dx0[j];
      acc1 -= t.f * col_dx1[j];
      if constexpr (Dim > 2) acc2 -= t.f * col_dx2[j];
      du += t.du;
    }
    return {{acc0, acc1, acc2}, du, min_approach};
  }

  bool adiabatic_;
  double courant_;
  bool visc_, cond_;
  double alpha_, beta_, alpha_u_;
  std::vector<double> vsig_;  // scratch, with the Courant bound
};

}  // namespace multigrain::solver
