// What each run of a study is expected to cost (see expected_costs.hpp).
#include "expected_costs.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "multigrain/common/atomic_file.hpp"

namespace multigrain::studies::detail {

extern const char* const kExpectedCostsBaseline;  // generated from expected_costs.json

namespace {

using nlohmann::json;

/// The finite, non-negative numbers of `object`'s member `runs` (anything else is skipped).
std::map<std::string, double> costs_of(const json& object) {
  std::map<std::string, double> out;
  if (!object.is_object()) return out;
  const auto runs = object.find("runs");
  if (runs == object.end() || !runs->is_object()) return out;
  for (const auto& [name, value] : runs->items())
    if (value.is_number() && std::isfinite(value.get<double>()) && value.get<double>() >= 0)
      out[name] = value.get<double>();
  return out;
}

const json& baseline_json() {
  static const json parsed = json::parse(kExpectedCostsBaseline, nullptr, false);
  return parsed;
}

const std::map<std::string, double>& baseline() {
  static const std::map<std::string, double> costs = costs_of(baseline_json());
  return costs;
}

}  // namespace

ExpectedCosts::ExpectedCosts(const std::filesystem::path& cache) {
  if (cache.empty()) return;
  // Hidden, beside the entries: not one of them (a script that reads *.json reads runs only).
  file_ = cache / ".expected-costs.json";
  std::ifstream in(file_, std::ios::binary);
  if (!in) return;
  std::ostringstream text;
  text << in.rdbuf();
  measured_ = costs_of(json::parse(text.str(), nullptr, false));
}

std::optional<double> ExpectedCosts::of(const std::string& run) const {
  if (const auto it = measured_.find(run); it != measured_.end()) return it->second;
  if (const auto it = baseline().find(run); it != baseline().end()) return it->second;
  return std::nullopt;
}

void ExpectedCosts::record(const std::string& run, double seconds) {
  if (std::isfinite(seconds) && seconds >= 0) measured_[run] = seconds;
}

void ExpectedCosts::save() const {
  if (file_.empty()) return;
  write_text_atomically(file_, json{{"runs", measured_}}.dump(1) + "\n");
}

std::string ExpectedCosts::baseline_source() {
  const json& b = baseline_json();
  return b.is_object() && b.contains("measured") && b["measured"].is_string()
             ? b["measured"].get<std::string>()
             : "no baseline";
}

}  // namespace multigrain::studies::detail
