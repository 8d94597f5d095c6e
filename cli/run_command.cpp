// `multigrain run <scene>`: runs a scene and prints (or writes) the JSON summary of design.md;
// `--out FILE.h5` writes the final snapshot (atomically).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/common/build_info.hpp"
#include "multigrain/readers/multigrain_snapshot.hpp"
#include "multigrain/readers/readers.hpp"
#include "multigrain/scenes/scenes.hpp"
#include "multigrain/studies/studies.hpp"

namespace multigrain::cli {
namespace {

struct RunCliOptions {
  std::map<std::string, std::string> params;
  std::string out, json, max_steps, max_wall, dt_min, checkpoint, checkpoint_every, restart;
};

/// Set by SIGTERM or SIGINT during a run: the run stops at its next checkpoint (or after the
/// step, without --checkpoint). A second signal ends the program at once, removing the
/// temporary of a write in progress (the target keeps its previous content).
std::atomic<bool> stop_signal{false};
extern "C" void request_stop(int signal_number) {
  if (stop_signal.exchange(true)) {
    remove_pending_temporary();
    ::signal(signal_number, SIG_DFL);
    ::raise(signal_number);
  }
}

/// Installs request_stop for SIGTERM and SIGINT while it lives.
class StopOnSignal {
 public:
  StopOnSignal() {
    stop_signal.store(false);
    struct sigaction action {};
    action.sa_handler = request_stop;
    action.sa_flags = 0;
    sigemptyset(&action.sa_mask);
    sigaction(SIGTERM, &action, &old_term_);
    sigaction(SIGINT, &action, &old_int_);
  }
  ~StopOnSignal() {
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  struct sigaction old_term_ {
  }, old_int_{};
};

/// Parameters that a restart may change: the end time and the thread count (results do not
/// depend on it).
bool restart_may_change(const std::string& name) {
  return name == "tmax" || name == "threads";
}

/// A run limit (--max-steps, --max-wall): absent (0), or the whole text converted by `convert`
/// and accepted by `valid`, else an error naming the parameter and the allowed range.
template <class T, class Convert, class Valid>
T parse_limit(const std::string& name, const std::string& text, Convert convert, Valid valid,
              const std::string& allowed) {
  if (text.empty()) return T{};
  std::size_t used = 0;
  T value{};
  try {
    value = convert(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !valid(value))
    throw ParameterError(fmt::format("parameter --{}: '{}' is not {}", name, text, allowed));
  return value;
}
long parse_max_steps(const std::string& text) {
  return parse_limit<long>(
      "max-steps", text, [](const std::string& s, std::size_t* n) { return std::stol(s, n); },
      [](long v) { return v >= 1; },
      fmt::format("a whole number in [1, {}]", std::numeric_limits<long>::max()));
}
double parse_max_wall(const std::string& text) {
  return parse_limit<double>(
      "max-wall", text, [](const std::string& s, std::size_t* n) { return std::stod(s, n); },
      [](double v) { return v > 0.0 && std::isfinite(v); }, "a number of seconds in (0, inf)");
}
double parse_dt_min(const std::string& text) {
  return parse_limit<double>(
      "dt-min", text, [](const std::string& s, std::size_t* n) { return std::stod(s, n); },
      [](double v) { return v > 0.0 && std::isfinite(v); }, "a time step in (0, inf)");
}

void run_scene(const scenes::SceneInfo& scene, const CLI::App& sub, const RunCliOptions& opts) {
  check_output_path("out", opts.out);
  check_output_path("json", opts.json);
  // Two outputs on one file would lose one of them; the final snapshot or the JSON on the
  // checkpoint it restarts from would lose the checkpoint. (A checkpoint written over the one a
  // run restarts from is how a run resumes: allowed.)
  check_distinct_paths({{"out", opts.out},
                        {"json", opts.json},
                        {"checkpoint", opts.checkpoint},
                        {"restart", opts.restart}},
                       {{"checkpoint", "restart"}});
  const long max_steps = parse_max_steps(opts.max_steps);
  const double max_wall = parse_max_wall(opts.max_wall);
  const double dt_min = parse_dt_min(opts.dt_min);
  check_output_path("checkpoint", opts.checkpoint);
  const long checkpoint_every =
      opts.checkpoint_every.empty()
          ? 10 * solver::kCheckpointEvery
          : parse_limit<long>(
                "checkpoint-every", opts.checkpoint_every,
                [](const std::string& t, std::size_t* n) { return std::stol(t, n); },
                [](long v) { return v >= 1 && v % solver::kCheckpointEvery == 0; },
                fmt::format("a positive multiple of {} steps", solver::kCheckpointEvery));
  if (!opts.checkpoint_every.empty() && opts.checkpoint.empty())
    throw ParameterError("parameter --checkpoint-every needs --checkpoint FILE");
  std::map<std::string, std::string> given = given_text(sub, opts.params);
  const std::map<std::string, std::string> given_by_user = given;
  // A restart continues the checkpoint's own run: its scene and parameters (only the end time
  // and the thread count may change).
  std::optional<readers::SnapshotFile> checkpoint;
  if (!opts.restart.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(opts.restart, ec))
      throw ParameterError(
          fmt::format("parameter --restart: '{}' does not exist or is not a file", opts.restart));
    checkpoint = readers::read_multigrain_hdf5(opts.restart);
    if (checkpoint->scene != scene.name)
      throw ParameterError(
          fmt::format("parameter --restart: {} is a checkpoint of scene '{}', not '{}'",
                      opts.restart, checkpoint->scene, scene.name));
    if (checkpoint->snapshot.restart.empty())
      throw ParameterError(fmt::format(
          "parameter --restart: {} is a snapshot without restart data, not a checkpoint (write "
          "checkpoints with --checkpoint FILE)",
          opts.restart));
    for (const auto& [name, text] : given) {
      const auto it = checkpoint->params.find(name);
      if (!restart_may_change(name) && (it == checkpoint->params.end() || it->second != text))
        throw ParameterError(fmt::format(
            "parameter --{}: a restart continues with the checkpoint's parameters ({} = {}); "
            "only --tmax and --threads may change",
            name, name, it == checkpoint->params.end() ? "its default" : it->second));
    }
    // A value the checkpoint gives is the file's fault, not the command line's (exit 1).
    for (const auto& [name, text] : checkpoint->params) try {
        static_cast<void>(ParamValues::parse(scene.params, {{name, text}}));
      } catch (const ParameterError& e) {
        throw std::runtime_error(
            fmt::format("{}: the checkpoint's value of {} ('{}') is refused: {}", opts.restart,
                        name, text, e.what()));
      }
    std::map<std::string, std::string> merged = checkpoint->params;
    for (const auto& [name, text] : given) merged[name] = text;
    given = merged;
  }
  const ParamValues values = ParamValues::parse(scene.params, given);
  scenes::SceneSetup setup = scene.build(values);
  std::vector<std::string> unused;
  for (const auto& name : values.given_but_unread())
    if (given_by_user.count(name)) unused.push_back(name);
  if (!unused.empty())
    throw ParameterError(fmt::format(
        "parameter --{}: given, but scene {} does not use it with the other parameters of this "
        "run (remove it, or give the parameters it applies to)",
        fmt::join(unused, ", --"), scene.name));
  if (checkpoint) {
    try {
      solver::take_checkpoint_particles(checkpoint->snapshot, setup.state);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(std::string("parameter --restart: ") + e.what());
    }
    if (checkpoint->snapshot.t >= setup.tmax * (1.0 - 1e-14))
      throw ParameterError(fmt::format(
          "parameter --tmax: {} is not after the checkpoint's time {} (give a later --tmax)",
          setup.tmax, checkpoint->snapshot.t));
  }
  for (const auto& w : setup.warnings) fmt::print(stderr, "multigrain: warning: {}\n", w);
  solver::RunOptions ro;
  ro.tmax = setup.tmax;
  if (max_steps > 0) ro.max_steps = max_steps;
  ro.max_wall_seconds = max_wall;
  // A stop after --max-steps or --max-wall is what was asked for: no refusal of a long run.
  if (max_steps > 0 || max_wall > 0) ro.refuse_projected_steps = 0;
  ro.dt_floor = dt_min;
  // Progress on a terminal: time reached, steps, and the wall time left at the current pace,
  // at most once a second, on one line that the end of the run clears.
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  double last_report = 0.0;
  const auto clear_progress = [&] {
    if (terminal && last_report > 0.0) fmt::print(stderr, "\r\033[K");
  };
  // Where a run that ends early leaves its state: --out, or a file named for the scene and why.
  const auto out_or = [&](const char* why) {
    return opts.out.empty() ? fmt::format("multigrain-{}-{}.h5", scene.name, why) : opts.out;
  };
  if (terminal)
    ro.on_step = [&](double t, long steps, double wall) {
      if (wall - last_report < 1.0) return;
      last_report = wall;
      const double left = t > 0 ? wall * (setup.tmax - t) / t : 0.0;
      fmt::print(stderr,
                 "\r{}: t = {:.4g} of {:.4g} ({:.1f} %), step {}, {:.0f} s, ~{:.0f} s left   ",
                 scene.name, t, setup.tmax, 100.0 * t / setup.tmax, steps, wall, left);
    };
  readers::SnapshotMetadata meta;
  meta.scene = scene.name;
  meta.params = values.as_text();
  meta.code_version = build_info().version + " " + build_info().commit;
  // A runtime failure leaves the last good state (at most kCheckpointEvery steps old) where
  // --out points, or beside the run, and says so.
  std::string failure_note;
  ro.on_failure = [&](const solver::Snapshot& last_good, const std::string&) {
    const std::string path = out_or("failed");
    try {
      readers::write_multigrain_hdf5(path, last_good, meta);
      failure_note = fmt::format("; the last good state (t = {:.6g}, step {}) is in {}",
                                 last_good.t, last_good.step, path);
    } catch (const std::exception& e) {
      failure_note = fmt::format("; the last good state could not be written: {}", e.what());
    }
  };
  if (checkpoint) ro.resume = &checkpoint->snapshot;
  // The scene's intermediate outputs, summarised as they come (not kept as snapshots); a
  // checkpoint carries those so far, so that a restart reports every one.
  nlohmann::json outputs = nlohmann::json::array();
  if (checkpoint && !checkpoint->outputs_json.empty()) {
    outputs = nlohmann::json::parse(checkpoint->outputs_json, nullptr, false);
    if (!outputs.is_array())
      throw ParameterError(
          fmt::format("parameter --restart: {}: attribute outputs is not a JSON array of outputs",
                      opts.restart));
  }
  // The checkpoint on disk, for a failure's message: a write that failed left the previous one.
  std::string checkpoint_note =
      checkpoint ? fmt::format("; the checkpoint {} still holds t = {:.6g}, step {}", opts.restart,
                               checkpoint->snapshot.t, checkpoint->snapshot.step)
                 : "";
  if (!opts.checkpoint.empty())
    ro.on_checkpoint = [&](const solver::Snapshot& c) {
      // A stop request is honoured at this checkpoint (RunOptions::stop_requested), so it is
      // written whatever the cadence: the stopping state is the file the message names.
      if (c.step % checkpoint_every == 0 || stop_signal.load()) {
        readers::SnapshotMetadata with_outputs = meta;
        if (!outputs.empty()) with_outputs.outputs_json = json_text(outputs, -1);
        try {
          readers::write_multigrain_hdf5(opts.checkpoint, c, with_outputs);
        } catch (const std::exception& e) {
          throw std::runtime_error(fmt::format(
              "checkpoint at t = {:.6g}, step {} not written: {}{}", c.t, c.step, e.what(),
              checkpoint_note.empty() ? "; no checkpoint was written before it" : checkpoint_note));
        }
        checkpoint_note = fmt::format("; the checkpoint {} holds t = {:.6g}, step {}",
                                      opts.checkpoint, c.t, c.step);
      }
    };
  if (setup.output_every > 0) {
    ro.output_every = setup.output_every;
    ro.on_snapshot = [&](const solver::Snapshot& snap) {
      if (snap.t > 0) outputs.push_back(studies::output_summary(setup, snap));
    };
  }
  const StopOnSignal stop_on_signal;
  ro.stop_requested = &stop_signal;
  solver::RunResult result;
  try {
    result = solver::run(setup.physics, setup.state, ro);
  } catch (const std::runtime_error& e) {
    clear_progress();
    throw std::runtime_error(e.what() + failure_note);
  }
  clear_progress();
  const std::string out = result.stopped_by.empty() ? opts.out : out_or("stopped");
  if (!out.empty()) readers::write_multigrain_hdf5(out, result.final, meta);
  nlohmann::json summary = studies::run_summary(scene.name, values, setup, result);
  if (!outputs.empty()) summary["outputs"] = outputs;
  const std::string text = json_text(summary, 2);
  if (opts.json.empty())
    std::cout << text;
  else
    write_text_atomically(opts.json, text);
  if (result.stopped_by == "signal")
    throw std::runtime_error(
        opts.checkpoint.empty()
            ? fmt::format(
                  "stopped by a signal at t = {:.6g} after {} steps; the last state is in {}",
                  result.final.t, result.steps, out)
            : fmt::format("stopped by a signal at the checkpoint at t = {:.6g}, step {}: continue "
                          "with --restart {} (the last state is also in {})",
                          result.final.t, result.steps, opts.checkpoint, out));
  if (!result.stopped_by.empty())
    throw std::runtime_error(fmt::format(
        "stopped at t = {:.6g} of --tmax {:.6g} after {} steps: --{} {} reached; the last state "
        "is in {}",
        result.final.t, setup.tmax, result.steps, result.stopped_by,
        result.stopped_by == "max-steps" ? opts.max_steps : opts.max_wall, out));
}

}  // namespace

void check_distinct_paths(const std::vector<std::pair<std::string, std::string>>& paths,
                          const std::vector<std::pair<std::string, std::string>>& may_share) {
  namespace fs = std::filesystem;
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code ec1, ec2;
    const fs::path pa = fs::weakly_canonical(a, ec1), pb = fs::weakly_canonical(b, ec2);
    return ec1 || ec2 ? a == b : pa == pb;
  };
  for (std::size_t i = 0; i < paths.size(); ++i)
    for (std::size_t j = i + 1; j < paths.size(); ++j) {
      const auto& [a, pa] = paths[i];
      const auto& [b, pb] = paths[j];
      if (pa.empty() || pb.empty() || !same(pa, pb)) continue;
      const bool allowed = std::any_of(may_share.begin(), may_share.end(), [&](const auto& p) {
        return (p.first == a && p.second == b) || (p.first == b && p.second == a);
      });
      if (!allowed)
        throw ParameterError(fmt::format(
            "parameters --{} and --{}: both name '{}'; one would overwrite the other (give "
            "different files)",
            a, b, pa));
    }
}

/// An output path must be writable before any work is done: its directory exists and is a
/// writable directory, and the path itself is not a directory.
void check_output_path(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw ParameterError(
        fmt::format("parameter --{}: '{}' is a directory, not a file", option, path));
  if (!fs::is_directory(dir, ec))
    throw ParameterError(
        fmt::format("parameter --{}: directory '{}' does not exist", option, dir.string()));
  if (::access(dir.c_str(), W_OK) != 0)
    throw ParameterError(
        fmt::format("parameter --{}: directory '{}' is not writable", option, dir.string()));
  // The file itself, as the write will make it (its temporary sibling): a name over the file
  // system's limit, /proc or a full inode table fail here, not after the run.
  try {
    probe_writable(target);
  } catch (const std::exception& e) {
    throw ParameterError(
        fmt::format("parameter --{}: '{}' cannot be written: {}", option, path, e.what()));
  }
}

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "run an SPH scene and print its JSON summary");
  cmd->require_subcommand(1);
  for (const auto& scene : scenes::scenes()) {
    auto* sub = cmd->add_subcommand(scene.name, scene.summary);
    auto opts = std::make_shared<RunCliOptions>();
    add_param_options(*sub, scene.params, opts->params);
    sub->add_option("--out", opts->out, "write the final snapshot to this HDF5 file");
    sub->add_option("--json", opts->json, "write the JSON summary to this file instead of stdout");
    sub->add_option("--max-steps", opts->max_steps,
                    "stop after this many steps (whole number >= 1), writing the last state to "
                    "--out (or multigrain-<scene>-stopped.h5) and exiting 1");
    sub->add_option("--max-wall", opts->max_wall,
                    "stop after this many seconds of wall time (> 0), as --max-steps");
    sub->add_option("--dt-min", opts->dt_min,
                    "stop as a collapse when the time step falls below this (> 0; default "
                    "1e-9 of the first step), naming the pass whose bound set it");
    sub->add_option("--checkpoint", opts->checkpoint,
                    "write a checkpoint (a snapshot with restart data, atomically) to this HDF5 "
                    "file every --checkpoint-every steps; SIGTERM or SIGINT then stops the run "
                    "at the next checkpoint");
    sub->add_option("--checkpoint-every", opts->checkpoint_every,
                    fmt::format("steps between checkpoints (a positive multiple of {}; default {})",
                                solver::kCheckpointEvery, 10 * solver::kCheckpointEvery));
    sub->add_option("--restart", opts->restart,
                    "continue from a checkpoint (its scene and parameters; --tmax and --threads "
                    "may change): the result is the uninterrupted run's, bit for bit");
    sub->callback([&scene, sub, opts] { run_scene(scene, *sub, *opts); });
  }
}

}  // namespace multigrain::cli
