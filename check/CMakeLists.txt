# check: a snapshot of any code against an exact solution (the work of `multigrain check`), for
# the command, a user's own tests and the Python module. Above readers and scenes, below cli.
add_library(multigrain_check src/check.cpp)
add_library(multigrain::check ALIAS multigrain_check)
target_include_directories(multigrain_check PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_check
  PUBLIC multigrain::scenes multigrain::readers nlohmann_json::nlohmann_json
  PRIVATE multigrain::common $<BUILD_INTERFACE:multigrain_flags> fmt::fmt)
