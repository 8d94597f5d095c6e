# Solver pass benchmarks (3D and 1D lattices; 1 and 2 OpenMP threads).
set(MULTIGRAIN_BENCH_LIBS multigrain::solver)
set(MULTIGRAIN_BENCH_SMOKE_FILTER "/10/1")
multigrain_benchmark(bench_solver bench_solver.cpp)
# The passes for counting under cachegrind (benchmarks/compare.py); a smoke run in CTest.
add_executable(bench_counts bench_counts.cpp)
target_link_libraries(bench_counts PRIVATE multigrain::solver multigrain_flags)
add_test(NAME bench_counts_smoke COMMAND bench_counts density 1 8)
set_tests_properties(bench_counts_smoke PROPERTIES LABELS "bench")
# The comparison command (compare.py) must flag an injected 20 % density slowdown in
# instructions and in time, and pass the unchanged build (builds twice: label long).
add_test(NAME bench_compare_flags_slowdown
  COMMAND bash ${PROJECT_SOURCE_DIR}/benchmarks/fault_test.sh ${CMAKE_BINARY_DIR}/fault-bench)
set_tests_properties(bench_compare_flags_slowdown PROPERTIES LABELS "long" TIMEOUT 3600)
