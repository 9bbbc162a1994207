#include "evaluation/report/feasibility.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace vl {
namespace {

RunResult RealtimeRun(int cores, double slowdown, int repeat,
                      double live_median, double poses_per_s) {
  RunResult run;
  run.id = "street_c" + std::to_string(cores) + "_x" +
           FormatThreshold(slowdown) + "_r" + std::to_string(repeat);
  run.dataset = "street";
  run.query = "same-day";
  run.status = RunStatus::kOk;
  run.settings.cores = cores;
  run.settings.mode = "realtime";
  run.settings.slowdown = slowdown;
  run.settings.repeat = repeat;
  LiveSummary live;
  live.position_m.median = live_median;
  live.position_m.p95 = 0.2;
  live.age_ms.median = 100;
  live.availability = 0.9;
  run.live = live;
  TimingSummary timing;
  timing.realtime = true;
  timing.slowdown = slowdown;
  timing.device_poses_per_s = poses_per_s;
  timing.late_matches = 10;
  timing.late_matches_discarded = 1;
  run.timing = timing;
  return run;
}

TEST(FeasibilityTest, RepeatsOfASettingAreOneRowWithTheirSpread) {
  RunResult offline = RealtimeRun(2, 1, 0, 0.01, 30);
  offline.settings.mode = "offline";
  offline.id = "offline";
  RunResult failed = RealtimeRun(2, 1, 1, 9, 1);
  failed.status = RunStatus::kFailed;
  ScenarioResult results;
  results.runs = {RealtimeRun(2, 10, 0, 0.3, 8),
                  RealtimeRun(2, 10, 1, 0.5, 6),
                  RealtimeRun(1, 10, 0, 0.9, 3),
                  RealtimeRun(2, 10, 2, 0.4, 9),
                  RealtimeRun(2, 1, 0, 0.04, 29.5),
                  offline,
                  failed};
  const std::vector<FeasibilitySetting> settings = FeasibilitySettings(results);
  ASSERT_EQ(settings.size(), 3u);  // c2 x1, c2 x10, c1 x10.
  EXPECT_EQ(settings[0].settings.cores, 2);
  EXPECT_EQ(settings[0].settings.slowdown, 1.0);
  EXPECT_EQ(settings[0].repeats.size(), 1u);  // The failed repeat is left out.
  EXPECT_EQ(settings[1].Line(), "mf0-all c2");
  EXPECT_EQ(settings[1].settings.slowdown, 10.0);
  EXPECT_EQ(settings[1].repeats.size(), 3u);
  EXPECT_EQ(settings[2].Line(), "mf0-all c1");

  const MetricTable metrics = RunMetricTable(ErrorMetricsOptions());
  const ReportTable table = FeasibilityTable(settings, metrics);
  ASSERT_EQ(table.rows.size(), 3u);
  const auto cell = [&](int row, const std::string& column) {
    const auto it = std::find(table.header.begin(), table.header.end(), column);
    EXPECT_NE(it, table.header.end()) << column;
    return table.rows[row][it - table.header.begin()];
  };
  EXPECT_EQ(cell(1, "repeats"), "3");
  EXPECT_EQ(cell(1, "slowdown"), "10");
  EXPECT_EQ(cell(1, "live median m"), "0.400");
  EXPECT_EQ(cell(1, "live median m min"), "0.300");
  EXPECT_EQ(cell(1, "live median m max"), "0.500");
  EXPECT_EQ(cell(1, "device poses/s"), "8.0");
  EXPECT_EQ(cell(1, "late matches lost"), "0.100");
  EXPECT_EQ(cell(1, "median m"), "–");  // No per-frame errors in these runs.
}

}  // namespace
}  // namespace vl
