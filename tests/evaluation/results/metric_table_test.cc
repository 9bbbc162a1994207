#include "evaluation/results/metric_table.h"

#include <set>

#include <gtest/gtest.h>

namespace vl {
namespace {

TEST(MetricTableTest, ThresholdAndBinEntriesFollowTheScoringOptions) {
  const MetricTable defaults = RunMetricTable(ErrorMetricsOptions());
  for (const char* key : {"median_m",
                          "p68_m",
                          "p90_m",
                          "p95_m",
                          "max_m",
                          "rmse_m",
                          "rotation_median_deg",
                          "rotation_p95_deg",
                          "coverage",
                          "within_0_25m",
                          "within_0_5m",
                          "within_1m",
                          "within_5m",
                          "bin_0_25m_2deg",
                          "bin_0_5m_5deg",
                          "bin_5m_10deg",
                          "raw_median_m",
                          "raw_p95_m",
                          "peer_median_ratio",
                          "peer_time_ratio",
                          "rpe_median_m",
                          "rpe_m_per_m",
                          "rpe_deg_per_m",
                          "rpe_m_per_s",
                          "rpe_deg_per_s",
                          "jitter_median_m",
                          "jitter_p95_m",
                          "jitter_median_deg",
                          "live_median_m",
                          "live_p95_m",
                          "availability",
                          "age_median_ms",
                          "age_p95_ms",
                          "device_poses_per_s",
                          "latency_median_ms",
                          "late_matches_lost"}) {
    EXPECT_NE(FindMetric(defaults, key), nullptr) << key;
  }
  EXPECT_EQ(FindMetric(defaults, "within_0_25m")->label, "within 0.25m");
  EXPECT_EQ(FindMetric(defaults, "bin_5m_10deg")->label, "5m/10deg");
  std::set<std::string> keys;
  for (const MetricDefinition& m : defaults) {
    EXPECT_TRUE(keys.insert(m.key).second) << "duplicate key " << m.key;
  }

  ErrorMetricsOptions options;
  options.position_thresholds_m = {0.1, 2.5};
  options.bins = {{1.0, 3.0}};
  const MetricTable custom = RunMetricTable(options);
  EXPECT_EQ(FindMetric(custom, "within_0_25m"), nullptr);
  EXPECT_EQ(FindMetric(custom, "bin_0_25m_2deg"), nullptr);
  const MetricDefinition* within = FindMetric(custom, "within_2_5m");
  const MetricDefinition* bin = FindMetric(custom, "bin_1m_3deg");
  ASSERT_TRUE(within && bin);
  EXPECT_EQ(within->label, "within 2.5m");
  EXPECT_EQ(bin->label, "1m/3deg");
  EXPECT_EQ(within->bound, MetricBound::kLower);
  // The accessors read the fractions of those very thresholds and bins.
  RunResult run;
  run.errors = ErrorSummary();
  run.errors->within = {{0.1, 0.25}, {2.5, 0.75}};
  run.errors->bins = {{{1.0, 3.0}, 0.5}};
  EXPECT_EQ(within->value(run).value(), 0.75);
  EXPECT_EQ(bin->value(run).value(), 0.5);
  EXPECT_FALSE(FindMetric(defaults, "within_0_25m")->value(run));
  EXPECT_FALSE(FindMetric(defaults, "median_m")->value(RunResult()));
  // RPE and jitter come from the errors' motion, absent in older results.
  EXPECT_FALSE(FindMetric(defaults, "rpe_m_per_m")->value(run));
  run.errors->motion = MotionErrors();
  run.errors->motion->rpe_m_per_m = 0.02;
  EXPECT_EQ(FindMetric(defaults, "rpe_m_per_m")->value(run).value(), 0.02);
  // Drift per metre and jitter are runs-table columns, the rest only keys.
  EXPECT_TRUE(FindMetric(defaults, "rpe_m_per_m")->summary);
  EXPECT_TRUE(FindMetric(defaults, "jitter_median_m")->summary);
  EXPECT_FALSE(FindMetric(defaults, "rpe_m_per_s")->summary);
  // Real-time figures are absent offline.
  RunResult offline;
  offline.timing = TimingSummary();
  EXPECT_FALSE(FindMetric(defaults, "device_poses_per_s")->value(offline));
  EXPECT_FALSE(FindMetric(defaults, "availability")->value(offline));
  RunResult live = offline;
  live.timing->realtime = true;
  live.timing->late_matches = 20;
  live.timing->late_matches_discarded = 1;
  live.live = LiveSummary();
  live.live->availability = 0.97;
  EXPECT_EQ(FindMetric(defaults, "availability")->value(live).value(), 0.97);
  EXPECT_EQ(FindMetric(defaults, "late_matches_lost")->value(live).value(),
            0.05);
}

TEST(MetricTableTest, ErrorsAreUpperBoundsAndFractionsLower) {
  for (const MetricDefinition& m : RunMetricTable(ErrorMetricsOptions())) {
    SCOPED_TRACE(m.key);
    // Fractions of frames and pose rates are at least their bound; errors,
    // drift, times and the fraction of matches lost at most.
    const bool lower = (m.unit == MetricUnit::kFraction ||
                        m.unit == MetricUnit::kPosesPerSecond) &&
                       m.key != "late_matches_lost";
    EXPECT_EQ(m.bound, lower ? MetricBound::kLower : MetricBound::kUpper);
    EXPECT_FALSE(m.label.empty());
    EXPECT_TRUE(m.value);
  }
  EXPECT_EQ(UnitDescription(MetricUnit::kFraction), "a fraction in [0, 1]");
}

// The repeats of a real-time setting are one group; their spread skips a
// repeat without the figure.
TEST(MetricTableTest, RepeatGroupsAndTheirSpread) {
  std::vector<RunResult> runs(5);
  const double availability[] = {0.9, 0.5, 0.7, 0.2, 0.0};
  for (int i = 0; i < 5; ++i) {
    runs[i].dataset = "street";
    runs[i].query = "same-day";
    runs[i].settings.mode = "realtime";
    runs[i].settings.slowdown = 10;
    runs[i].settings.repeat = i;
    runs[i].live = LiveSummary();
    runs[i].live->availability = availability[i];
  }
  runs[3].settings.cores = 1;  // Another setting.
  runs[4].query = "different-day";
  runs[4].live.reset();
  std::vector<const RunResult*> pointers;
  for (const RunResult& run : runs) pointers.push_back(&run);
  const auto groups = RepeatGroups(pointers);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0],
            (std::vector<const RunResult*>{&runs[0], &runs[1], &runs[2]}));
  EXPECT_EQ(groups[1], (std::vector<const RunResult*>{&runs[3]}));
  const MetricTable table = RunMetricTable(ErrorMetricsOptions());
  const MetricDefinition& metric = *FindMetric(table, "availability");
  const std::optional<Spread> spread = SpreadOf(metric, groups[0]);
  ASSERT_TRUE(spread);
  EXPECT_DOUBLE_EQ(spread->min, 0.5);
  EXPECT_DOUBLE_EQ(spread->median, 0.7);
  EXPECT_DOUBLE_EQ(spread->max, 0.9);
  EXPECT_FALSE(SpreadOf(metric, groups[2]));
}

}  // namespace
}  // namespace vl
