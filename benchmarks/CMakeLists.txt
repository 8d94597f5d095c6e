# Google Benchmark programs; each is also a tiny CTest smoke test (label `bench`).
function(multigrain_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark multigrain_flags ${MULTIGRAIN_BENCH_LIBS})
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001 --benchmark_filter=${MULTIGRAIN_BENCH_SMOKE_FILTER})
  set_tests_properties(${name}_smoke PROPERTIES LABELS "bench")
endfunction()

set(MULTIGRAIN_BENCH_LIBS multigrain::analytic)
set(MULTIGRAIN_BENCH_SMOKE_FILTER ".")
multigrain_benchmark(bench_analytic bench_analytic.cpp)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/solver.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/solver.cmake)
endif()
