add_executable(multigrain main.cpp analytic_command.cpp check_command.cpp report_command.cpp
  run_command.cpp)
target_link_libraries(multigrain PRIVATE multigrain::studies multigrain::readers multigrain::scenes multigrain::analytic
  multigrain::solver multigrain::common CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json multigrain_flags)
# `multigrain report` runs the renderer from the source tree unless $MULTIGRAIN_REPORTS_DIR says.
target_compile_definitions(multigrain PRIVATE MULTIGRAIN_REPORTS_DIR="${PROJECT_SOURCE_DIR}/reports"
  MULTIGRAIN_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/verification/fixtures")
