# multigrain: verification suite and benchmark harness for SPH dust-gas algorithms.
cmake_minimum_required(VERSION 3.25)
project(multigrain VERSION 0.1.0 LANGUAGES C CXX)  # C is needed by find_package(HDF5)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MULTIGRAIN_WERROR "Treat warnings in multigrain's own code as errors" ON)
option(MULTIGRAIN_NATIVE "Tune for the build machine (-march=native)" ON)
option(MULTIGRAIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MULTIGRAIN_BENCHMARK_PROGRAMS "Build the Google Benchmark programs (timings: not in the sanitizer build)" ON)
option(MULTIGRAIN_PYTHON "Build the Python module (python/; not in the sanitizer build, whose runtime Python would not load)" ON)
if(MULTIGRAIN_PYTHON AND NOT MULTIGRAIN_SANITIZE)
  # The static libraries go into the module too, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(GSL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Compile flags for multigrain's own targets only (never for third-party code).
add_library(multigrain_flags INTERFACE)
target_compile_options(multigrain_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${MULTIGRAIN_WERROR}>:-Werror>
  # GCC 12 reports false maybe-uninitialized positives inside its own AVX-512 intrinsics when
  # inlining Eigen kernels (the warning points into avx512fintrin.h, not at our code), and false
  # -Wrestrict positives in std::string concatenation at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>)
if(MULTIGRAIN_NATIVE)
  target_compile_options(multigrain_flags INTERFACE -march=native)
endif()
# No errno from math functions (we never read it): lets sqrt inline and pair loops vectorise.
# IEEE results are unchanged (this is not -ffast-math).
target_compile_options(multigrain_flags INTERFACE -fno-math-errno)
if(MULTIGRAIN_SANITIZE)
  target_compile_options(multigrain_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(multigrain_flags INTERFACE -fsanitize=address,undefined)
endif()

# A deliberate fault for the studies' own test (verification/fault_injection.sh); never set
# otherwise. See solver/include/multigrain/solver/fault_injection.hpp.
set(MULTIGRAIN_FAULT "" CACHE STRING "Inject a fault: kernel-norm, dust-rate, drag-rate or density-slow (tests only)")
if(MULTIGRAIN_FAULT)
  if(NOT MULTIGRAIN_FAULT MATCHES "^(kernel-norm|dust-rate|drag-rate|density-slow)$")
    message(FATAL_ERROR "MULTIGRAIN_FAULT must be kernel-norm, dust-rate, drag-rate or density-slow, not '${MULTIGRAIN_FAULT}'")
  endif()
  string(TOUPPER "${MULTIGRAIN_FAULT}" fault)
  string(REPLACE "-" "_" fault "${fault}")
  target_compile_definitions(multigrain_flags INTERFACE MULTIGRAIN_FAULT_${fault})
  message(WARNING "multigrain is built with a deliberate fault: ${MULTIGRAIN_FAULT}")
endif()

# Mutants for the mutation tests (common/mutants.hpp, verification/mutation_test.sh): a build
# whose faults are switched at run time by MULTIGRAIN_MUTANT. Never for results.
option(MULTIGRAIN_MUTANTS "Build the runtime-switchable mutants (mutation tests only)" OFF)
if(MULTIGRAIN_MUTANTS)
  target_compile_definitions(multigrain_flags INTERFACE MULTIGRAIN_MUTANTS)
endif()

enable_testing()
include(GoogleTest)

add_subdirectory(common)
add_subdirectory(analytic)
add_subdirectory(solver)
add_subdirectory(scenes)
add_subdirectory(readers)
add_subdirectory(studies)
add_subdirectory(check)
add_subdirectory(testing)
add_subdirectory(capi)
add_subdirectory(cli)
if(MULTIGRAIN_PYTHON AND NOT MULTIGRAIN_SANITIZE)
  add_subdirectory(python)
endif()
add_subdirectory(verification)
add_subdirectory(benchmarks)

# The installed, relocatable package: `cmake --install build --prefix P` puts the headers, the
# static libraries, the command with its renderer and Phantom fixture, and a CMake package
# (find_package(multigrain 0.1 CONFIG)) under P. The command finds P/share/multigrain from
# its own path. Consumer example: examples/consumer/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(multigrain_exported)
foreach(layer common analytic solver scenes readers check studies testing capi)
  set_target_properties(multigrain_${layer} PROPERTIES EXPORT_NAME ${layer})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  list(APPEND multigrain_exported multigrain_${layer})
endforeach()
install(TARGETS ${multigrain_exported} EXPORT multigrainTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(multigrain_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/multigrain)
install(EXPORT multigrainTargets NAMESPACE multigrain:: DESTINATION ${multigrain_cmake_dir})
configure_package_config_file(cmake/multigrainConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/multigrainConfig.cmake INSTALL_DESTINATION ${multigrain_cmake_dir}
  PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/multigrainConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/multigrainConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/multigrainConfigVersion.cmake DESTINATION ${multigrain_cmake_dir})
install(TARGETS multigrain RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES reports/render.py reports/results_view.py reports/figures.py reports/tables.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/multigrain/reports)
install(DIRECTORY reports/templates DESTINATION ${CMAKE_INSTALL_DATADIR}/multigrain/reports)
install(FILES verification/fixtures/phantom/dustywave_K1000_00001
  DESTINATION ${CMAKE_INSTALL_DATADIR}/multigrain/fixtures/phantom)
