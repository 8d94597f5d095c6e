# The studies and their harness (`multigrain verify`, `multigrain report`): product code, which
# the command links; their tests are in verification/studies/.
# The committed baseline of each run's cost (scripts/expected_costs.py), compiled in.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/expected_costs.json MULTIGRAIN_EXPECTED_COSTS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/expected_costs.json)
configure_file(src/expected_costs_baseline.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/expected_costs_baseline.cpp @ONLY)
add_library(multigrain_studies src/harness.cpp src/judge.cpp src/registry.cpp src/summary.cpp
  src/stress_studies.cpp src/settling_phantom_studies.cpp src/work_precision_studies.cpp
  src/cache_entry.cpp
  src/expected_costs.cpp ${CMAKE_CURRENT_BINARY_DIR}/expected_costs_baseline.cpp)
add_library(multigrain::studies ALIAS multigrain_studies)
target_include_directories(multigrain_studies PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_studies
  PUBLIC multigrain::scenes nlohmann_json::nlohmann_json
  PRIVATE multigrain::common $<BUILD_INTERFACE:multigrain_flags> fmt::fmt)
