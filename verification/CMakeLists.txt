# Tests: `unit` (components against exact truths), `verification` (solutions and convergence
# against exact solutions), `long` (long studies, not in CI's default set).
# Debug test builds trap floating-point exceptions (fp_traps.cpp); the release build does not.
option(MULTIGRAIN_FP_TRAPS "Trap invalid, divide-by-zero and overflow in the tests" OFF)
function(multigrain_test name labels)
  add_executable(${name} ${ARGN})
  if(MULTIGRAIN_FP_TRAPS)
    target_sources(${name} PRIVATE ${MULTIGRAIN_VERIFICATION_DIR}/fp_traps.cpp)
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest_main multigrain_flags ${MULTIGRAIN_TEST_LIBS})
  target_include_directories(${name} PRIVATE ${MULTIGRAIN_VERIFICATION_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 120)
endfunction()

set(MULTIGRAIN_VERIFICATION_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(MULTIGRAIN_TEST_LIBS multigrain::analytic)
file(GLOB ANALYTIC_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/analytic/test_*.cpp)
foreach(src ${ANALYTIC_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "long")
    multigrain_test(analytic_${stem} long ${src})
  else()
    multigrain_test(analytic_${stem} verification ${src})
  endif()
endforeach()
target_link_libraries(analytic_test_params PRIVATE multigrain::common)

if(MULTIGRAIN_FP_TRAPS)
  multigrain_test(test_fp_traps unit test_fp_traps.cpp)
endif()

add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:multigrain>)
set_tests_properties(cli_contract PROPERTIES LABELS "unit;cli")
add_test(NAME reproduce_from_json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.sh $<TARGET_FILE:multigrain>)
set_tests_properties(reproduce_from_json PROPERTIES LABELS "verification;cli")
add_test(NAME cli_bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.sh $<TARGET_FILE:multigrain>)
set_tests_properties(cli_bad_inputs PROPERTIES LABELS "unit;cli")
add_test(NAME cli_corrupt_files COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/corrupt_files_test.py
  $<TARGET_FILE:multigrain> ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/phantom 100)
set_tests_properties(cli_corrupt_files PROPERTIES LABELS "cli")
add_test(NAME analytic_extremes COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/analytic_extremes.py $<TARGET_FILE:multigrain>)
set_tests_properties(analytic_extremes PROPERTIES LABELS "unit;cli")
if(NOT MULTIGRAIN_SANITIZE)
  add_test(NAME cli_out_of_memory COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_memory_test.sh
    $<TARGET_FILE:multigrain>)
  set_tests_properties(cli_out_of_memory PROPERTIES LABELS "cli")
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/solver/CMakeLists.txt)
  add_subdirectory(solver)
endif()
add_subdirectory(scenes)
add_subdirectory(capi)

# The studies can fail: each deliberate fault fails exactly the studies that should catch it
# (a separate build each, so label long).
foreach(fault kernel-norm dust-rate drag-rate)
  add_test(NAME fault_injection_${fault}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.sh ${fault} ${CMAKE_BINARY_DIR}/fault-${fault})
  set_tests_properties(fault_injection_${fault} PROPERTIES LABELS "long" TIMEOUT 3600)
endforeach()

add_subdirectory(readers)
add_subdirectory(studies)
add_subdirectory(fuzz)

# Value-for-value comparison of two snapshots, and the SIGTERM/SIGKILL restart test.
add_executable(snapshot_diff snapshot_diff.cpp)
target_link_libraries(snapshot_diff PRIVATE multigrain::readers multigrain_flags)
add_test(NAME restart_after_kill
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:multigrain> $<TARGET_FILE:snapshot_diff>)
set_tests_properties(restart_after_kill PROPERTIES LABELS "verification" TIMEOUT 900)

# The installed package, the consumer and Fortran examples built against it, every installed
# header alone, and the prefix moved (install_test.sh). Label install: in CI's release run.
add_test(NAME install_and_consume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_consume PROPERTIES LABELS "install" TIMEOUT 900)

# The parameter pages in docs/ are the command's own --help (scripts/make_docs.py): a spec
# changed without its page fails here.
add_test(NAME docs_up_to_date COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/make_docs.py
  $<TARGET_FILE:multigrain> --check)
set_tests_properties(docs_up_to_date PROPERTIES LABELS "cli")
