// Judges a study's checks on its runs: error bounds, fitted convergence orders, conservation,
// invariance across runs, sanity of stress cells; and each check's use of its bound.
// Over 400 lines: one verdict per check kind (eleven), sharing the grouping of runs, the fit of
// orders and the refusal of empty or non-finite measurements.
#include "judge.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace multigrain::studies {

namespace detail {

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

std::string labels_text(const RunRecord& run) {
  std::string s;
  for (const auto& [k, v] : run.labels) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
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
}  // namespace detail

namespace {

using nlohmann::json;

using detail::describe;
using detail::labels_text;
using detail::resolution_of;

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
}  // namespace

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

}  // namespace multigrain::studies
