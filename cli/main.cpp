// multigrain: command-line entry point. Thin: parses, calls the libraries, prints.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "multigrain: verification suite and benchmark harness for SPH dust-gas algorithms"};
  app.require_subcommand(1);
  multigrain::cli::add_analytic_command(app);
  multigrain::cli::add_run_command(app);
  multigrain::cli::add_list_command(app);
  multigrain::cli::add_report_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const multigrain::ParameterError& e) {
    fmt::print(stderr, "multigrain: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "multigrain: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
