// Two-fluid drag (the paper's eqs. 9-12, 44-47) on gas and dust lattices against independent
// truths: momentum exchanged pairwise (to round-off), kinetic energy lost = heat gained, the
// uniform DUSTYBOX relaxation e^(-t/t_s) (physics.md §1; Laibe & Price 2011) for the explicit
// rates and the stiff-safe update, the terminal (barycentric) state as t_s -> 0, no overshoot
// for any tau/t_s, and zero reconstructed drag for a linear velocity field. Solver-only link.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/lists/cross_list.hpp"
#include "multigrain/solver/passes/density_pass.hpp"
#include "multigrain/solver/passes/drag_pass.hpp"
#include "multigrain/solver/passes/neighbour_pass.hpp"

using namespace multigrain::solver;

namespace {

/// Gas and dust phases on lattices of n per side (dust offset by half a spacing if asked), with
/// densities from the h-rho iteration, and the cross lists between gas and each phase.
template <int Dim>
struct Mixture {
  Box<Dim> box;
  ParticleSet<Dim> gas;
  std::vector<ParticleSet<Dim>> dust;
  std::vector<CrossList> gd, dg;
  std::vector<double> cs;  // the gas sound speed (1) seen by the drag pass
  PassTimer timer;

  Mixture(int n, double rho_g, const std::vector<double>& rho_d, bool offset) {
    const double dx = 1.0 / n;
    for (int d = 0; d < Dim; ++d) {
      box.lo[d] = 0.0;
      box.hi[d] = 1.0;
      box.periodic[d] = true;
    }
    auto place = [&](double rho, double shift) {
      ParticleSet<Dim> p;
      const auto lat = make_lattice(Dim, LatticeKind::kCubic, {n, n, n}, dx, {shift, shift, shift});
      p.resize(lat.x[0].size());
      for (int d = 0; d < Dim; ++d) p.x[d] = lat.x[d];
      for (int d = 0; d < Dim; ++d)
        for (auto& x : p.x[d]) x = box.wrap(d, x);
      std::fill(p.m.begin(), p.m.end(), rho * std::pow(dx, Dim));
      std::fill(p.h.begin(), p.h.end(), 1.2 * dx);
      NeighbourPass<Dim> nb(2.0, 0.1, 0.01);
      nb.build(p, box, timer);
      DensityPass<Dim, CubicSpline> density(1.2, 1e-12, 50);
      density.run(p, box, nb, timer);
      return p;
    };
    gas = place(rho_g, 0.0);
    for (double r : rho_d) dust.push_back(place(r, offset ? 0.5 * dx : 0.0));
    for (auto& d : dust) {
      gd.emplace_back();
      build_cross_neighbours(gas, d, box, 2.0, 0.1, gd.back());
      dg.push_back(transpose(gd.back(), d.size()));
    }
    cs.assign(gas.size(), 1.0);
  }
  /// The cross lists again with a core (the solver's skins), the pair loops in it if `core`.
  void use_core(bool core) {
    for (std::size_t j = 0; j < dust.size(); ++j) {
      build_cross_neighbours(gas, dust[j], box, 2.0, 0.1, gd[j], 0.01);
      dg[j] = transpose(gd[j], dust[j].size());
      decide_core(gd[j], dg[j], gas.h, dust[j].h);
      if (!core) gd[j].core_only = dg[j].core_only = false;
    }
  }
  std::vector<typename DragPass<Dim, CubicSpline>::Phase> phases(const double* grad = nullptr) {
    std::vector<typename DragPass<Dim, CubicSpline>::Phase> ph;
    for (std::size_t j = 0; j < dust.size(); ++j) ph.push_back({&dust[j], &gd[j], &dg[j], grad});
    return ph;
  }
  /// The drag pass's pairs at these positions, then its stiff-safe update over tau (`kicked`:
  /// as the second half-step's relaxation, which takes several phases in reverse order).
  template <class Drag>
  void relax(Drag& drag, Field* u, double tau, const double* grad = nullptr, bool kicked = false) {
    const typename Drag::Gas g{&gas, u, grad, cs.data()};
    drag.prepare(g, phases(grad), box, timer);
    drag.relax(g, phases(grad), box, tau, kicked, timer);
  }
  /// The explicit rates; returns the pass's time-step bound.
  template <class Drag>
  double accelerate(Drag& drag, Field* u, const double* grad = nullptr) {
    const typename Drag::Gas g{&gas, u, grad, cs.data()};
    return drag.accelerate(g, phases(grad), box, timer);
  }
  [[nodiscard]] std::array<double, Dim> momentum() const {
    std::array<double, Dim> P{};
    for (int d = 0; d < Dim; ++d) {
      for (std::size_t a = 0; a < gas.size(); ++a) P[d] += gas.m[a] * gas.v[d][a];
      for (const auto& s : dust)
        for (std::size_t a = 0; a < s.size(); ++a) P[d] += s.m[a] * s.v[d][a];
    }
    return P;
  }
  [[nodiscard]] double kinetic() const {
    double E = 0.0;
    auto add = [&](const ParticleSet<Dim>& s) {
      for (std::size_t a = 0; a < s.size(); ++a)
        for (int d = 0; d < Dim; ++d) E += 0.5 * s.m[a] * s.v[d][a] * s.v[d][a];
    };
    add(gas);
    for (const auto& s : dust) add(s);
    return E;
  }
};

TwoFluid constant_k(std::vector<double> K, Reconstruction r = Reconstruction::kOff,
                    DragIntegration i = DragIntegration::kImplicit) {
  TwoFluid t;
  t.drag = ConstK{std::move(K)};
  t.reconstruct = r;
  t.integration = i;
  return t;
}

}  // namespace

TEST(DragPairs, McLimiterKeepsAgreeingSlopesAndDropsDisagreeingOnes) {
  EXPECT_EQ(pairs::mc_slope(1.0, -1.0), 0.0);
  EXPECT_EQ(pairs::mc_slope(0.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(pairs::mc_slope(3.0, 3.0), 3.0);     // a linear field: its slope
  EXPECT_DOUBLE_EQ(pairs::mc_slope(-1.0, -5.0), -2.0);  // limited by 2 |S_a|
  EXPECT_DOUBLE_EQ(pairs::mc_slope(2.0, 3.0), 2.5);     // the mean when smooth
  EXPECT_NEAR(pairs::reconstructed(Reconstruction::kLinear, 0.3, 0.1, 3.0, 3.0), 0.0, 1e-15);
  EXPECT_NEAR(pairs::relaxed_fraction(1e-12), 1.0, 1e-12);
  EXPECT_NEAR(pairs::relaxed_fraction(2.0), (1 - std::exp(-2.0)) / 2.0, 1e-15);
}

template <int Dim>
void uniform_box_relaxes_at_the_stopping_time(bool offset) {
  // physics.md §1: dv/dt = -(v_d - v_g)/t_s with t_s = rho_g rho_d/(K (rho_g + rho_d)).
  const double rho_g = 1.0, rho_d = 0.5, K = 0.35;
  const double ts = rho_g * rho_d / (K * (rho_g + rho_d));
  for (double tau_over_ts : {0.01, 1.0, 1e4}) {
    Mixture<Dim> mix(Dim == 1 ? 64 : 12, rho_g, {rho_d}, offset);
    for (auto& v : mix.dust[0].v[0]) v = 1.0;
    const auto P0 = mix.momentum();
    DragPass<Dim, CubicSpline> drag(constant_k({K}), 0.9, 1.0);
    mix.relax(drag, nullptr, tau_over_ts * ts);
    const double exact = std::exp(-tau_over_ts);
    const double vbar = rho_d / (rho_g + rho_d);  // barycentric velocity (conserved)
    double worst = 0.0;
    for (std::size_t a = 0; a < mix.gas.size(); ++a) {
      // Gas at vbar (1 - e^-t/ts), dust at vbar + (1 - vbar) e^-t/ts.
      worst = std::max(worst, std::abs(mix.gas.v[0][a] - vbar * (1 - exact)));
      for (int d = 1; d < Dim; ++d) worst = std::max(worst, std::abs(mix.gas.v[d][a]));
    }
    for (std::size_t i = 0; i < mix.dust[0].size(); ++i)
      worst = std::max(worst, std::abs(mix.dust[0].v[0][i] - (vbar + (1 - vbar) * exact)));
    const auto P = mix.momentum();
    std::printf("%dD %s: tau/t_s = %g: max velocity error %.2e; momentum drift %.1e\n", Dim,
                offset ? "offset" : "co-located", tau_over_ts, worst, std::abs(P[0] - P0[0]));
    // The SPH sum of the double-hump kernel over a lattice, sum (m/rho) nu D r_hat r_hat, is 1
    // to about 0.4 % at h = 1.2 dx (see the explicit test): the rate, and so the velocities at
    // tau ~ t_s, carry that interpolation error; none remains in the terminal state.
    EXPECT_LT(worst, tau_over_ts > 100 ? 1e-12 : 3e-3) << "tau/t_s " << tau_over_ts;
    EXPECT_LT(std::abs(P[0] - P0[0]), 1e-13 * std::abs(P0[0]));
  }
}

TEST(DragImplicit, UniformBoxRelaxesAtTheStoppingTimeIn1D) {
  uniform_box_relaxes_at_the_stopping_time<1>(false);
  uniform_box_relaxes_at_the_stopping_time<1>(true);
}
TEST(DragImplicit, UniformBoxRelaxesAtTheStoppingTimeIn3D) {
  uniform_box_relaxes_at_the_stopping_time<3>(false);
  uniform_box_relaxes_at_the_stopping_time<3>(true);
}

TEST(DragExplicit, RatesMatchTheStoppingTimeAndConserveMomentumAndEnergy) {
  // Random velocities on offset 3D lattices: sum m a = 0 (pairwise), sum m_g du/dt = -sum m v.a
  // (eq. 11), and for the uniform state v_g = 0, v_d = 1 the rates are K (v_d - v_g)/rho.
  const double rho_g = 1.0, rho_d = 0.5, K = 2.0;
  Mixture<3> mix(10, rho_g, {rho_d}, true);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (auto* s : {&mix.gas, &mix.dust[0]})
    for (int d = 0; d < 3; ++d)
      for (auto& v : s->v[d]) v = gauss(rng);
  Field& u = mix.gas.add_field(kThermalEnergy, 1);
  for (auto* s : {&mix.gas, &mix.dust[0]})
    for (int d = 0; d < 3; ++d) std::fill(s->a[d].begin(), s->a[d].end(), 0.0);
  DragPass<3, CubicSpline> drag(constant_k({K}, Reconstruction::kOff, DragIntegration::kExplicit),
                                0.9, 1.0);
  const double bound = mix.accelerate(drag, &u);
  EXPECT_NEAR(bound, 0.9 * rho_g * rho_d / (K * (rho_g + rho_d)), 1e-3 * bound);
  double force[3] = {}, scale = 0.0, power = 0.0, heat = 0.0;
  for (auto* s : {&mix.gas, &mix.dust[0]})
    for (std::size_t a = 0; a < s->size(); ++a)
      for (int d = 0; d < 3; ++d) {
        force[d] += s->m[a] * s->a[d][a];
        scale += std::abs(s->m[a] * s->a[d][a]);
        power += s->m[a] * s->v[d][a] * s->a[d][a];
      }
  for (std::size_t a = 0; a < mix.gas.size(); ++a) heat += mix.gas.m[a] * u.rate[a];
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(force[d]), 1e-14 * scale) << "axis " << d;
  EXPECT_LT(power, 0.0);  // drag dissipates
  EXPECT_NEAR(heat, -power, 1e-13 * std::abs(power));
  // The uniform state.
  for (auto* s : {&mix.gas, &mix.dust[0]})
    for (int d = 0; d < 3; ++d) {
      std::fill(s->v[d].begin(), s->v[d].end(), 0.0);
      std::fill(s->a[d].begin(), s->a[d].end(), 0.0);
    }
  std::fill(mix.dust[0].v[0].begin(), mix.dust[0].v[0].end(), 1.0);
  mix.accelerate(drag, nullptr);
  double worst = 0.0;
  for (std::size_t a = 0; a < mix.gas.size(); ++a)
    worst = std::max(worst, std::abs(mix.gas.a[0][a] - K / rho_g));
  for (std::size_t i = 0; i < mix.dust[0].size(); ++i)
    worst = std::max(worst, std::abs(mix.dust[0].a[0][i] + K / rho_d));
  std::printf("explicit uniform rates: max |a - K dv/rho| = %.2e (of %.2g)\n", worst, K / rho_d);
  EXPECT_LT(worst, 6e-3 * K / rho_d);  // the lattice sum of the double-hump kernel: 0.4 %
}

TEST(DragImplicit, StiffRandomStatesStayBoundedAndConserveMomentumAndEnergy) {
  // tau/t_s = 1e4 on random velocities: momentum to round-off, kinetic energy lost = heat
  // gained, no velocity grows beyond the initial range (no overshoot), and the relative
  // velocity left is far below the initial one (the terminal state). Three phases.
  const double rho_g = 1.0;
  Mixture<3> mix(8, rho_g, {0.3, 1.0, 3.0}, true);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double vmax = 0.0;
  for (auto* s : {&mix.gas, &mix.dust[0], &mix.dust[1], &mix.dust[2]})
    for (int d = 0; d < 3; ++d)
      for (auto& v : s->v[d]) vmax = std::max(vmax, std::abs(v = gauss(rng)));
  Field& u = mix.gas.add_field(kThermalEnergy, 1);
  const auto P0 = mix.momentum();
  const double E0 = mix.kinetic();
  DragPass<3, CubicSpline> drag(constant_k({1e6, 1e6, 1e6}), 0.9, 1.0);
  const double ts = 1.0 / (1e6 * (1 / rho_g + 1 / 0.3));
  mix.relax(drag, &u, 1e4 * ts);
  const auto P = mix.momentum();
  double heat = 0.0, vmax_after = 0.0;
  for (std::size_t a = 0; a < mix.gas.size(); ++a) heat += mix.gas.m[a] * u.value[a];
  for (auto* s : {&mix.gas, &mix.dust[0], &mix.dust[1], &mix.dust[2]})
    for (int d = 0; d < 3; ++d)
      for (double v : s->v[d]) vmax_after = std::max(vmax_after, std::abs(v));
  const double E = mix.kinetic();
  std::printf("stiff relax: kinetic %.4g -> %.4g, heat %.4g, |v|max %.3g -> %.3g\n", E0, E, heat,
              vmax, vmax_after);
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(P[d] - P0[d]), 1e-13 * E0) << "axis " << d;
  EXPECT_LT(E, E0);
  EXPECT_NEAR(E + heat, E0, 1e-12 * E0);
  EXPECT_LE(vmax_after, vmax);
}

TEST(DragReconstruction, LinearVelocityFieldIsNotDampedWhenReconstructed) {
  // v = S x in both phases: the raw pair differences are S |r| along each pair, so the raw drag
  // dissipates kinetic energy at sum m k (S r)^2 although the phases move together (the
  // over-damping of physics.md §2); reconstructed to the pair midpoint (eq. 46) with the exact
  // slopes the difference is zero, for the unlimited and the MC slope alike. The net force
  // vanishes by symmetry either way. 1D, measured away from the jump of v at x = 0 = 1.
  const double S = 0.3, K = 10.0;
  Mixture<1> mix(64, 1.0, {1.0}, true);
  for (auto* s : {&mix.gas, &mix.dust[0]})
    for (std::size_t a = 0; a < s->size(); ++a) s->v[0][a] = S * (s->x[0][a] - 0.5);
  Field& u = mix.gas.add_field(kThermalEnergy, 1);
  std::vector<double> grad(std::max(mix.gas.size(), mix.dust[0].size()), S);
  for (auto mode : {Reconstruction::kOff, Reconstruction::kLinear, Reconstruction::kMc}) {
    std::fill(u.rate.begin(), u.rate.end(), 0.0);
    DragPass<1, CubicSpline> drag(constant_k({K}, mode, DragIntegration::kExplicit), 0.9, 1.0);
    mix.accelerate(drag, &u, grad.data());
    double worst = 0.0;
    for (std::size_t a = 0; a < mix.gas.size(); ++a)
      if (std::abs(mix.gas.x[0][a] - 0.5) < 0.3) worst = std::max(worst, std::abs(u.rate[a]));
    const double h = 1.2 / 64, raw = K * S * S * h * h;  // the scale of sum m k (S r)^2
    std::printf("reconstruction %d: max drag heating in the interior %.2e (raw scale %.2e)\n",
                int(mode), worst, raw);
    if (mode == Reconstruction::kOff) {
      EXPECT_GT(worst, 0.1 * raw);
    } else {
      EXPECT_LT(worst, 1e-12 * raw);
    }
  }
}

TEST(DragImplicit, ThreePhasesRelaxAtSecondOrderTowardsTheExactSolution) {
  // DUSTYBOX with K = 0.1, 1, 10 (the case) against the exact exp(M t) of the N-species
  // system (physics.md §6; Benitez-Llambay et al. 2019). The lattice sum of D differs from 1 by
  // 0.4 % with this kernel, so the truth for the time integration is exp(M' t) with M' the
  // semi-discrete rates the explicit pass measures on this lattice (a column per unit velocity);
  // M' itself is checked against M.
  const std::vector<double> rho_d{1.0, 1.0, 1.0}, K{0.1, 1.0, 10.0};
  const Eigen::Index n_v = 4;
  DragPass<1, CubicSpline> drag(constant_k(K), 0.9, 1.0);
  auto set_velocities = [](Mixture<1>& mix, const Eigen::VectorXd& v) {
    std::fill(mix.gas.v[0].begin(), mix.gas.v[0].end(), v[0]);
    for (std::size_t j = 0; j < mix.dust.size(); ++j)
      std::fill(mix.dust[j].v[0].begin(), mix.dust[j].v[0].end(), v[Eigen::Index(j + 1)]);
  };
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n_v, n_v), M_lattice(n_v, n_v);
  for (int j = 0; j < 3; ++j) {
    M(0, 0) -= K[j] / 1.0;
    M(0, j + 1) += K[j] / 1.0;
    M(j + 1, j + 1) -= K[j] / rho_d[j];
    M(j + 1, 0) += K[j] / rho_d[j];
  }
  {
    Mixture<1> mix(64, 1.0, rho_d, true);
    for (Eigen::Index c = 0; c < n_v; ++c) {
      set_velocities(mix, Eigen::VectorXd::Unit(n_v, c));
      std::fill(mix.gas.a[0].begin(), mix.gas.a[0].end(), 0.0);
      for (auto& d : mix.dust) std::fill(d.a[0].begin(), d.a[0].end(), 0.0);
      mix.accelerate(drag, nullptr);
      M_lattice(0, c) = mix.gas.a[0][0];
      for (std::size_t j = 0; j < 3; ++j) M_lattice(Eigen::Index(j + 1), c) = mix.dust[j].a[0][0];
    }
  }
  const double rates_off = (M_lattice - M).cwiseAbs().maxCoeff() / M.cwiseAbs().maxCoeff();
  Eigen::VectorXd v0(n_v);
  v0 << 0.0, 1.0, 0.5, -1.0;
  const double t = 0.5;
  const Eigen::VectorXd exact = (M_lattice * t).exp() * v0;
  auto error_at = [&](double dt, bool mirrored) {
    Mixture<1> mix(64, 1.0, rho_d, true);
    set_velocities(mix, v0);
    // Each step as the solver takes it: two half-steps, the second with the phases in reverse
    // (no other forces here, so `kicked` changes only the order) - or, to show what that buys,
    // both in the same order.
    for (int s = 0; s < int(std::lround(t / dt)); ++s) {
      mix.relax(drag, nullptr, 0.5 * dt);
      mix.relax(drag, nullptr, 0.5 * dt, nullptr, mirrored);
    }
    double worst = std::abs(mix.gas.v[0][0] - exact[0]);
    for (std::size_t j = 0; j < 3; ++j)
      worst = std::max(worst, std::abs(mix.dust[j].v[0][0] - exact[Eigen::Index(j + 1)]));
    return worst;
  };
  const double e_coarse = error_at(0.02, true), e_fine = error_at(0.01, true);
  const double e_same_order = error_at(0.01, false);
  std::printf(
      "three phases at t = %.2g: lattice rates off by %.2g; |v - exp(M't)| %.2e (dt 0.02), "
      "%.2e (dt 0.01), order %.2f; same order both halves %.2e\n",
      t, rates_off, e_coarse, e_fine, std::log2(e_coarse / e_fine), e_same_order);
  EXPECT_LT(rates_off, 1e-2);
  EXPECT_GT(std::log2(e_coarse / e_fine), 1.8);
  EXPECT_LT(e_fine, 2e-4);
  EXPECT_GT(e_same_order, 10.0 * e_fine);
}

TEST(DragCore, PairLoopsInTheCrossListCoreGiveTheWholeListsResult) {
  // The cross lists' core holds every pair within the support while it covers both sets, so
  // visiting only it (as the solver does) must change nothing but the order of additions of
  // zeros: explicit rates with drag heating, and the implicit update with heating and MC
  // reconstruction, two phases, random velocities and slopes.
  const std::vector<double> rho_d{0.3, 2.0};
  std::mt19937_64 rng(12);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> grad(9 * 8 * 8 * 8);
  for (double& g : grad) g = gauss(rng);
  for (auto integration : {DragIntegration::kExplicit, DragIntegration::kImplicit}) {
    std::array<std::vector<double>, 2> result;
    std::size_t core_entries = 0, entries = 0;
    for (bool core : {false, true}) {
      Mixture<3> mix(8, 1.0, rho_d, true);
      mix.use_core(core);
      ASSERT_EQ(mix.gd[0].core_only, core);
      core_entries = mix.gd[0].core_end.back() - mix.gd[0].offsets[mix.gas.size() - 1];
      entries = mix.gd[0].offsets.back() - mix.gd[0].offsets[mix.gas.size() - 1];
      std::mt19937_64 vrng(5);
      for (auto* s : {&mix.gas, &mix.dust[0], &mix.dust[1]})
        for (int d = 0; d < 3; ++d)
          for (auto& v : s->v[d]) v = gauss(vrng);
      Field& u = mix.gas.add_field(kThermalEnergy, 1);
      for (auto* s : {&mix.gas, &mix.dust[0], &mix.dust[1]})
        for (int d = 0; d < 3; ++d) std::fill(s->a[d].begin(), s->a[d].end(), 0.0);
      DragPass<3, CubicSpline> drag(constant_k({10.0, 100.0}, Reconstruction::kMc, integration),
                                    0.9, 1.0);
      if (integration == DragIntegration::kExplicit)
        mix.accelerate(drag, &u, grad.data());
      else
        mix.relax(drag, &u, 0.01, grad.data());
      for (auto* s : {&mix.gas, &mix.dust[0], &mix.dust[1]})
        for (int d = 0; d < 3; ++d)
          for (std::size_t a = 0; a < s->size(); ++a)
            result[core].push_back(integration == DragIntegration::kExplicit ? s->a[d][a]
                                                                             : s->v[d][a]);
      for (std::size_t a = 0; a < mix.gas.size(); ++a)
        result[core].push_back(integration == DragIntegration::kExplicit ? u.rate[a] : u.value[a]);
    }
    EXPECT_LT(core_entries, entries);  // the last gas particle's entries: the skin is skipped
    double worst = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < result[0].size(); ++i) {
      worst = std::max(worst, std::abs(result[1][i] - result[0][i]));
      scale = std::max(scale, std::abs(result[0][i]));
    }
    std::printf("%s: core against whole list, max difference %.2e of %.2e\n",
                integration == DragIntegration::kExplicit ? "explicit" : "implicit", worst, scale);
    EXPECT_LT(worst, 1e-13 * scale);
    EXPECT_GT(scale, 0.0);
  }
}
