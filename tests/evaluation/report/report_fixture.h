#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "evaluation/bench/runner.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/report/report.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "tests/evaluation/bench/fake_bench.h"

namespace vl::testing {

// How many times `needle` occurs in `text` (overlapping occurrences count).
inline int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto p = text.find(needle); p != std::string::npos;
       p = text.find(needle, p + 1)) {
    ++n;
  }
  return n;
}

// Fabricated results (the fake tools of tests/evaluation/bench) and a baseline
// whose medians are 0.05 m larger, in a fresh folder.
class ReportFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    if (FindTool("gnuplot", "").empty()) {
      GTEST_SKIP() << "gnuplot is not installed (Debian gnuplot-nox)";
    }
    dir_ = FreshDir("report");
    WriteText(dir_ / "fake.yaml", FakeScenario());
    BenchOptions options;
    options.out_dir = dir_ / "out";
    options.tools_dir = FakeToolsDir();
    results_ = RunScenario(ReadScenario(dir_ / "fake.yaml"), options);
    ScenarioResult baseline = results_;
    for (RunResult& run : baseline.runs) run.errors->position_m.median += 0.05;
    baseline_ = dir_ / "baseline.json";
    WriteScenarioResult(baseline_, baseline);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  ReportOutput Render() {
    ReportOptions options;
    options.baseline = baseline_;
    return WriteReport(results_, dir_ / "out", options);
  }

  std::filesystem::path dir_, baseline_;
  ScenarioResult results_;
};

}  // namespace vl::testing
