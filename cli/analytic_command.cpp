// `multigrain analytic <problem>`, `multigrain list` and the shared parameter-option plumbing.
#include <fmt/format.h>

#include <cmath>

#include <iostream>

#include "commands.hpp"
#include "multigrain/analytic/problem.hpp"
#include "multigrain/common/mutants.hpp"
#include "multigrain/common/table.hpp"
#include "multigrain/scenes/scenes.hpp"
#include "multigrain/studies/studies.hpp"

namespace multigrain::cli {

void add_param_options(CLI::App& app, const std::vector<ParamSpec>& specs,
                       std::map<std::string, std::string>& storage) {
  for (const auto& s : specs) {
    auto* opt = app.add_option("--" + s.name, storage[s.name], s.describe());
    opt->type_name(s.kind == ParamKind::kChoice ? "CHOICE"
                   : s.kind == ParamKind::kList ? "LIST"
                                                : "NUMBER");
  }
}

std::map<std::string, std::string> given_text(const CLI::App& app,
                                              const std::map<std::string, std::string>& storage) {
  std::map<std::string, std::string> given;
  for (const auto& [name, text] : storage)
    if (app.count("--" + name) > 0) given[name] = text;
  return given;
}

namespace {

struct AnalyticOptions {
  std::map<std::string, std::string> params;
  std::string t, x;
};

void run_problem(const analytic::ProblemInfo& problem, const CLI::App& sub,
                 const AnalyticOptions& opts) {
  const ParamValues values = ParamValues::parse(problem.params, given_text(sub, opts.params));
  // Times are streamed, one block each; positions are held per time, with every column.
  constexpr std::size_t kMaxTimes = 1000000;
  constexpr std::size_t kMaxPositions = 1000000;
  const auto times =
      parse_number_list(opts.t.empty() ? problem.default_t : opts.t, "--t", kMaxTimes);
  const auto xs =
      parse_number_list(opts.x.empty() ? problem.default_x : opts.x, "--x", kMaxPositions);
  for (double t : times) analytic::refuse_bad_time(t);
  // One block per time, written as it is evaluated: memory holds one time's rows, whatever the
  // number of times (--t 0:1:100000 --x 0:1:100000 is 1e10 rows, streamed).
  for (std::size_t it = 0; it < times.size(); ++it) {
    Table tab = problem.evaluate(values, times[it], xs);
    if (it == 0) analytic::refuse_unread(problem, values);
    analytic::refuse_non_finite(problem, tab, times[it]);
    if (times.size() > 1) {  // several times: a leading t column, blocks in time order
      tab.names.insert(tab.names.begin(), "t");
      tab.columns.insert(tab.columns.begin(), std::vector<double>(tab.rows(), times[it]));
    }
    write_csv(std::cout, tab, it == 0);
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
  }
  std::cout.flush();
}

}  // namespace

void add_analytic_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("analytic", "exact and reference solutions, printed as CSV");
  cmd->require_subcommand(1);
  for (const auto& problem : analytic::problems()) {
    auto* sub = cmd->add_subcommand(problem.name, problem.summary);
    auto opts = std::make_shared<AnalyticOptions>();
    add_param_options(*sub, problem.params, opts->params);
    sub->add_option("--t", opts->t,
                    fmt::format("time(s): a value, comma list or start:stop:count [default: {}]",
                                problem.default_t));
    sub->add_option(
        "--x", opts->x,
        fmt::format("positions: comma list or start:stop:count [default: {}]", problem.default_x));
    sub->callback([&problem, sub, opts] { run_problem(problem, *sub, *opts); });
  }
}

void add_list_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "list the analytic problems, scenes and studies");
  cmd->callback([] {
    fmt::print("analytic problems (multigrain analytic <problem> --help):\n");
    for (const auto& p : analytic::problems()) fmt::print("  {:<18} {}\n", p.name, p.summary);
    fmt::print("\nscenes (multigrain run <scene> --help):\n");
    for (const auto& s : scenes::scenes()) fmt::print("  {:<18} {}\n", s.name, s.summary);
    fmt::print("\nstudies (multigrain verify --only <study>; set quick or full):\n");
    for (const auto& s : studies::registry())
      fmt::print("  {:<34} {:<5} {}\n", s.name, s.set, s.summary);
      // The mutants exist only in a mutants build (common/mutants.hpp): listed there alone.
#if defined(MULTIGRAIN_MUTANTS)
    fmt::print("\nmutants (MULTIGRAIN_MUTANT=<name>; verification/mutation_test.sh):\n");
    for (const auto& m : mutants::catalogue()) fmt::print("  {:<20} {}\n", m.name, m.what);
#endif
  });
}

}  // namespace multigrain::cli
