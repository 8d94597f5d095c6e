// Runs studies (in parallel across runs, resuming from a cache of finished runs) and judges
// their checks: error bounds, fitted convergence orders, conservation, invariance.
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
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/common/build_info.hpp"
#include "multigrain/studies/cache_entry.hpp"
#include "multigrain/studies/studies.hpp"

namespace multigrain::studies {
namespace {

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

bool matches(const RunRecord& run, const std::map<std::string, std::string>& where) {
  for (const auto& [axis_name, label] : where) {
    const auto it = run.labels.find(axis_name);
    if (it == run.labels.end() || it->second != label) return false;
  }
  return true;
}

/// Runs grouped by every label but the resolution axis's, in registry order.
std::vector<std::pair<std::string, std::vector<const RunRecord*>>> groups(
    const Study& study, const std::vector<RunRecord>& runs, const Check& check) {
  std::vector<std::pair<std::string, std::vector<const RunRecord*>>> out;
  for (const RunRecord& run : runs) {
    if (!matches(run, check.where)) continue;
    // The invariance checks compare every selected run with every other: one group.
    const bool across =
        check.kind == CheckKind::kSameAcrossRuns || check.kind == CheckKind::kSameFields;
    std::string key;
    for (const Axis& a : study.axes)
      if (a.name != study.resolution && !across)
        key += (key.empty() ? "" : " ") + a.name + "=" + run.labels.at(a.name);
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& g) { return g.first == key; });
    if (it == out.end()) {
      out.push_back({key, {}});
      it = out.end() - 1;
    }
    it->second.push_back(&run);
  }
  return out;
}

/// The resolution of a run: N^(1/nu) along "n", else the numeric value of the axis parameter.
double resolution_of(const Study& study, const RunRecord& run) {
  if (study.resolution == "n") {
    const double particles = run.summary.at("particles").get<double>();
    const int nu = study.resolved_dims > 0 ? study.resolved_dims : run.summary.at("dim").get<int>();
    return std::pow(particles, 1.0 / nu);
  }
  const Axis& a = *std::find_if(study.axes.begin(), study.axes.end(),
                                [&](const Axis& x) { return x.name == study.resolution; });
  const std::string& label = run.labels.at(a.name);
  for (const Variant& v : a.values)
    if (v.label == label) {
      const double value = std::stod(v.params.begin()->second);
      return study.resolution_inverted ? 1.0 / value : value;
    }
  return NAN;
}

/// The error norm of a field in a run's summary; NaN where the run failed or has no such field.
double error_of(const RunRecord& run, const std::string& field, const std::string& norm) {
  if (run.failed() || !run.summary["errors"].contains(field)) return NAN;
  const json& value = run.summary["errors"][field][norm];
  return value.is_number() ? value.get<double>() : NAN;
}

double conservation_of(const RunRecord& run, const std::string& quantity) {
  if (run.failed()) return NAN;
  const json& c = run.summary["conservation"];
  if (quantity == "dust_mass") {
    double worst = 0.0;
    for (const json& d : c["dust_mass"]) worst = std::max(worst, d.get<double>());
    return worst;
  }
  return c[quantity].is_number() ? c[quantity].get<double>() : NAN;
}

std::string labels_text(const RunRecord& run) {
  std::string s;
  for (const auto& [k, v] : run.labels) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

/// Why a run breaks what every stress cell must keep ("" if it keeps it): it failed, an error
/// norm is not finite (a NaN in the state), an eps_j < 0 or a total >= 1.
std::string insane(const RunRecord& run) {
  if (run.failed()) return "failed: " + run.summary["failed"].get<std::string>();
  if (!run.summary.contains("errors") || run.summary["errors"].empty()) return "no errors";
  for (const auto& [field, norms] : run.summary["errors"].items())
    for (const char* norm : {"L1", "L2", "Linf"})
      if (!norms.contains(norm) || !norms[norm].is_number() ||
          !std::isfinite(norms[norm].get<double>()))
        return fmt::format("{} {} is not finite", norm, field);
  if (run.summary.contains("dust_fractions")) {
    const json& f = run.summary["dust_fractions"];
    const double lowest = f["min_eps"].is_number() ? f["min_eps"].get<double>() : NAN;
    const double total = f["max_total"].is_number() ? f["max_total"].get<double>() : NAN;
    if (!std::isgreaterequal(lowest, 0.0))
      return fmt::format("min eps_j = {:.3g} (must be >= 0)", lowest);
    if (!std::isless(total, 1.0)) return fmt::format("max sum eps_j = {:.6g} (must be < 1)", total);
  }
  return "";
}

/// The finest run of a group (largest resolution); the only one without a resolution axis.
const RunRecord* finest(const Study& study, const std::vector<const RunRecord*>& group) {
  if (study.resolution.empty() || group.size() == 1) return group.back();
  const RunRecord* best = nullptr;
  for (const RunRecord* r : group)
    if (!r->failed() && (!best || resolution_of(study, *r) > resolution_of(study, *best))) best = r;
  return best ? best : group.back();
}

std::string describe(const Check& c) {
  switch (c.kind) {
    case CheckKind::kBound:
      return fmt::format("{} {} <= {:.3g}", c.norm, c.field, c.value);
    case CheckKind::kAtLeast:
      return fmt::format("{} {} >= {:.3g}", c.norm, c.field, c.value);
    case CheckKind::kOrder:
      return (c.one_sided ? fmt::format("order of {} {} >= {:g} - max({:g}, 2 sigma)", c.norm,
                                        c.field, c.value, c.tolerance)
                          : fmt::format("order of {} {} = {:g} +- max({:g}, 2 sigma)", c.norm,
                                        c.field, c.value, c.tolerance)) +
             (c.fit_from > 0 ? fmt::format(", fitted from resolution {:g}", c.fit_from) : "");
    case CheckKind::kSameFields:
      return fmt::format("{} particle by particle equal across runs to {:.1g}", c.field, c.value);
    case CheckKind::kFronts:
      return fmt::format(
          "every resolved front at every output: within {:g} of its fall once fallen >= {:g} "
          "spacings, else within {:g} spacing",
          c.value, c.fallen_spacings, c.tolerance);
    case CheckKind::kOffset:
      return fmt::format("{} lattice offset = brute-force lattice sum to {:.2g}", c.field, c.value);
    case CheckKind::kConservation:
      return fmt::format("{} drift <= {:.3g}", c.field, c.value);
    case CheckKind::kSane:
      return "every run finishes with finite errors, eps_j >= 0 and sum eps_j < 1";
    case CheckKind::kListBound:
    case CheckKind::kListAtLeast: {
      std::string which;
      for (int k : c.items) which += (which.empty() ? "" : ",") + std::to_string(k);
      return fmt::format("|{}{}| {} {:.3g}{}", c.field, which.empty() ? "" : "[" + which + "]",
                         c.kind == CheckKind::kListBound ? "<=" : ">=", c.value,
                         c.every_output ? " at every output" : "");
    }
    case CheckKind::kSameAcrossRuns:
      return c.value == 0
                 ? fmt::format("{} identical across runs", c.field.empty() ? "all errors" : c.field)
                 : fmt::format("{} norm of {} equal across runs to {:.1g}", c.norm, c.field,
                               c.value);
  }
  return "";
}

/// Least squares of log(error) against log(resolution): the order is minus the slope, with the
/// slope's standard error (0 with fewer than three points).
std::pair<double, double> fit_order(const std::vector<double>& resolution,
                                    const std::vector<double>& error) {
  const std::size_t n = resolution.size();
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::log(resolution[i]);
    y[i] = std::log(error[i]);
  }
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / double(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / double(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  const double slope = sxy / sxx;
  double residual = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (my + slope * (x[i] - mx));
    residual += r * r;
  }
  const double stderr_slope = n > 2 ? std::sqrt(residual / double(n - 2) / sxx) : 0.0;
  return {-slope, stderr_slope};
}

std::vector<CheckResult> judge_runs(const Study& study, const std::vector<RunRecord>& runs) {
  std::vector<CheckResult> out;
  for (const Check& check : study.checks) {
    const auto selected = groups(study, runs, check);
    if (selected.empty()) {
      out.push_back({&check, "", false, NAN, 0, "no run matches the check's selection"});
      continue;
    }
    for (const auto& [key, group] : selected) {
      CheckResult r{&check, key, false, NAN, 0.0, ""};
      switch (check.kind) {
        case CheckKind::kBound:
        case CheckKind::kAtLeast: {
          const RunRecord* run = finest(study, group);
          r.measured = error_of(*run, check.field, check.norm);
          r.passed = std::isfinite(r.measured) &&
                     (check.kind == CheckKind::kBound ? r.measured <= check.value
                                                      : r.measured >= check.value);
          r.detail = run->failed() ? run->summary["failed"].get<std::string>() : "";
          break;
        }
        case CheckKind::kListBound:
        case CheckKind::kListAtLeast: {
          const bool upper = check.kind == CheckKind::kListBound;
          const RunRecord* run = finest(study, group);
          r.measured = NAN;
          std::vector<const json*> moments;  // the outputs judged, the end last
          if (check.every_output && !run->failed() && run->summary.contains("outputs"))
            for (const json& o : run->summary["outputs"]) moments.push_back(&o);
          if (!run->failed()) moments.push_back(&run->summary);
          if (!moments.empty()) r.measured = upper ? 0.0 : INFINITY;
          std::size_t judged = 0;
          for (const json* moment : moments) {
            if (!moment->contains(check.field)) {
              r.measured = NAN;
              break;
            }
            const json& list = (*moment)[check.field];
            for (std::size_t k = 0; k < list.size(); ++k) {
              const bool wanted = check.items.empty() ||
                                  std::find(check.items.begin(), check.items.end(), int(k + 1)) !=
                                      check.items.end();
              if (!wanted) continue;
              const double value =
                  list[k].is_number() ? std::abs(list[k].get<double>()) : (upper ? INFINITY : 0.0);
              r.measured = upper ? std::max(r.measured, value) : std::min(r.measured, value);
              ++judged;
            }
          }
          if (judged == 0) r.measured = NAN;  // nothing judged is no pass
          r.passed = std::isfinite(r.measured) &&
                     (upper ? r.measured <= check.value : r.measured >= check.value);
          r.detail = run->failed() ? run->summary["failed"].get<std::string>()
                     : judged == 0 ? "no entry of the list to judge"
                                   : "";
          break;
        }
        case CheckKind::kFronts: {
          const RunRecord* run = finest(study, group);
          r.measured = NAN;
          if (run->failed()) {
            r.detail = run->summary["failed"].get<std::string>();
            break;
          }
          std::vector<const json*> moments;
          if (run->summary.contains("outputs"))
            for (const json& o : run->summary["outputs"]) moments.push_back(&o);
          moments.push_back(&run->summary);
          std::size_t judged = 0;
          double worst = 0.0;
          std::string where;
          for (const json* m : moments) {
            const json& o = *m;
            if (!o.contains("front_resolved") || !o.contains("front_rel_error") ||
                !o.contains("front_error_spacings") || !o.contains("front_fallen_spacings")) {
              worst = INFINITY;
              where = "a run summary without the front lists";
              break;
            }
            for (std::size_t j = 0; j < o["front_resolved"].size(); ++j) {
              if (!(o["front_resolved"][j].is_number() && o["front_resolved"][j].get<double>() > 0))
                continue;
              const auto number = [&](const char* name) {
                const json& v = o[name][j];
                return v.is_number() ? v.get<double>() : NAN;
              };
              const double fallen = number("front_fallen_spacings");
              const double ratio = std::isgreaterequal(fallen, check.fallen_spacings)
                                       ? std::abs(number("front_rel_error")) / check.value
                                       : std::abs(number("front_error_spacings")) / check.tolerance;
              ++judged;
              const double r_j = std::isfinite(ratio) ? ratio : INFINITY;
              if (r_j > worst) {
                worst = r_j;
                where = fmt::format("worst: species {} at t = {:.4g} (fallen {:.3g} spacings)",
                                    j + 1, o.value("t", o.value("t_end", 0.0)), fallen);
              }
            }
          }
          r.measured = judged > 0 ? worst : NAN;
          r.passed = std::isfinite(r.measured) && r.measured <= 1.0;
          r.detail = judged == 0 ? "no resolved front to judge" : where;
          break;
        }
        case CheckKind::kOrder: {
          std::vector<double> res, err;
          for (const RunRecord* run : group) {
            if (check.fit_from > 0 && !run->failed() && resolution_of(study, *run) < check.fit_from)
              continue;
            const double e = error_of(*run, check.field, check.norm);
            if (!(e > 0)) {
              r.detail = "a run failed or has no positive error";
              res.clear();
              break;
            }
            res.push_back(resolution_of(study, *run));
            err.push_back(e);
          }
          if (res.size() >= 2) {
            std::tie(r.measured, r.uncertainty) = fit_order(res, err);
            const double half_width = std::max(check.tolerance, 2.0 * r.uncertainty);
            r.passed = check.one_sided ? r.measured >= check.value - half_width
                                       : std::abs(r.measured - check.value) <= half_width;
            if (!r.passed && !check.one_sided && r.measured > check.value)
              r.detail = fmt::format(
                  "faster than expected ({:.3g} > {:g} + {:.3g}): a "
                  "pre-asymptotic range, or the expectation is wrong",
                  r.measured, check.value, half_width);
          }
          break;
        }
        case CheckKind::kOffset: {
          r.measured = 0.0;
          for (const RunRecord* run : group) {
            double d = INFINITY;
            if (!run->failed() && run->summary["errors"].contains(check.field)) {
              const json& e = run->summary["errors"][check.field];
              if (e.contains("offset_error") && e["offset_error"].is_number())
                d = e["offset_error"].get<double>();
              else
                r.detail = "the field has no independent lattice sum to compare its offset with";
            }
            r.measured = std::max(r.measured, d);
          }
          r.passed = std::isfinite(r.measured) && r.measured <= check.value;
          break;
        }
        case CheckKind::kSameFields: {
          r.measured = 0.0;
          const RunRecord& first = *group.front();
          const auto values = [&](const RunRecord& run) -> const json* {
            if (run.failed() || !run.summary.contains("fields") ||
                !run.summary["fields"].contains(check.field))
              return nullptr;
            return &run.summary["fields"][check.field];
          };
          const json* a = values(first);
          if (group.size() < 2) r.detail = "one run: nothing to compare";
          for (const RunRecord* run : group) {
            const json* b = values(*run);
            if (!a || !b || a->size() != b->size() || a->empty()) {
              r.measured = INFINITY;
              r.detail = "a run failed, lacks the field, or has another particle count";
              break;
            }
            double scale = 0.0, worst = 0.0;
            for (std::size_t i = 0; i < a->size(); ++i) {
              const double x = (*a)[i].get<double>(), y = (*b)[i].get<double>();
              scale = std::max(scale, std::abs(x));
              worst = std::max(worst, std::isfinite(x - y) ? std::abs(x - y) : INFINITY);
            }
            r.measured = std::max(r.measured, scale > 0 ? worst / scale : worst);
          }
          r.passed = group.size() >= 2 && std::isfinite(r.measured) && r.measured <= check.value;
          break;
        }
        case CheckKind::kSane: {
          // A stress cell: what must hold whatever the accuracy.
          r.measured = 0.0;
          for (const RunRecord* run : group) {
            const std::string why = insane(*run);
            if (why.empty()) continue;
            r.measured += 1;
            r.detail += (r.detail.empty() ? "" : "; ") + labels_text(*run) + ": " + why;
          }
          r.passed = r.measured == 0;
          break;
        }
        case CheckKind::kConservation: {
          r.measured = 0.0;
          bool all = true;
          for (const RunRecord* run : group) {
            const double d = conservation_of(*run, check.field);
            all = all && std::isfinite(d);
            r.measured = std::max(r.measured, std::isfinite(d) ? d : INFINITY);
          }
          r.passed = all && r.measured <= check.value;
          break;
        }
        case CheckKind::kSameAcrossRuns: {
          r.measured = 0.0;
          bool ok = true;
          const RunRecord& first = *group.front();
          if (group.size() < 2) {
            ok = false;
            r.detail = "one run: nothing to compare";
          }
          for (const RunRecord* run : group) {
            if (run->failed() || first.failed()) {
              ok = false;
              break;
            }
            if (check.field.empty()) {
              // Bit for bit: every error and conservation number.
              if (run->summary["errors"] != first.summary["errors"] ||
                  run->summary["conservation"] != first.summary["conservation"] ||
                  !run->summary.contains("state_digest") ||
                  run->summary["state_digest"] != first.summary["state_digest"]) {
                ok = false;
                r.measured = 1.0;
              }
              continue;
            }
            const double a = error_of(first, check.field, check.norm);
            const double b = error_of(*run, check.field, check.norm);
            const double rel = std::abs(a - b) / std::max(std::abs(a), 1e-300);
            r.measured = std::max(r.measured, std::isfinite(rel) ? rel : INFINITY);
          }
          r.passed = ok && r.measured <= check.value;
          break;
        }
      }
      r.use = bound_use(check, r.measured, r.uncertainty);
      // isgreater: a quiet comparison (use is NaN where it means nothing, and an ordered '>'
      // on NaN raises the invalid-operation flag that the debug tests trap).
      if (r.passed && std::isgreater(r.use, 0.9) && check.tight_reason.empty()) {
        r.passed = false;
        r.detail = fmt::format(
            "passes with {:.0f} % of its bound used and no written reason: a bound comes from an "
            "error model, not from the last measurement",
            100 * r.use);
      }
      r.met = r.passed;
      if (!check.known_failure.empty()) {
        r.passed = !r.met;
        r.detail =
            r.met ? "a KNOWN FAILURE THAT NOW PASSES: remove the mark (" + check.known_failure + ")"
                  : "known failure (" + check.known_failure + ")" +
                        (r.detail.empty() ? "" : "; " + r.detail);
      }
      out.push_back(r);
    }
  }
  return out;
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

std::vector<CheckResult> judge(const Study& study, const std::vector<RunRecord>& runs) {
  return judge_runs(study, runs);
}

double bound_use(const Check& check, double measured, double uncertainty) {
  if (!std::isfinite(measured)) return NAN;
  switch (check.kind) {
    case CheckKind::kBound:
    case CheckKind::kConservation:
    case CheckKind::kListBound:
    case CheckKind::kSameFields:
    case CheckKind::kOffset:
    case CheckKind::kSameAcrossRuns:
      if (check.value == 0.0) return NAN;  // bit for bit: no margin to speak of
      return measured / check.value;
    case CheckKind::kSane:
      return NAN;  // a count that must be zero: no margin to speak of
    case CheckKind::kFronts:
      return measured;  // already the worst front's share of its own bound
    case CheckKind::kAtLeast:
    case CheckKind::kListAtLeast:
      return measured > 0 ? check.value / measured : INFINITY;
    case CheckKind::kOrder: {
      const double half_width = std::max(check.tolerance, 2.0 * uncertainty);
      if (!(half_width > 0)) return NAN;
      const double off =
          check.one_sided ? check.value - measured : std::abs(measured - check.value);
      return std::max(0.0, off) / half_width;
    }
  }
  return NAN;
}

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
    r.checks = judge_runs(*r.study, r.runs);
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
