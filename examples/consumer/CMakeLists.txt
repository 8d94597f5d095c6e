# A project of a user's own, outside multigrain's tree: it finds the installed package and
# checks a snapshot against an exact solution in its own GoogleTest test.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/multigrain/is/installed
#   cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(multigrain_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(multigrain 0.1 CONFIG REQUIRED)
find_package(GTest REQUIRED)

enable_testing()
include(GoogleTest)
add_executable(consumer_test test_consumer.cpp)
target_link_libraries(consumer_test PRIVATE multigrain::testing multigrain::analytic
  GTest::gtest_main)
target_compile_definitions(consumer_test PRIVATE
  PHANTOM_DUSTYWAVE="${multigrain_DATA_DIR}/fixtures/phantom/dustywave_K1000_00001")
gtest_discover_tests(consumer_test)
