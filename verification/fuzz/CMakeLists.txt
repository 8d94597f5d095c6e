# Fuzzing of parameter parsing and snapshot reading.
#
# In the main build (add_subdirectory from verification/): each target with a plain main that
# replays the seed corpus and the regression cases (CTest fuzz_replay_*, label unit; under the
# sanitizers in the debug preset), and the libFuzzer runs (run.sh) as CTest tests: fuzz_short
# (label unit, a few seconds per target, release build only) and fuzz_long (label long).
#
# Standalone (run.sh configures this folder with clang): the libFuzzer executables, built from
# the readers' and parameters' sources with -fsanitize=fuzzer,address,undefined.
cmake_minimum_required(VERSION 3.25)
set(fuzz_targets phantom csv params snapshot cache)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(multigrain_fuzz LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with CXX=clang++")
  endif()
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  endif()
  find_package(HDF5 REQUIRED COMPONENTS C)
  find_package(fmt REQUIRED)
  set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  find_package(nlohmann_json REQUIRED)
  add_library(fuzz_code STATIC ${root}/readers/src/phantom.cpp ${root}/readers/src/readers.cpp
    ${root}/readers/src/hdf5_support.cpp ${root}/common/src/params.cpp
    ${root}/studies/src/cache_entry.cpp)
  target_include_directories(fuzz_code PUBLIC ${root}/readers/include ${root}/solver/include
    ${root}/common/include ${root}/studies/include)
  set(sanitizers -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g -O1)
  target_compile_options(fuzz_code PUBLIC ${sanitizers} -Wall -Wextra -Werror)
  target_link_libraries(fuzz_code PUBLIC fmt::fmt HDF5::HDF5 nlohmann_json::nlohmann_json)
  foreach(t IN LISTS fuzz_targets)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE fuzz_code)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
  return()
endif()

set(code_of_phantom multigrain::readers)
set(code_of_csv multigrain::readers)
set(code_of_params multigrain::common)
set(code_of_snapshot multigrain::readers)
set(code_of_cache multigrain::studies)
foreach(t IN LISTS fuzz_targets)
  add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE ${code_of_${t}} multigrain_flags)
  add_test(NAME fuzz_replay_${t}
    COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
      ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS "unit")
endforeach()
# libhdf5's own overreads and leaks on corrupted files (in the child process our readers ask
# first) are libhdf5's: the suppressions run.sh uses, for the sanitizer build's replay.
set_tests_properties(fuzz_replay_snapshot PROPERTIES ENVIRONMENT
  "ASAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/asan.supp:allocator_may_return_null=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE multigrain_flags)
if(NOT MULTIGRAIN_SANITIZE)
  add_test(NAME fuzz_short COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh 12)
  set_tests_properties(fuzz_short PROPERTIES LABELS "unit" TIMEOUT 1200)
  add_test(NAME fuzz_long COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh 600)
  set_tests_properties(fuzz_long PROPERTIES LABELS "long" TIMEOUT 3600)
endif()
