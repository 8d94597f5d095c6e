add_executable(readers_test_readers test_readers.cpp)
target_link_libraries(readers_test_readers PRIVATE multigrain::readers multigrain::scenes
  GTest::gtest_main multigrain_flags)
target_compile_definitions(readers_test_readers PRIVATE
  MULTIGRAIN_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/verification/fixtures")
if(MULTIGRAIN_FP_TRAPS)
  target_sources(readers_test_readers PRIVATE ${PROJECT_SOURCE_DIR}/verification/fp_traps.cpp)
endif()
gtest_discover_tests(readers_test_readers PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 120)

# What a Phantom dump means as our parameters, on dumps built in memory (readers alone).
add_executable(readers_test_phantom_mapping test_phantom_mapping.cpp)
target_link_libraries(readers_test_phantom_mapping PRIVATE multigrain::readers GTest::gtest_main
  multigrain_flags)
gtest_discover_tests(readers_test_phantom_mapping PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 120)

# `check` on synthetic Phantom dumps (phantom_writer.hpp) of the problems the fixtures lack.
add_executable(readers_test_check_phantom test_check_phantom.cpp)
target_link_libraries(readers_test_check_phantom PRIVATE multigrain::check GTest::gtest_main
  multigrain_flags)
if(MULTIGRAIN_FP_TRAPS)
  target_sources(readers_test_check_phantom PRIVATE ${PROJECT_SOURCE_DIR}/verification/fp_traps.cpp)
endif()
gtest_discover_tests(readers_test_check_phantom PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 120)
