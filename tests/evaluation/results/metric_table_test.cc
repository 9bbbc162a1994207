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
                          "jitter_median_deg"}) {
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
}

TEST(MetricTableTest, ErrorsAreUpperBoundsAndFractionsLower) {
  for (const MetricDefinition& m : RunMetricTable(ErrorMetricsOptions())) {
    SCOPED_TRACE(m.key);
    EXPECT_EQ(m.bound, m.unit == MetricUnit::kFraction ? MetricBound::kLower
                                                       : MetricBound::kUpper);
    EXPECT_FALSE(m.label.empty());
    EXPECT_TRUE(m.value);
  }
  EXPECT_EQ(UnitDescription(MetricUnit::kFraction), "a fraction in [0, 1]");
}

}  // namespace
}  // namespace vl
