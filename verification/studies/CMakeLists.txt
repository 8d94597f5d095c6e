# The studies' tests (the library is studies/).
# Each quick study is a test (label verification); the harness's own tests are unit tests; the
# full set runs under label long.
foreach(t test_studies test_harness test_judge test_lattice_offset)
  add_executable(studies_${t} ${t}.cpp)
  target_link_libraries(studies_${t} PRIVATE multigrain::studies GTest::gtest_main multigrain_flags)
  if(MULTIGRAIN_FP_TRAPS)
    target_sources(studies_${t} PRIVATE ${PROJECT_SOURCE_DIR}/verification/fp_traps.cpp)
  endif()
endforeach()
# The harness test reads the cost model's internal header (studies/src/).
target_include_directories(studies_test_harness PRIVATE ${PROJECT_SOURCE_DIR}/studies)
gtest_discover_tests(studies_test_studies PROPERTIES LABELS "verification" DISCOVERY_TIMEOUT 120)
foreach(t test_harness test_judge test_lattice_offset)
  gtest_discover_tests(studies_${t} PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 120)
endforeach()
add_test(NAME verify_full COMMAND multigrain verify --set full)
set_tests_properties(verify_full PROPERTIES LABELS "long")
find_program(MULTIGRAIN_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME report_renderer COMMAND ${MULTIGRAIN_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/reports/test_render.py)
set_tests_properties(report_renderer PROPERTIES LABELS "unit")
# The report in headless Chromium (scripts/setup.sh installs it): figures decoded, no errors.
find_program(MULTIGRAIN_CHROMIUM NAMES chromium chromium-browser)
if(MULTIGRAIN_CHROMIUM)
  add_test(NAME report_browser COMMAND ${MULTIGRAIN_SYSTEM_PYTHON}
    ${PROJECT_SOURCE_DIR}/reports/browser_test.py ${MULTIGRAIN_CHROMIUM})
  set_tests_properties(report_browser PROPERTIES LABELS "unit" TIMEOUT 300)
else()
  message(WARNING "chromium not found: the report's browser test is not built (scripts/setup.sh installs it)")
endif()
