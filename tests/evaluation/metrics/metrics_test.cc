#include "evaluation/metrics/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

StampedPose Pose(double t, double x, double y, double yaw_deg = 0.0) {
  StampedPose p;
  p.t = t;
  p.world_from_cam =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0,
                                                   Eigen::Vector3d::UnitZ())),
              Eigen::Vector3d(x, y, 1.5));
  return p;
}

// Ground truth along x at 10 Hz; the estimate is offset by known amounts.
Trajectory Line(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) t.push_back(Pose(0.1 * i, i, 0.0));
  return t;
}

TEST(MetricsTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(AssociationOptions().Check());
  EXPECT_NO_THROW(ErrorMetricsOptions().Check());
  AssociationOptions bad;
  bad.max_dt_s = -1.0;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(MetricsTest, KnownOffsetsGiveKnownStatistics) {
  const Trajectory gt = Line(10);
  Trajectory est;
  // Errors 0.1, 0.2, ..., 0.8 m (y offsets) for frames 0..7; 8 and 9 missing.
  for (int i = 0; i < 8; ++i) {
    est.push_back(Pose(0.1 * i + 0.001, i, 0.1 * (i + 1), 3.0));
  }
  const Association a = Associate(gt, est, AssociationOptions());
  ASSERT_EQ(a.pairs.size(), 8u);
  EXPECT_EQ(a.gt_frames, 10);
  EXPECT_NEAR(a.pairs[3].position_m, 0.4, 1e-9);
  EXPECT_NEAR(a.pairs[3].rotation_deg, 3.0, 1e-6);

  const ErrorMetrics m = ComputeErrorMetrics(a, ErrorMetricsOptions());
  EXPECT_EQ(m.matched_frames, 8);
  EXPECT_DOUBLE_EQ(m.coverage, 0.8);
  EXPECT_NEAR(m.position_m.median, 0.45, 1e-9);
  EXPECT_NEAR(m.position_m.max, 0.8, 1e-9);
  // rmse = sqrt(mean(0.01 * k^2)), k = 1..8: sum k^2 = 204.
  EXPECT_NEAR(m.position_m.rmse, std::sqrt(0.01 * 204 / 8), 1e-9);
  EXPECT_NEAR(m.rotation_deg.median, 3.0, 1e-6);
  ASSERT_EQ(m.within_m.size(), 4u);
  // Fractions are over all 10 ground-truth frames.
  EXPECT_DOUBLE_EQ(m.within_m[0], 0.2);  // 0.1, 0.2 <= 0.25
  EXPECT_DOUBLE_EQ(m.within_m[1], 0.5);  // up to 0.5
  EXPECT_DOUBLE_EQ(m.within_m[2], 0.8);
  EXPECT_DOUBLE_EQ(m.within_m[3], 0.8);
  ASSERT_EQ(m.within_bin.size(), 3u);
  EXPECT_DOUBLE_EQ(m.within_bin[0], 0.0);  // 3 deg fails the 2 deg bin.
  EXPECT_DOUBLE_EQ(m.within_bin[1], 0.5);
  EXPECT_DOUBLE_EQ(m.within_bin[2], 0.8);
}

TEST(MetricsTest, TimeToleranceRejectsDistantEstimates) {
  const Trajectory gt = Line(3);
  Trajectory est = {Pose(0.05, 0, 0), Pose(0.2 + 0.015, 2, 0)};
  AssociationOptions options;
  options.max_dt_s = 0.02;
  const Association a = Associate(gt, est, options);
  ASSERT_EQ(a.pairs.size(), 1u);
  EXPECT_EQ(a.pairs[0].gt_index, 2);
  options.max_dt_s = 0.06;
  EXPECT_EQ(Associate(gt, est, options).pairs.size(), 2u);
}

TEST(MetricsTest, NoPoseIsUsedTwice) {
  const Trajectory gt = Line(3);
  const Trajectory est = {Pose(0.1, 1, 0)};
  AssociationOptions options;
  options.max_dt_s = 1.0;
  const Association a = Associate(gt, est, options);
  ASSERT_EQ(a.pairs.size(), 1u);
  EXPECT_EQ(a.pairs[0].gt_index, 1);
  EXPECT_NEAR(a.pairs[0].position_m, 0.0, 1e-12);
}

TEST(MetricsTest, UnsortedInputAndPositionOnlyGroundTruth) {
  Trajectory gt = Line(4);
  std::swap(gt[0], gt[3]);
  for (StampedPose& p : gt) p.has_rotation = false;
  Trajectory est = {Pose(0.3, 3, 1.0), Pose(0.0, 0, 0.5)};
  const Association a = Associate(gt, est, AssociationOptions());
  ASSERT_EQ(a.pairs.size(), 2u);
  EXPECT_DOUBLE_EQ(a.pairs[0].t, 0.0);
  EXPECT_NEAR(a.pairs[0].position_m, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(a.pairs[0].rotation_deg));
  const ErrorMetrics m = ComputeErrorMetrics(a, ErrorMetricsOptions());
  EXPECT_EQ(m.rotation_deg.count, 0);
  EXPECT_DOUBLE_EQ(m.within_bin[1], 0.25);  // Judged on position only.
}

TEST(MetricsTest, EmptyEstimateHasZeroCoverage) {
  const Association a = Associate(Line(5), {}, AssociationOptions());
  const ErrorMetrics m = ComputeErrorMetrics(a, ErrorMetricsOptions());
  EXPECT_EQ(m.coverage, 0.0);
  EXPECT_EQ(m.position_m.count, 0);
  EXPECT_EQ(m.within_m[3], 0.0);
}

TEST(MetricsTest, CdfCountsMissingFrames) {
  const auto cdf = ErrorCdf({0.3, 0.1}, 4);
  ASSERT_EQ(cdf.size(), 2u);
  EXPECT_DOUBLE_EQ(cdf[0].first, 0.1);
  EXPECT_DOUBLE_EQ(cdf[0].second, 0.25);
  EXPECT_DOUBLE_EQ(cdf[1].second, 0.5);
}

}  // namespace
}  // namespace vl
