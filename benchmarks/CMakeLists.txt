# Google Benchmark programs; each is also a tiny CTest smoke test (label `bench`).
function(multigrain_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark multigrain_flags ${MULTIGRAIN_BENCH_LIBS})
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001 --benchmark_filter=${MULTIGRAIN_BENCH_SMOKE_FILTER})
  set_tests_properties(${name}_smoke PROPERTIES LABELS "bench")
endfunction()

if(MULTIGRAIN_BENCHMARK_PROGRAMS)
  set(MULTIGRAIN_BENCH_LIBS multigrain::analytic)
  set(MULTIGRAIN_BENCH_SMOKE_FILTER ".")
  multigrain_benchmark(bench_analytic bench_analytic.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/solver.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/solver.cmake)
  endif()
endif()

# Phantom's log times (phantom_times.py, which the phantom_*.sh scripts use) against recorded and
# constructed log lines in every format Phantom prints (s, min, h); and the negative controls:
# the scripts' old parsers (the fourth field of "Total wall time", the step row's third with its
# s stripped) must misread those lines.
find_program(MULTIGRAIN_PYTHON3 python3)
if(MULTIGRAIN_PYTHON3)
  set(phantom_times_test ${CMAKE_CURRENT_SOURCE_DIR}/test_phantom_times.py)
  add_test(NAME phantom_times_parser COMMAND ${MULTIGRAIN_PYTHON3} ${phantom_times_test})
  add_test(NAME phantom_times_catches_old_total_parser
    COMMAND ${MULTIGRAIN_PYTHON3} ${phantom_times_test} --expect-wrong --only total
            --command "awk '{print $4}'")
  add_test(NAME phantom_times_catches_old_timer_parser
    COMMAND ${MULTIGRAIN_PYTHON3} ${phantom_times_test} --expect-wrong --only timer
            --command "awk '{print $3}' | tr -d s")
  set_tests_properties(phantom_times_parser phantom_times_catches_old_total_parser
    phantom_times_catches_old_timer_parser PROPERTIES LABELS "unit")
endif()
