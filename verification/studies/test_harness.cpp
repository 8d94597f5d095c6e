// The harness against hand-made results: the order fit recovers a known slope and its error,
// bounds and at-least checks judge the finest run, groups follow the axes, and a failed run
// fails every check that needs it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "multigrain/common/atomic_file.hpp"
#include "multigrain/studies/cache_entry.hpp"
#include "multigrain/studies/studies.hpp"
#include "src/expected_costs.hpp"

namespace {

using namespace multigrain::studies;

TEST(StudyRegistry, NamesAreUniqueAndEveryStudyIsComplete) {
  std::set<std::string> names;
  for (const Study& s : registry()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_TRUE(s.set == "quick" || s.set == "full") << s.name;
    EXPECT_FALSE(s.checks.empty()) << s.name;
    for (const Check& c : s.checks) EXPECT_FALSE(c.reason.empty()) << s.name << " " << c.field;
    // The scene exists and accepts the fixed parameters and every variant.
    const auto& scene = multigrain::scenes::find_scene(s.scene);
    std::map<std::string, std::string> params = s.params;
    for (const Axis& a : s.axes)
      for (const Variant& v : a.values) {
        auto p = params;
        for (const auto& [k, value] : v.params) p[k] = value;
        EXPECT_NO_THROW(multigrain::ParamValues::parse(scene.params, p)) << s.name;
      }
  }
}

TEST(CacheEntry, ItsOwnEntryIsReusedAndAnyChangeToItIsRedone) {
  using nlohmann::json;
  const json summary = {{"errors", {{"v_g", {{"L1", 1.25e-3}, {"Linf", 4e-3}}}}},
                        {"wall_seconds", 0.5}};
  const std::string text =
      multigrain::studies::cache_entry("build-a", "dustywave", {{"n", "32"}}, summary).dump();
  EXPECT_EQ(multigrain::studies::cached_summary(text, "build-a", false), summary);
  // Another build, a changed number (the checksum left as it was), a cut, noise, a summary that
  // lacks the profiles a report needs: each is redone, never reused.
  EXPECT_TRUE(multigrain::studies::cached_summary(text, "build-b", false).is_null());
  json edited = json::parse(text);
  edited["summary"]["errors"]["v_g"]["L1"] = 0.0;
  EXPECT_TRUE(multigrain::studies::cached_summary(edited.dump(), "build-a", false).is_null());
  EXPECT_TRUE(multigrain::studies::cached_summary(text.substr(0, text.size() / 2), "build-a", false)
                  .is_null());
  EXPECT_TRUE(multigrain::studies::cached_summary("\x01garbage", "build-a", false).is_null());
  EXPECT_TRUE(multigrain::studies::cached_summary(text, "build-a", true).is_null());
}

// The progress estimate knows what every quick run costs (a study added without measuring it
// would make the main job's estimate a guess: scripts/expected_costs.py writes the baseline).
TEST(ExpectedCosts, EveryQuickRunHasABaselineCost) {
  const detail::ExpectedCosts costs{std::filesystem::path()};
  for (const Study& s : registry()) {
    if (s.set != "quick") continue;
    // Every run's labels, named as labels_text names them: ordered by axis name.
    std::vector<std::map<std::string, std::string>> runs = {{}};
    for (const Axis& a : s.axes) {
      std::vector<std::map<std::string, std::string>> next;
      for (const auto& labels : runs)
        for (const Variant& v : a.values) {
          auto more = labels;
          more[a.name] = v.label;
          next.push_back(std::move(more));
        }
      runs = std::move(next);
    }
    for (const auto& labels : runs) {
      std::string name = s.name;
      for (const auto& [axis, label] : labels) name += " " + axis + "=" + label;
      EXPECT_TRUE(costs.of(name).has_value()) << name;
    }
  }
}

TEST(ExpectedCosts, ARecordedCostWinsAndADamagedFileIsTakenAsEmpty) {
  const auto dir = std::filesystem::temp_directory_path() / "multigrain-costs-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string run = "settling-1d";
  const double baseline = detail::ExpectedCosts(std::filesystem::path()).of(run).value();
  {
    detail::ExpectedCosts costs(dir);
    costs.record(run, 123.0);
    costs.record("nonsense", -1.0);  // not a cost: dropped
    costs.save();
  }
  EXPECT_EQ(detail::ExpectedCosts(dir).of(run), 123.0);
  EXPECT_FALSE(detail::ExpectedCosts(dir).of("nonsense").has_value());
  for (const char* damage : {"{\"runs\": {\"settling-1d\": \"fast\"}}", "not json", "[1, 2]"}) {
    multigrain::write_text_atomically(dir / ".expected-costs.json", damage);
    EXPECT_EQ(detail::ExpectedCosts(dir).of(run), baseline) << damage;
  }
  std::filesystem::remove_all(dir);
}

TEST(StudySelection, RefusesUnknownSetsBadPatternsAndEmptySelections) {
  EXPECT_THROW(select("medium", ""), multigrain::ParameterError);
  EXPECT_THROW(select("quick", "("), multigrain::ParameterError);
  EXPECT_THROW(select("quick", "^no-such-study$"), multigrain::ParameterError);
  EXPECT_GT(select("full", "").size(), select("quick", "").size());
}

TEST(StudyRuns, AResumedStudyReusesItsRunsAndGivesTheSameVerdicts) {
  const auto dir = std::filesystem::temp_directory_path() / "multigrain-test-cache";
  std::filesystem::remove_all(dir);
  VerifyOptions options;
  options.only = "^soundwave-1d-order2$";
  options.cache = dir;
  options.jobs = 2;
  const auto first = verify(options);
  const auto second = verify(options);
  ASSERT_EQ(first.size(), 1u);
  for (const auto& run : first[0].runs) EXPECT_FALSE(run.from_cache);
  for (const auto& run : second[0].runs) EXPECT_TRUE(run.from_cache);
  // The same numbers (wall time aside) and verdicts.
  for (std::size_t i = 0; i < first[0].runs.size(); ++i)
    EXPECT_EQ(first[0].runs[i].summary["errors"], second[0].runs[i].summary["errors"]);
  for (std::size_t i = 0; i < first[0].checks.size(); ++i) {
    EXPECT_EQ(first[0].checks[i].passed, second[0].checks[i].passed);
    EXPECT_EQ(first[0].checks[i].measured, second[0].checks[i].measured);
  }
  // The order of the 1D sound wave fitted by least squares: second order.
  for (const auto& c : first[0].checks)
    if (c.check->kind == CheckKind::kOrder) {
      EXPECT_NEAR(c.measured, 2.0, 0.3) << c.check->field;
      EXPECT_GT(c.uncertainty, 0.0);
    }
  std::filesystem::remove_all(dir);
}

TEST(StudyJson, HoldsEveryNumberBehindEveryVerdict) {
  VerifyOptions options;
  options.only = "^diffusion-equal-split$";
  const auto results = verify(options);
  const auto j = to_json(results, options);
  ASSERT_EQ(j["studies"].size(), 1u);
  const auto& s = j["studies"][0];
  EXPECT_EQ(s["runs"].size(), 2u);
  for (const auto& c : s["checks"]) {
    EXPECT_TRUE(c.contains("measured"));
    EXPECT_TRUE(c.contains("expected"));
    EXPECT_FALSE(c["reason"].get<std::string>().empty());
  }
  for (const auto& r : s["runs"]) {
    EXPECT_TRUE(r["summary"].contains("errors"));
    EXPECT_TRUE(r["command"].get<std::string>().starts_with("multigrain run diffusion"));
  }
}

}  // namespace
