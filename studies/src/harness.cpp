// Runs studies (in parallel across runs, resuming from a cache of finished runs, the timed ones
// last and alone), has their checks judged (judge.cpp), and writes the results' JSON.
// Over 400 lines (412): the run loop and the JSON it writes share the run records' layout.
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <fstream>
#include <mutex>
#include <numeric>
#include <regex>
#include <sstream>
#include <thread>

#include "expected_costs.hpp"
#include "judge.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/common/build_info.hpp"
#include "multigrain/studies/cache_entry.hpp"
#include "multigrain/studies/studies.hpp"

namespace multigrain::studies {
namespace {

using detail::describe;
using detail::labels_text;
using detail::resolution_of;
using nlohmann::json;

/// The running binary's contents: a cached run is reused only by the same build.
std::string build_identity() {
  static const std::string identity = [] {
    std::ifstream in("/proc/self/exe", std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return fmt::format("{:016x}", fnv1a(text.str()));
  }();
  return identity;
}

std::string cache_key(const std::string& scene, const std::map<std::string, std::string>& params) {
  std::string text = build_identity() + "|" + scene;
  for (const auto& [k, v] : params) text += "|" + k + "=" + v;
  return fmt::format("{}-{:016x}", scene, fnv1a(text));
}

struct Job {
  std::size_t study = 0, run = 0;
};

/// One run of a study: the scene on the run's parameters, its JSON summary, and the compared
/// fields when asked for.
json execute(const Study& study, const std::map<std::string, std::string>& params,
             bool with_profiles) {
  const scenes::SceneInfo& scene = scenes::find_scene(study.scene);
  const ParamValues values = ParamValues::parse(scene.params, params);
  const scenes::SceneSetup setup = scene.build(values);
  // A study's parameter that its scene does not read is a mistake in the study: what it says
  // it ran is not what ran.
  if (const auto unread = values.given_but_unread(); !unread.empty())
    throw std::runtime_error(fmt::format("study {}: parameter --{} is not used by scene {}",
                                         study.name, fmt::join(unread, ", --"), scene.name));
  solver::RunOptions options;
  options.tmax = setup.tmax;
  // The scene's intermediate outputs, as `multigrain run` takes them (the steps land on their
  // times, so a run here and there give the same bits).
  json outputs = json::array();
  if (setup.output_every > 0) {
    options.output_every = setup.output_every;
    options.on_snapshot = [&](const solver::Snapshot& snap) {
      if (snap.t > 0) outputs.push_back(output_summary(setup, snap));
    };
  }
  const solver::RunResult result = solver::run(setup.physics, setup.state, options);
  json summary = run_summary(study.scene, values, setup, result);
  if (!outputs.empty()) summary["outputs"] = outputs;
  if (with_profiles && !study.profile_fields.empty() && setup.compare)
    summary["profiles"] = profile_json(setup, result.final, study.profile_fields, 1500);
  // The fields a particle-by-particle check compares, whole (not thinned), in particle order.
  std::vector<std::string> compared;
  for (const Check& c : study.checks)
    if (c.kind == CheckKind::kSameFields) compared.push_back(c.field);
  if (!compared.empty() && setup.compare) {
    const scenes::Comparisons all = setup.compare(result.final);
    for (const std::string& name : compared)
      if (const auto it = all.find(name); it != all.end())
        summary["fields"][name] = it->second.simulated;
  }
  return summary;
}

std::vector<RunRecord> expand(const Study& study) {
  std::vector<RunRecord> runs(1);
  runs[0].params = study.params;
  for (const Axis& a : study.axes) {
    std::vector<RunRecord> next;
    for (const RunRecord& base : runs)
      for (const Variant& v : a.values) {
        RunRecord r = base;
        r.labels[a.name] = v.label;
        for (const auto& [k, value] : v.params) r.params[k] = value;
        next.push_back(std::move(r));
      }
    runs = std::move(next);
  }
  return runs;
}

}  // namespace

Axis axis(const std::string& param, const std::vector<std::string>& values) {
  Axis a{param, {}};
  for (const auto& v : values) a.values.push_back({v, {{param, v}}});
  return a;
}

std::vector<const Study*> select(const std::string& set, const std::string& only) {
  if (set != "quick" && set != "full")
    throw ParameterError(fmt::format("parameter --set: '{}' is not quick or full", set));
  std::regex pattern;
  try {
    pattern = std::regex(only.empty() ? ".*" : only);
  } catch (const std::regex_error& e) {
    throw ParameterError(
        fmt::format("parameter --only: '{}' is not a valid regex ({})", only, e.what()));
  }
  std::vector<const Study*> out;
  for (const Study& s : registry())
    if ((set == "full" || s.set == "quick") && std::regex_search(s.name, pattern))
      out.push_back(&s);
  if (out.empty())
    throw ParameterError(
        fmt::format("parameter --only: '{}' selects no study of the {} set", only, set));
  return out;
}

std::vector<StudyResult> verify(const VerifyOptions& options) {
  const auto studies = select(options.set, options.only);
  const int jobs =
      options.jobs > 0 ? options.jobs : std::max(1, int(std::thread::hardware_concurrency()));
  std::vector<StudyResult> results(studies.size());
  std::vector<Job> queue;
  for (std::size_t s = 0; s < studies.size(); ++s) {
    results[s].study = studies[s];
    results[s].runs = expand(*studies[s]);
    for (std::size_t r = 0; r < results[s].runs.size(); ++r) queue.push_back({s, r});
  }
  if (!options.cache.empty()) std::filesystem::create_directories(options.cache);
  // Each run's expected cost (its last measurement, else the baseline, else the mean of the
  // known ones), for the estimate; the costliest start first, so that a long run begun last
  // does not hold the set back alone.
  detail::ExpectedCosts costs(options.cache);
  const auto run_name = [&](const Job& job) {
    const std::string labels = labels_text(results[job.study].runs[job.run]);
    return studies[job.study]->name + (labels.empty() ? "" : " " + labels);
  };
  std::map<std::string, double> expected;
  double known_sum = 0.0;
  std::size_t unknown = 0;
  for (const Job& job : queue)
    if (const auto e = costs.of(run_name(job))) {
      expected[run_name(job)] = *e;
      known_sum += *e;
    }
  const double fallback =
      expected.empty() ? 1.0 : known_sum / double(expected.size());  // per run, s
  for (const Job& job : queue)
    if (!expected.contains(run_name(job))) {
      expected[run_name(job)] = fallback;
      ++unknown;
    }
  // The timed studies' runs last, in one quiet batch of their own (Study::timed).
  std::stable_sort(queue.begin(), queue.end(), [&](const Job& a, const Job& b) {
    const bool timed_a = studies[a.study]->timed, timed_b = studies[b.study]->timed;
    if (timed_a != timed_b) return timed_b;
    return expected[run_name(a)] > expected[run_name(b)];
  });
  const std::size_t untimed =
      std::size_t(std::find_if(queue.begin(), queue.end(),
                               [&](const Job& job) { return studies[job.study]->timed; }) -
                  queue.begin());
  // The machine's speed against the expected costs, from the runs done here: their wall
  // seconds over their expected seconds.
  double expected_total = 0.0, expected_done = 0.0, ran_expected = 0.0, ran_seconds = 0.0;
  double timed_total = 0.0;  // of the timed batch, which runs one at a time
  for (const Job& job : queue)
    (studies[job.study]->timed ? timed_total : expected_total) += expected[run_name(job)];
  if (options.progress)
    options.progress(fmt::format(
        "expected: {} runs, ~{:.0f} s at {} at once, the {} of timed studies after them one at "
        "a time ({} without a recorded cost, counted at the mean of the rest; costs from {})",
        queue.size(), expected_total / double(jobs) + timed_total, jobs, queue.size() - untimed,
        unknown,
        options.cache.empty()
            ? detail::ExpectedCosts::baseline_source()
            : "the cache's last runs, else " + detail::ExpectedCosts::baseline_source()));
  // Runs share the cores: each takes one thread when several run at once (results do not
  // depend on the thread count), unless its study sets --threads itself.
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  std::size_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  // An error outside a run (the cache cannot be written, say) stops the workers and is thrown
  // once they have joined: never std::terminate from a thread.
  std::exception_ptr worker_error;
  const auto run_one = [&](std::size_t q) {
    const Study& study = *studies[queue[q].study];
    RunRecord& run = results[queue[q].study].runs[queue[q].run];
    std::map<std::string, std::string> params = run.params;
    if ((jobs > 1 || study.timed) && !params.contains("threads")) params["threads"] = "1";
    const std::filesystem::path cached =
        options.cache.empty() ? std::filesystem::path()
                              : options.cache / (cache_key(study.scene, run.params) + ".json");
    bool loaded = false;
    if (!cached.empty() && !study.timed && std::filesystem::exists(cached)) {
      std::ifstream in(cached, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      json summary = cached_summary(text.str(), build_identity(),
                                    options.profiles && !study.profile_fields.empty());
      if (!summary.is_null()) {  // else unreadable, tampered or stale: redo the run
        run.summary = std::move(summary);
        loaded = run.from_cache = true;
      }
    }
    if (!loaded) {
      try {
        // The summary records what ran, the harness's thread count included (results do
        // not depend on it; the study's own parameters are the run record's "params").
        run.summary = execute(study, params, options.profiles);
      } catch (const std::exception& e) {
        run.summary = json{{"failed", e.what()}};
      }
      if (!cached.empty())
        write_text_atomically(
            cached, cache_entry(build_identity(), study.scene, run.params, run.summary).dump());
    }
    std::lock_guard lock(report_mutex);
    ++done;
    if (study.timed)
      timed_total -= expected[run_name(queue[q])];  // what the timed batch has left
    else
      expected_done += expected[run_name(queue[q])];
    if (!loaded && !run.failed()) {
      const double seconds = run.summary.value("wall_seconds", 0.0);
      ran_expected += expected[run_name(queue[q])];
      ran_seconds += seconds;
      costs.record(run_name(queue[q]), seconds);
      costs.save();
    }
    if (options.progress) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      // The expected seconds still to run (those running now included), at this machine's
      // speed, shared by the runs at once.
      const double speed = ran_expected > 0 ? ran_seconds / ran_expected : 1.0;
      const double left =
          speed * ((expected_total - expected_done) / double(jobs) + std::max(0.0, timed_total));
      options.progress(fmt::format(
          "[{}/{}] {} {}: {}{}; {:.0f} s elapsed, ~{:.0f} s left", done, queue.size(), study.name,
          labels_text(run),
          run.failed() ? "FAILED " + run.summary["failed"].get<std::string>()
                       : fmt::format("{:.2f} s", run.summary.value("wall_seconds", 0.0)),
          run.from_cache ? " (cached)" : "", elapsed, left));
    }
  };
  std::size_t last = untimed;  // the runs [next, last) are handed out
  const auto worker = [&] {
    for (std::size_t q = next++; q < last; q = next++) {
      try {
        run_one(q);
      } catch (...) {
        std::lock_guard lock(report_mutex);
        if (!worker_error) worker_error = std::current_exception();
        next = queue.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < jobs; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  // Then the timed runs, one at a time on this thread alone.
  if (!worker_error) {
    next = untimed;
    last = queue.size();
    worker();
  }
  if (worker_error) std::rethrow_exception(worker_error);
  for (StudyResult& r : results) {
    r.checks = judge(*r.study, r.runs);
    r.passed =
        std::all_of(r.checks.begin(), r.checks.end(), [](const auto& c) { return c.passed; });
    for (const RunRecord& run : r.runs) r.wall_seconds += run.summary.value("wall_seconds", 0.0);
  }
  return results;
}

std::string run_command(const std::string& scene,
                        const std::map<std::string, std::string>& params) {
  std::string s = "multigrain run " + scene;
  for (const auto& [k, v] : params) s += " --" + k + " " + v;
  return s;
}

json to_json(const std::vector<StudyResult>& results, const VerifyOptions& options) {
  json out;
  out["set"] = options.set;
  out["only"] = options.only;
  out["build"] = build_identity();
  // Where and from what these results came: a reader of the report needs the commit, the
  // compiler and its flags, the machine and the date (timing and host fields, not results).
  const BuildInfo& info = build_info();
  out["code"] = {{"version", info.version}, {"commit", info.commit}, {"flags", info.flags}};
  std::array<char, 256> host{};
  out["host"] = gethostname(host.data(), host.size() - 1) == 0 ? std::string(host.data()) : "";
  out["cores"] = std::thread::hardware_concurrency();
  out["date"] = fmt::format("{:%Y-%m-%d %H:%M:%S} UTC", fmt::gmtime(std::time(nullptr)));
  bool all = true;
  json studies = json::array();
  for (const StudyResult& r : results) {
    const Study& s = *r.study;
    all = all && r.passed;
    json j;
    j["name"] = s.name;
    j["scene"] = s.scene;
    j["summary"] = s.summary;
    j["set"] = s.set;
    j["params"] = s.params;
    j["resolution"] = s.resolution;
    j["resolved_dims"] = s.resolved_dims;
    j["profile_fields"] = s.profile_fields;
    j["resolution_inverted"] = s.resolution_inverted;
    j["profile_where"] = s.profile_where;
    j["timed"] = s.timed;
    j["peers"] = json::array();
    for (const PeerReference& p : s.peers)
      j["peers"].push_back({{"code", p.code},
                            {"field", p.field},
                            {"norm", p.norm},
                            {"value", p.value},
                            {"source", p.source},
                            {"where", p.where}});
    j["axes"] = json::array();
    for (const Axis& a : s.axes) {
      json labels = json::array();
      for (const Variant& v : a.values) labels.push_back(v.label);
      j["axes"].push_back({{"name", a.name}, {"values", labels}});
    }
    j["passed"] = r.passed;
    j["wall_seconds"] = r.wall_seconds;
    j["command"] = fmt::format("multigrain verify --set {} --only '^{}$'", s.set, s.name);
    j["runs"] = json::array();
    for (const RunRecord& run : r.runs) {
      json jr;
      jr["labels"] = run.labels;
      jr["params"] = run.params;
      jr["command"] = run_command(s.scene, run.params);
      jr["from_cache"] = run.from_cache;
      if (!run.failed() && !s.resolution.empty()) jr["resolution"] = resolution_of(s, run);
      jr["summary"] = run.summary;
      j["runs"].push_back(jr);
    }
    j["checks"] = json::array();
    for (const CheckResult& c : r.checks) {
      json jc;
      const Check& k = *c.check;
      static const char* kinds[] = {
          "bound",      "at_least",    "order",         "conservation", "same_across_runs",
          "list_bound", "same_fields", "list_at_least", "fronts",       "offset",
          "sane"};
      jc["kind"] = kinds[int(k.kind)];
      jc["description"] = describe(k);
      jc["field"] = k.field;
      jc["norm"] = k.norm;
      jc["expected"] = k.value;
      jc["tolerance"] = k.tolerance;
      jc["where"] = k.where;
      if (!k.items.empty()) jc["items"] = k.items;
      jc["reason"] = k.reason;
      jc["group"] = c.group;
      jc["measured"] = std::isfinite(c.measured) ? json(c.measured) : json(nullptr);
      if (k.kind == CheckKind::kOrder) {
        jc["uncertainty"] = c.uncertainty;
        jc["one_sided"] = k.one_sided;
      }
      // measured / bound (bound / measured for a lower bound, |order - expected| / half-width
      // for an order): what the report shows beside every verdict.
      jc["bound_use"] = std::isfinite(c.use) ? json(c.use) : json(nullptr);
      if (!k.tight_reason.empty()) jc["tight_reason"] = k.tight_reason;
      // "met": the check's own verdict; "passed" counts a known failure that still fails.
      jc["met"] = c.met;
      if (!k.known_failure.empty()) jc["known_failure"] = k.known_failure;
      jc["passed"] = c.passed;
      jc["detail"] = c.detail;
      j["checks"].push_back(jc);
    }
    studies.push_back(j);
  }
  out["passed"] = all;
  out["studies"] = studies;
  return out;
}

}  // namespace multigrain::studies
