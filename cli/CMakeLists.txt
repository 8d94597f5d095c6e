# The commands as a library, and the executable around them.
add_library(multigrain_cli STATIC analytic_command.cpp check_command.cpp report_command.cpp
  run_command.cpp)
add_library(multigrain::cli ALIAS multigrain_cli)
target_include_directories(multigrain_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(multigrain_cli PUBLIC multigrain::studies multigrain::check multigrain::readers multigrain::scenes
  multigrain::analytic multigrain::solver multigrain::common CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json PRIVATE multigrain_flags)
# `multigrain report` runs the renderer from the source tree unless $MULTIGRAIN_REPORTS_DIR says.
target_compile_definitions(multigrain_cli PRIVATE MULTIGRAIN_REPORTS_DIR="${PROJECT_SOURCE_DIR}/reports"
  MULTIGRAIN_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/verification/fixtures")
add_executable(multigrain main.cpp)
target_link_libraries(multigrain PRIVATE multigrain::cli multigrain_flags)
