add_executable(readers_test_readers test_readers.cpp)
target_link_libraries(readers_test_readers PRIVATE multigrain::readers multigrain::scenes
  GTest::gtest_main multigrain_flags)
target_compile_definitions(readers_test_readers PRIVATE
  MULTIGRAIN_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/verification/fixtures"
  MULTIGRAIN_SHARED_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/../shared/fixtures/phantom")
if(MULTIGRAIN_FP_TRAPS)
  target_sources(readers_test_readers PRIVATE ${PROJECT_SOURCE_DIR}/verification/fp_traps.cpp)
endif()
gtest_discover_tests(readers_test_readers PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 120)
