# Solver pass benchmarks (3D and 1D lattices; 1 and 2 OpenMP threads).
set(MULTIGRAIN_BENCH_LIBS multigrain::solver)
set(MULTIGRAIN_BENCH_SMOKE_FILTER "/10/1")
multigrain_benchmark(bench_solver bench_solver.cpp)
