// Benchmarks of the analytic library: DUSTYWAVE evaluation at many points (matrix work once per
// time) and the reference solutions that are expensive to compute.
#include <benchmark/benchmark.h>

#include <vector>

#include "multigrain/analytic/dustyshock_drag.hpp"
#include "multigrain/analytic/dustywave.hpp"
#include "multigrain/analytic/settling.hpp"

namespace {

using multigrain::analytic::DustyWave;
using multigrain::analytic::DustyWaveSetup;

/// Arguments: points, species (K = 1000 and rho_d = 1 split equally between them).
struct DustyWaveCase {
  DustyWaveSetup setup;
  std::vector<double> x;
  explicit DustyWaveCase(const benchmark::State& state)
      : x(static_cast<std::size_t>(state.range(0))) {
    const double species = double(state.range(1));
    setup.rho_d.assign(static_cast<std::size_t>(state.range(1)), 1.0 / species);
    setup.K.assign(setup.rho_d.size(), 1000.0 / species);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = double(i) / double(x.size());
  }
};

void BM_DustyWaveEvaluate(benchmark::State& state) {
  const DustyWaveCase c(state);
  const auto& setup = c.setup;
  const auto& x = c.x;
  const std::size_t points = x.size();
  for (auto _ : state) {
    DustyWave wave(setup);  // includes building the matrix and exp(At)
    auto table = wave.evaluate(1.0, x);
    benchmark::DoNotOptimize(table.columns.back().data());
  }
  state.counters["points_per_s"] =
      benchmark::Counter(double(points), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DustyWaveEvaluate)
    ->Args({1000000, 1})
    ->Args({1000000, 10})
    ->Unit(benchmark::kMillisecond);

// The same with the output table reused across times (a study evaluating at every output time):
// a new solution (matrix exponential) per iteration, no new memory.
void BM_DustyWaveEvaluateInto(benchmark::State& state) {
  const DustyWaveCase c(state);
  const auto& setup = c.setup;
  const auto& x = c.x;
  const std::size_t points = x.size();
  multigrain::Table table;
  DustyWave(setup).evaluate_into(0.0, x, table);  // allocate once, outside the timing
  double t = 1.0;
  for (auto _ : state) {
    DustyWave wave(setup);
    wave.evaluate_into(t, x, table);
    t += 0.01;
    benchmark::DoNotOptimize(table.columns.back().data());
  }
  state.counters["points_per_s"] =
      benchmark::Counter(double(points), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DustyWaveEvaluateInto)
    ->Args({1000000, 1})
    ->Args({1000000, 10})
    ->Unit(benchmark::kMillisecond);

// Dust settling (Hutchison, Price & Laibe 2018 §4.2): the 10-species TVA PDE with backreaction on
// its defaults (nz = 400) to 15 orbits, and the single-grain front ODE for every species.
void BM_SettlingPde(benchmark::State& state) {
  std::size_t steps = 0, species = 0;
  for (auto _ : state) {
    multigrain::analytic::SettlingColumnSetup setup;
    setup.nz = static_cast<std::size_t>(state.range(0));
    multigrain::analytic::SettlingColumn column(setup);
    column.advance(15 * column.setup().disc.orbit_time());
    steps = column.steps();
    species = column.species();
    benchmark::DoNotOptimize(column.dust_mass(9));
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["cell_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps * species) * static_cast<double>(state.range(0)),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SettlingPde)->Arg(400)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SettlingFront(benchmark::State& state) {
  const multigrain::analytic::SettlingFront front{multigrain::analytic::SettlingDisc{}};
  const double t = 15 * front.disc().orbit_time();
  for (auto _ : state)
    for (std::size_t j = 0; j < front.disc().species(); ++j)
      benchmark::DoNotOptimize(front.front_height(j, t));
  state.counters["fronts_per_s"] = benchmark::Counter(
      static_cast<double>(front.disc().species()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SettlingFront)->Unit(benchmark::kMillisecond);

// The finite-drag dusty shock (physics.md §6) at 400 points across ten relaxation lengths, one
// and ten species: the run time the drag-shock test used to assert (a timing belongs here).
void BM_DustyShockDragEvaluate(benchmark::State& state) {
  const auto species = static_cast<std::size_t>(state.range(0));
  multigrain::analytic::DustyShockDragSetup setup;
  setup.rho_d.assign(species, 1.0 / double(species));
  setup.K.clear();
  for (std::size_t j = 0; j < species; ++j) setup.K.push_back(1.0 + double(j));
  std::vector<double> x(400);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 10.0 * double(i) / double(x.size());
  for (auto _ : state) {
    const multigrain::analytic::DustyShockDrag shock(setup);
    benchmark::DoNotOptimize(shock.evaluate(0.0, x));
  }
  state.counters["points_per_s"] =
      benchmark::Counter(double(x.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DustyShockDragEvaluate)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
