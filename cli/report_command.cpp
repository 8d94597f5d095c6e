// `multigrain verify` (the studies' verdicts, with every number behind them in --json) and
// `multigrain report` (the same studies rendered into index.html and report.md under --out, by
// reports/render.py with matplotlib and Jinja2).
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "multigrain/check/check.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/studies/studies.hpp"

#ifndef MULTIGRAIN_FIXTURES_DIR
#define MULTIGRAIN_FIXTURES_DIR "verification/fixtures"
#endif
#ifndef MULTIGRAIN_REPORTS_DIR
#define MULTIGRAIN_REPORTS_DIR "reports"
#endif

extern char** environ;

namespace multigrain::cli {
namespace {

struct VerifyCli {
  std::string set = "quick", only, json, out = "reports/out", cache, snapshots, mutants;
  int jobs = 0;
};

/// Progress of long work: one rewritten line on a terminal, plain lines otherwise (CI logs).
std::function<void(const std::string&)> progress_printer() {
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  return [terminal](const std::string& line) {
    if (terminal)
      fmt::print(stderr, "\r\033[K{}", line.substr(0, 160));
    else
      fmt::print(stderr, "{}\n", line);
  };
}

void clear_progress() {
  if (::isatty(STDERR_FILENO) != 0) fmt::print(stderr, "\r\033[K");
}

void print_verdicts(const std::vector<studies::StudyResult>& results) {
  std::size_t failed = 0;
  for (const auto& r : results) {
    fmt::print("{:<4} {:<34} {:>3} runs {:>8.1f} s\n", r.passed ? "ok" : "FAIL", r.study->name,
               r.runs.size(), r.wall_seconds);
    for (const auto& c : r.checks)
      if (!c.passed || c.check->kind == studies::CheckKind::kOrder) {
        std::string what = c.check->kind == studies::CheckKind::kOrder
                               ? fmt::format("order {:.2f} +- {:.2f}", c.measured, c.uncertainty)
                               : fmt::format("measured {:.3g}", c.measured);
        fmt::print("       {} {}{}: {}{}\n", c.passed ? "  " : "x ", c.check->field,
                   c.group.empty() ? "" : " [" + c.group + "]", what,
                   c.detail.empty() ? "" : " (" + c.detail + ")");
      }
    failed += r.passed ? 0 : 1;
  }
  fmt::print("{} of {} studies passed\n", results.size() - failed, results.size());
}

bool all_passed(const std::vector<studies::StudyResult>& results) {
  for (const auto& r : results)
    if (!r.passed) return false;
  return true;
}

void check_jobs(int jobs) {
  if (jobs < 0 || jobs > 256)
    throw ParameterError(
        fmt::format("parameter --jobs: {} is outside [0, 256] (0 = one per core)", jobs));
}

/// The mutation table of verification/mutation_test.sh (its OUT_JSON), checked: a file that is
/// not one is an error naming it, never an empty table shown as "all killed".
nlohmann::json read_mutants(const std::string& path) {
  if (path.empty()) return nullptr;
  std::ifstream in(path);
  if (!in) throw ParameterError(fmt::format("parameter --mutants: cannot read '{}'", path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw ParameterError(fmt::format("parameter --mutants: '{}' is not JSON ({})", path, e.what()));
  }
  const bool shaped = j.is_object() && j.contains("killed") && j["killed"].is_number_integer() &&
                      j.contains("total") && j["total"].is_number_integer() &&
                      j.contains("mutants") && j["mutants"].is_array() &&
                      j["total"].get<long>() == long(j["mutants"].size()) &&
                      j["total"].get<long>() > 0;
  if (!shaped)
    throw ParameterError(fmt::format(
        "parameter --mutants: '{}' is not a mutation table (keys killed, total, mutants; at "
        "least one mutant) written by verification/mutation_test.sh",
        path));
  return j;
}

/// "mutants killed N of M", naming every survivor.
void print_mutants(const nlohmann::json& m) {
  if (m.is_null()) return;
  std::string survivors;
  for (const auto& row : m["mutants"])
    if (!row.value("killed", false))
      survivors += (survivors.empty() ? "" : ", ") + row.value("name", std::string("?"));
  fmt::print("mutants killed {} of {}{}\n", m["killed"].get<long>(), m["total"].get<long>(),
             survivors.empty() ? "" : "; survived: " + survivors);
}

void verify_command(const VerifyCli& o) {
  check_jobs(o.jobs);
  studies::VerifyOptions options;
  options.set = o.set;
  options.only = o.only;
  options.jobs = o.jobs;
  options.cache = o.cache;
  studies::select(o.set, o.only);  // usage errors before any work
  check_output_path("json", o.json);
  const nlohmann::json mutants = read_mutants(o.mutants);
  options.progress = progress_printer();
  const auto results = studies::verify(options);
  clear_progress();
  print_verdicts(results);
  print_mutants(mutants);
  if (!o.json.empty()) {
    nlohmann::json all = studies::to_json(results, options);
    if (!mutants.is_null()) all["mutants"] = mutants;
    write_text_atomically(o.json, json_text(all, 1));
  }
  if (!all_passed(results)) throw std::runtime_error("a study failed its expectation (see above)");
}

/// The renderer: $MULTIGRAIN_REPORTS_DIR, else the installed tree's, else the source tree's
/// reports/ (compiled in, for the build tree).
std::filesystem::path reports_dir() {
  if (const char* env = std::getenv("MULTIGRAIN_REPORTS_DIR")) return env;
  if (const auto share = installed_share_dir(); !share.empty()) return share / "reports";
  return MULTIGRAIN_REPORTS_DIR;
}

/// The committed Phantom fixtures: the installed tree's, else the source tree's.
std::filesystem::path fixtures_dir() {
  if (const auto share = installed_share_dir(); !share.empty()) return share / "fixtures";
  return MULTIGRAIN_FIXTURES_DIR;
}

/// Debian's python3 (where apt puts matplotlib and Jinja2), unless $MULTIGRAIN_PYTHON says.
std::string python() {
  if (const char* env = std::getenv("MULTIGRAIN_PYTHON")) return env;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

/// Runs argv[0] (searched on PATH when it has no '/') with the given arguments and no shell,
/// waits for it and returns its exit status (128 + the signal if one ended it); throws when
/// it cannot be started.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int started = ::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (started != 0)
    throw std::runtime_error(
        fmt::format("cannot start '{}': {}", args[0], std::strerror(started)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(fmt::format("waiting for '{}' failed", args[0]));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

/// The report's section on other codes' snapshots: Phantom's own two-fluid DUSTYWAVE dump
/// (committed test data, verification/fixtures) checked against our exact solution, and every
/// `multigrain check --json` output found in --snapshots DIR (a user's CI renders their code's
/// results beside ours this way).
nlohmann::json external_snapshots(const std::string& dir) {
  nlohmann::json out = nlohmann::json::array();
  const std::filesystem::path fixture = fixtures_dir() / "phantom" / "dustywave_K1000_00001";
  if (std::filesystem::exists(fixture)) {
    nlohmann::json entry;
    entry["source"] =
        "Phantom 2026.0.1, two-fluid DUSTYWAVE, 24 x 12 x 12, K = 1000, t = 0.1 (its own dump)";
    // Named relative to the source tree: the page carries no path of the machine it was made on.
    const std::string shown = "verification/fixtures/phantom/dustywave_K1000_00001";
    entry["command"] = "multigrain check dustywave " + shown + " --K 1000";
    nlohmann::json snapshot =
        check::check_snapshot("dustywave", {{"K", "1000"}}, fixture.string(), "auto");
    snapshot["file"] = shown;
    entry["check"] = {{"problem", "dustywave"},
                      {"snapshots", nlohmann::json::array({snapshot})}};
    out.push_back(entry);
  }
  if (dir.empty()) return out;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error(
          fmt::format("--snapshots: {} is not JSON ({})", f.string(), e.what()));
    }
    if (!j.contains("problem") || !j.contains("snapshots"))
      throw std::runtime_error(
          fmt::format("--snapshots: {} is not the output of multigrain check --json", f.string()));
    out.push_back({{"source", f.filename().string()}, {"command", ""}, {"check", j}});
  }
  return out;
}

void report_command(const VerifyCli& o) {
  check_jobs(o.jobs);
  studies::select(o.set, o.only);
  if (!o.snapshots.empty() && !std::filesystem::is_directory(o.snapshots))
    throw ParameterError(
        fmt::format("parameter --snapshots: '{}' is not a directory", o.snapshots));
  const std::filesystem::path out(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || ::access(out.c_str(), W_OK) != 0)
    throw ParameterError(fmt::format("parameter --out: cannot write to directory '{}'", o.out));
  const auto renderer = reports_dir() / "render.py";
  if (!std::filesystem::exists(renderer))
    throw std::runtime_error(fmt::format(
        "the report renderer {} is missing (set MULTIGRAIN_REPORTS_DIR to the reports/ folder)",
        renderer.string()));
  const nlohmann::json mutants = read_mutants(o.mutants);
  studies::VerifyOptions options;
  options.set = o.set;
  options.only = o.only;
  options.jobs = o.jobs;
  options.cache = o.cache.empty() ? out / "runs" : std::filesystem::path(o.cache);
  options.profiles = true;
  options.progress = progress_printer();
  const auto results = studies::verify(options);
  clear_progress();
  print_verdicts(results);
  nlohmann::json all = studies::to_json(results, options);
  all["external"] = external_snapshots(o.snapshots);
  print_mutants(mutants);
  if (!mutants.is_null()) all["mutants"] = mutants;
  const auto results_json = out / "results.json";
  write_text_atomically(results_json, json_text(all, 1));
  // The renderer runs as a program with its arguments, never through a shell: no path can be
  // read as a command, whatever quotes or characters it holds.
  const std::vector<std::string> command = {python(), renderer.string(), results_json.string(),
                                            out.string()};
  const int status = run_program(command);
  if (status != 0)
    throw std::runtime_error(fmt::format("rendering the report failed (exit status {}): {}",
                                         status, fmt::join(command, " ")));
  fmt::print("report: {} and {}\n", (out / "index.html").string(), (out / "report.md").string());
  if (!all_passed(results))
    throw std::runtime_error("a study failed its expectation (see the report)");
}

void add_common(CLI::App& cmd, VerifyCli& o) {
  cmd.add_option("--set", o.set, "quick (the CI set) or full (every study)")->capture_default_str();
  cmd.add_option("--only", o.only, "only the studies whose name matches this regex");
  cmd.add_option("--jobs", o.jobs, "runs at once (0 = one per core)")->capture_default_str();
  cmd.add_option("--mutants", o.mutants,
                 "the mutation table of verification/mutation_test.sh (JSON): printed as "
                 "'mutants killed N of M' and kept in the results");
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto verify_options = std::make_shared<VerifyCli>();
  auto* verify = app.add_subcommand("verify", "run the verification studies and judge them");
  add_common(*verify, *verify_options);
  verify->add_option("--json", verify_options->json,
                     "write every number behind every verdict here");
  verify->add_option("--cache", verify_options->cache,
                     "directory of finished runs: reuse them (same build) and add new ones");
  verify->callback([verify_options] { verify_command(*verify_options); });

  auto report_options = std::make_shared<VerifyCli>();
  auto* report = app.add_subcommand("report", "run the studies and write the validation report");
  add_common(*report, *report_options);
  report
      ->add_option(
          "--out", report_options->out,
          "directory for index.html, report.md, figures/, data/ (runs/ caches finished runs)")
      ->capture_default_str();
  report->add_option("--snapshots", report_options->snapshots,
                     "directory of `multigrain check --json` outputs to render beside ours");
  report->callback([report_options] { report_command(*report_options); });
}

std::filesystem::path installed_share_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const auto share = exe.parent_path().parent_path() / "share" / "multigrain";
  return std::filesystem::exists(share / "reports" / "render.py", ec) ? share
                                                                      : std::filesystem::path{};
}

}  // namespace multigrain::cli
