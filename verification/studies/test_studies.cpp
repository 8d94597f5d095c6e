// Every quick study as its own test (CTest label `verification`): the study's runs, judged by
// its own checks; a failed check prints what was expected, what was measured and why.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>

#include "multigrain/studies/studies.hpp"

namespace {

using multigrain::studies::CheckKind;

class QuickStudy : public ::testing::TestWithParam<std::string> {};

TEST_P(QuickStudy, MeetsItsExpectations) {
  multigrain::studies::VerifyOptions options;
  options.set = "quick";
  options.only = "^" + GetParam() + "$";
  options.jobs = 1;  // CTest runs the studies side by side
  const auto results = multigrain::studies::verify(options);
  ASSERT_EQ(results.size(), 1u);
  for (const auto& run : results[0].runs) EXPECT_FALSE(run.failed()) << run.summary.dump();
  for (const auto& c : results[0].checks) {
    std::printf(
        "%-6s %-14s %-8s %-30s measured %.4g%s\n", c.passed ? "ok" : "FAIL", c.check->field.c_str(),
        c.check->norm.c_str(), c.group.c_str(), c.measured,
        c.check->kind == CheckKind::kOrder ? (" +- " + std::to_string(c.uncertainty)).c_str() : "");
    EXPECT_TRUE(c.passed) << c.check->field << " " << c.check->norm << " [" << c.group
                          << "]: measured " << c.measured << ", expected " << c.check->value << " ("
                          << c.check->reason << ") " << c.detail;
  }
}

std::vector<std::string> quick_studies() {
  std::vector<std::string> names;
  for (const auto* s : multigrain::studies::select("quick", "")) names.push_back(s->name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Registry, QuickStudy, ::testing::ValuesIn(quick_studies()),
                         [](const ::testing::TestParamInfo<std::string>& study) {
                           std::string name = study.param;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
