// Solver passes on lattices: neighbour build, density (h-rho iteration), force, and a whole gas
// step, in 3D (cubic lattice, cubic kernel, hfact 1.2: ~58 neighbours within 2h) and 1D, with 1
// and 2 OpenMP threads. Counters: ns per particle-neighbour pair (pairs within the kernel
// support, and pairs in the list including its skin) and particles per second.
// Arguments: particles per side, threads (and dust species for the one-fluid step). Every pass
// also reports x_calibration: its ns per pair over the calibration loop's (calibration.hpp),
// measured once in the same process, so that a cost means something on another machine.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <tuple>

#include "calibration.hpp"
#include "multigrain/solver/lattice.hpp"
#include "multigrain/solver/solver.hpp"
#include "solver_setup.hpp"

namespace {

using namespace multigrain::solver;
using multigrain::bench::make_solver;
using multigrain::bench::support_pairs;

/// ns_per_pair of `pairs` pairs per iteration, and the same as a multiple of the calibration
/// loop's ns per pair (x_calibration).
void pair_counters(benchmark::State& state, double pairs) {
  const auto kPerPair = benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert;
  state.counters["ns_per_pair"] = benchmark::Counter(pairs * 1e-9, kPerPair);
  state.counters["x_calibration"] =
      benchmark::Counter(pairs * 1e-9 * multigrain::bench::calibration_ns_per_pair(), kPerPair);
}

/// The calibration loop itself (ns_per_pair; x_calibration is 1 by construction, up to noise).
void BM_Calibration(benchmark::State& state) {
  multigrain::bench::CalibrationLoop loop;
  for (auto _ : state) {
    loop.sum();
    benchmark::DoNotOptimize(loop.density_of(0));
  }
  pair_counters(state, double(loop.pairs()));
  state.counters["rho0"] = loop.density_of(0);
}

template <int Dim>
void report(benchmark::State& state, const Solver<Dim, CubicSpline>& sph, double pairs_per_iter) {
  const double n = double(sph.particles().size());
  state.counters["particles"] = n;
  state.counters["neighbours_per_particle"] = pairs_per_iter / n;
  pair_counters(state, pairs_per_iter);
  state.counters["ns_per_listed_pair"] = benchmark::Counter(
      double(sph.neighbours().pairs()) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  // Whether the pair loops ran on the list's core alone (the Verlet margin sufficed).
  state.counters["core_only"] = sph.core_only();
}

template <int Dim>
void BM_Neighbours(benchmark::State& state) {
  auto sph = make_solver<Dim>(int(state.range(0)), int(state.range(1)));
  const double pairs = support_pairs(sph);
  for (auto _ : state) sph.build_neighbours_pass();
  report(state, sph, pairs);
}

template <int Dim>
void BM_Density(benchmark::State& state) {
  auto sph = make_solver<Dim>(int(state.range(0)), int(state.range(1)));
  const double pairs = support_pairs(sph);
  for (auto _ : state) sph.density_pass();  // converged h: one sum per particle per call
  report(state, sph, pairs);
  state.counters["sums_per_particle"] = double(sph.density_sums()) / double(sph.particles().size());
}

template <int Dim>
void BM_Force(benchmark::State& state) {
  auto sph = make_solver<Dim>(int(state.range(0)), int(state.range(1)));
  const double pairs = support_pairs(sph);
  for (auto _ : state) sph.force_pass();
  report(state, sph, pairs);
}

/// Each pass's share of a step, from the solver's own pass timer (cleared before the timed
/// loop): pass_us.<pass> in µs per particle-step, particles counted as in us_per_particle_step
/// (nested scopes, such as drag.relax within drag, are reported as well as their parent).
void pass_counters(benchmark::State& state, const PassTimer& timer, double particles) {
  for (const auto& [name, seconds] : timer.seconds)
    state.counters["pass_us." + name] =
        benchmark::Counter(seconds * 1e6 / particles, benchmark::Counter::kAvgIterations);
}

/// Whole steps of a prepared solver, with the per-step counters.
template <int Dim>
void time_steps(benchmark::State& state, Solver<Dim, CubicSpline>& sph) {
  const double pairs = support_pairs(sph);
  const double dt = 0.5 * sph.timestep();
  sph.timer().seconds.clear();
  for (auto _ : state) sph.step(dt);
  report(state, sph, pairs);
  pass_counters(state, sph.timer(), double(sph.particles().size()));
  // Kernel sums per particle in the last step's density pass (1 at best).
  state.counters["sums_per_particle"] = double(sph.density_sums()) / double(sph.particles().size());
  state.counters["us_per_particle_step"] = benchmark::Counter(
      double(sph.particles().size()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// A whole step; with kGradients the scene also asks for velocity gradients, so the difference
/// is what that pass costs, and what a scene that does not ask for it never pays.
template <int Dim, bool kGradients = false>
void BM_GasStep(benchmark::State& state) {
  auto sph = make_solver<Dim>(int(state.range(0)), int(state.range(1)), kGradients);
  time_steps(state, sph);
}

/// A whole one-fluid step (gas step plus the dust pass and theta integration) with
/// state.range(2) dust species: the cost per species, against BM_GasStep.
template <int Dim>
void BM_OneFluidStep(benchmark::State& state) {
  auto sph = make_solver<Dim>(int(state.range(0)), int(state.range(1)), false,
                              std::size_t(state.range(2)));
  time_steps(state, sph);
}

/// A whole two-fluid step: gas and one dust phase on interleaved 3D lattices (per_side^3 each,
/// K = 1000, smooth velocities), with the drag reconstructed by MC (state.range(2) = 1) or not
/// (0), stiff-safe (state.range(3) = 1) or explicit drag. ns_per_pair counts gas-dust pairs of
/// the cross list; particles_per_s counts gas and dust.
void BM_TwoFluidStep(benchmark::State& state) {
  auto sph = multigrain::bench::make_two_fluid_solver(int(state.range(0)), int(state.range(1)),
                                                      state.range(2) != 0, state.range(3) != 0);
  const double dt = 0.5 * sph.timestep();
  // As run() steps between outputs: implicit drag relaxes once per step (Solver::step).
  sph.timer().seconds.clear();
  for (auto _ : state) sph.step(dt, false);
  const double n = double(sph.particles().size() + sph.dust_phase(0).size());
  pass_counters(state, sph.timer(), n);
  sph.synchronise();
  state.counters["particles"] = n;
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["us_per_particle_step"] = benchmark::Counter(
      n * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["cross_builds"] = double(sph.cross_builds());
}

/// The drag pass alone between a gas lattice and one dust lattice offset by half a spacing
/// (per_side^Dim each, K = 1000, smooth velocities, densities from the h-rho iteration): the pair
/// preparation (k, r_hat, the reconstruction offset and, implicit, the relaxation rates) plus the
/// explicit rates (state.range(3) = 0) or one stiff-safe relaxation (1), with MC reconstruction
/// (state.range(2) = 1) or none. ns_per_pair counts gas-dust pairs within the support of max(h).
template <int Dim>
void BM_DragPass(benchmark::State& state) {
  const int per_side = int(state.range(0)), threads = int(state.range(1));
  const bool reconstruct = state.range(2) != 0, implicit = state.range(3) != 0;
  const double dx = 1.0 / per_side;
  Box<Dim> box;
  for (int d = 0; d < Dim; ++d) {
    box.lo[d] = 0;
    box.hi[d] = 1;
    box.periodic[d] = true;
  }
  omp_set_num_threads(threads);
  PassTimer timer;
  auto lattice_set = [&](double shift) {
    const auto lat = make_lattice(Dim, LatticeKind::kCubic, {per_side, per_side, per_side}, dx,
                                  {shift, shift, shift});
    ParticleSet<Dim> p;
    p.resize(lat.x[0].size());
    for (int d = 0; d < Dim; ++d) {
      p.x[d] = lat.x[d];
      for (auto& x : p.x[d]) x = box.wrap(d, x);
      for (std::size_t i = 0; i < p.size(); ++i)
        p.v[d][i] = 0.01 * std::sin(2 * M_PI * p.x[(d + 1) % Dim][i] + (shift > 0 ? 0.1 : 0.0));
    }
    std::fill(p.m.begin(), p.m.end(), std::pow(dx, Dim));
    std::fill(p.h.begin(), p.h.end(), 1.2 * dx);
    return p;
  };
  ParticleSet<Dim> gas = lattice_set(0.0), dust = lattice_set(0.5 * dx);
  NeighbourPass<Dim> gas_nb(2.0, 0.1, 0.01), dust_nb(2.0, 0.1, 0.01);
  DensityPass<Dim, CubicSpline> density(1.2, 1e-4, 50);
  GradientPass<Dim, CubicSpline> gas_grad, dust_grad;
  for (auto [set, nb, grad] : {std::tuple{&gas, &gas_nb, &gas_grad}, {&dust, &dust_nb, &dust_grad}}) {
    nb->build(*set, box, timer);
    density.run(*set, box, *nb, timer);
    grad->run(*set, box, *nb, timer);
  }
  CrossList gd;
  build_cross_neighbours(gas, dust, box, 2.0, 0.1, gd, 0.01);  // skins as the solver's
  CrossList dg = transpose(gd, dust.size());
  decide_core(gd, dg, gas.h, dust.h);  // as the solver after a build: the core covers
  TwoFluid model;
  model.drag = ConstK{{1000.0}};
  model.reconstruct = reconstruct ? Reconstruction::kMc : Reconstruction::kOff;
  model.integration = implicit ? DragIntegration::kImplicit : DragIntegration::kExplicit;
  DragPass<Dim, CubicSpline> drag(model, 0.9, 1.0);
  const std::vector<double> cs(gas.size(), 1.0);
  const typename DragPass<Dim, CubicSpline>::Gas g{&gas, nullptr,
                                                   reconstruct ? gas_grad.of(0) : nullptr,
                                                   cs.data()};
  const std::vector<typename DragPass<Dim, CubicSpline>::Phase> phases{
      {&dust, &gd, &dg, reconstruct ? dust_grad.of(0) : nullptr}};
  const auto period = image_periods(box);
  double pairs = 0;
  for (std::size_t a = 0; a < gas.size(); ++a)
    for (auto e = gd.offsets[a]; e < gd.offsets[a + 1]; ++e) {
      double r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const double s = gas.x[d][a] - dust.x[d][gd.indices[e]] -
                         NeighbourList::image(gd.images[e], d) * period[d];
        r2 += s * s;
      }
      const double R = 2.0 * std::max(gas.h[a], dust.h[gd.indices[e]]);
      pairs += r2 < R * R;
    }
  for (auto _ : state) {
    if (implicit) {
      drag.prepare(g, phases, box, timer);
      drag.relax(g, phases, box, 1e-4, false, timer);
    } else {
      drag.accelerate(g, phases, box, timer);
    }
  }
  const double n = double(gas.size() + dust.size());
  state.counters["pairs_per_gas_particle"] = pairs / double(gas.size());
  pair_counters(state, pairs);
  state.counters["particles_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
}

void sizes_3d(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int side : {10, 22, 47, 100}) b->Args({side, threads});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
void sizes_1d(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int n : {10, 100000}) b->Args({n, threads});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Calibration)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Neighbours, 3)->Apply(sizes_3d);
BENCHMARK_TEMPLATE(BM_Density, 3)->Apply(sizes_3d);
BENCHMARK_TEMPLATE(BM_Force, 3)->Apply(sizes_3d);
BENCHMARK_TEMPLATE(BM_GasStep, 3)->Apply(sizes_3d);
BENCHMARK_TEMPLATE(BM_GasStep, 3, true)
    ->Name("BM_GasStepWithGradients<3>")
    ->Args({10, 1})
    ->Args({47, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_OneFluidStep, 3)
    ->ArgsProduct({{10, 47}, {1, 2}, {1, 2, 5, 10, 20}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TwoFluidStep)
    ->ArgsProduct({{10, 32}, {1, 2}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_DragPass, 3)
    ->ArgsProduct({{10, 32}, {1, 2}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_DragPass, 1)
    ->ArgsProduct({{100000}, {1, 2}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_TEMPLATE(BM_Neighbours, 1)->Apply(sizes_1d);
BENCHMARK_TEMPLATE(BM_Density, 1)->Apply(sizes_1d);
BENCHMARK_TEMPLATE(BM_Force, 1)->Apply(sizes_1d);
BENCHMARK_TEMPLATE(BM_GasStep, 1)->Apply(sizes_1d);

}  // namespace

BENCHMARK_MAIN();
