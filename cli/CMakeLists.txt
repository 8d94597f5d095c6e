add_executable(multigrain main.cpp analytic_command.cpp report_command.cpp run_command.cpp)
target_link_libraries(multigrain PRIVATE multigrain::scenes multigrain::analytic multigrain::solver CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json multigrain_flags)
