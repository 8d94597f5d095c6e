// Benchmarks of the analytic library: DUSTYWAVE evaluation at many points (matrix work once per
// time) and the reference solutions that are expensive to compute.
#include <benchmark/benchmark.h>

#include <vector>

#include "multigrain/analytic/dustywave.hpp"

namespace {

using multigrain::analytic::DustyWave;
using multigrain::analytic::DustyWaveSetup;

void BM_DustyWaveEvaluate(benchmark::State& state) {
  const auto points = static_cast<std::size_t>(state.range(0));
  DustyWaveSetup setup;
  setup.rho_d.assign(static_cast<std::size_t>(state.range(1)), 1.0 / double(state.range(1)));
  setup.K.assign(setup.rho_d.size(), 1000.0 / double(state.range(1)));
  std::vector<double> x(points);
  for (std::size_t i = 0; i < points; ++i) x[i] = double(i) / double(points);
  for (auto _ : state) {
    DustyWave wave(setup);  // includes building the matrix and exp(At)
    auto table = wave.evaluate(1.0, x);
    benchmark::DoNotOptimize(table.columns.back().data());
  }
  state.counters["points_per_s"] =
      benchmark::Counter(double(points), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DustyWaveEvaluate)->Args({1000000, 1})->Args({1000000, 10})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
