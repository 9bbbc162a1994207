#include "evaluation/metrics/trajectory_evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

StampedPose Pose(double t, const Eigen::Vector3d& position,
                 double yaw_deg = 0.0) {
  StampedPose p;
  p.t = t;
  p.world_from_cam =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0,
                                                   Eigen::Vector3d::UnitZ())),
              position);
  return p;
}

// A pose at the origin at time t.
StampedPose At(double t) { return Pose(t, Eigen::Vector3d::Zero()); }

// Poses at t = 0, 1, 2, ... along x, one metre apart.
Trajectory Line(int n, double dt = 1.0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) t.push_back(Pose(i * dt, {1.0 * i, 0, 0}));
  return t;
}

TEST(MatchPoses, FollowsEvoAssociation) {
  // The estimate (fewer poses) picks its nearest ground truth within max_dt;
  // ties go to the first ground-truth pose, the bound is inclusive.
  Trajectory gt = Line(5);
  Trajectory est = {At(0.5), At(2.25), At(3.9)};
  TrajectoryEvaluationOptions options;
  options.max_dt_s = 0.5;
  const auto pairs = MatchPoses(gt, est, options);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], std::make_pair(0, 0));  // 0.5 from 0 and 1: the first.
  EXPECT_EQ(pairs[1], std::make_pair(2, 1));
  EXPECT_EQ(pairs[2], std::make_pair(4, 2));
  options.max_dt_s = 0.2;
  EXPECT_EQ(MatchPoses(gt, est, options).size(), 1u);  // Only 3.9 -> 4.
}

TEST(MatchPoses, ShorterGroundTruthPicksFromTheEstimate) {
  // With fewer ground-truth poses, each picks its nearest estimate (evo pairs
  // from the shorter side), so a denser estimate is thinned.
  const Trajectory gt = {At(0.0), At(1.0)};
  const Trajectory est = Line(3, 0.5);  // t = 0, 0.5, 1.
  const auto pairs = MatchPoses(gt, est, TrajectoryEvaluationOptions{});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(0, 0));
  EXPECT_EQ(pairs[1], std::make_pair(1, 2));
}

TEST(MatchPoses, UnsortedTimesAsArgmin) {
  Trajectory gt = {At(3), At(1), At(2), At(1), At(0)};
  const Trajectory est = {At(1.0), At(2.0)};
  const auto pairs = MatchPoses(gt, est, TrajectoryEvaluationOptions{});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].first, 1);  // First of the two at t = 1.
  EXPECT_EQ(pairs[1].first, 2);
}

TEST(MatchPoses, ByIndexAndByName) {
  TrajectoryEvaluationOptions options;
  options.key = PoseKey::kIndex;
  EXPECT_EQ(MatchPoses(Line(3), Line(3), options).size(), 3u);
  EXPECT_THROW(MatchPoses(Line(3), Line(2), options), ConfigError);
  options.key = PoseKey::kName;
  Trajectory gt = Line(3), est = Line(2);
  gt[0].name = "a.jpg";
  gt[1].name = "b.jpg";
  gt[2].name = "c.jpg";
  est[0].name = "c.jpg";
  est[1].name = "x.jpg";
  const auto pairs = MatchPoses(gt, est, options);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(2, 0));
}

TEST(EvaluateTrajectory, ApeStatisticsByHand) {
  // Errors 1, 2, 3, 4 m along y.
  const Trajectory gt = Line(4);
  Trajectory est = gt;
  for (int i = 0; i < 4; ++i) est[i].world_from_cam.translation.y() = i + 1.0;
  const TrajectoryEvaluation e =
      EvaluateTrajectory(gt, est, TrajectoryEvaluationOptions{});
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_EQ(e.ape_m.count, 4);
  EXPECT_DOUBLE_EQ(e.ape_m.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(e.ape_m.mean, 2.5);
  EXPECT_DOUBLE_EQ(e.ape_m.median, 2.5);
  EXPECT_DOUBLE_EQ(e.ape_m.std, std::sqrt(1.25));  // Population std.
  EXPECT_DOUBLE_EQ(e.ape_m.min, 1.0);
  EXPECT_DOUBLE_EQ(e.ape_m.max, 4.0);
  EXPECT_DOUBLE_EQ(e.ape_m.sse, 30.0);
  EXPECT_DOUBLE_EQ(e.ape_rotation_deg.max, 0.0);
}

TEST(EvaluateTrajectory, Sim3AlignmentUndoesAKnownSimilarity) {
  Trajectory gt;
  for (int i = 0; i < 20; ++i) {
    gt.push_back(Pose(0.1 * i, {std::cos(0.3 * i), std::sin(0.3 * i), 0.05 * i},
                      5.0 * i));
  }
  const Sim3d est_from_gt(0.4,
                          Eigen::Quaterniond(Eigen::AngleAxisd(
                              0.8, Eigen::Vector3d(1, 2, 3).normalized())),
                          Eigen::Vector3d(3, -1, 2));
  Trajectory est = gt;
  for (StampedPose& p : est) {
    p.world_from_cam = est_from_gt.TransformPose(p.world_from_cam);
  }
  TrajectoryEvaluationOptions options;
  EXPECT_GT(EvaluateTrajectory(gt, est, options).ape_m.max, 0.5);
  options.align = TrajectoryAlignment::kSim3;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_NEAR(e.gt_from_estimate.scale, 2.5, 1e-12);
  EXPECT_LT(e.ape_m.max, 1e-12);
  EXPECT_LT(e.ape_rotation_deg.max, 1e-9);
  ASSERT_TRUE(e.rpe_aligned.has_value());
  EXPECT_LT(e.rpe_aligned->translation_m.max, 1e-12);
  // Unaligned RPE sees the estimate's scale: each 1-frame step is 0.4x.
  EXPECT_GT(e.rpe.translation_m.max, 0.1);
  // SE3 keeps the scale at 1 and leaves the error.
  options.align = TrajectoryAlignment::kSe3;
  const TrajectoryEvaluation se3 = EvaluateTrajectory(gt, est, options);
  EXPECT_DOUBLE_EQ(se3.gt_from_estimate.scale, 1.0);
  EXPECT_GT(se3.ape_m.rmse, 0.1);
  EXPECT_FALSE(se3.rpe_aligned.has_value());
}

TEST(EvaluateTrajectory, AlignmentFromTheFirstPairsOnly) {
  // The estimate is offset by 1 m in y from pose 5 on; aligning on the first
  // five pairs keeps that offset, aligning on all spreads it.
  Trajectory gt;
  for (int i = 0; i < 10; ++i) {
    gt.push_back(Pose(i, {1.0 * i, 0.1 * i * i, 0.02 * i * i * i}));
  }
  Trajectory est = gt;
  for (int i = 5; i < 10; ++i) est[i].world_from_cam.translation.y() += 1.0;
  TrajectoryEvaluationOptions options;
  options.align = TrajectoryAlignment::kSe3;
  options.align_first_n = 5;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LT(e.pairs[0].position_m, 1e-9);
  EXPECT_NEAR(e.pairs[9].position_m, 1.0, 1e-9);
}

TEST(EvaluateTrajectory, DegenerateAlignmentIsAStatus) {
  TrajectoryEvaluationOptions options;
  options.align = TrajectoryAlignment::kSe3;
  const TrajectoryEvaluation e = EvaluateTrajectory(Line(5), Line(5), options);
  EXPECT_EQ(e.status, TrajectoryEvaluation::Status::kAlignmentFailed);
  EXPECT_NE(e.message.find("collinear"), std::string::npos) << e.message;
  const TrajectoryEvaluation none =
      EvaluateTrajectory(Line(3), {At(50)}, TrajectoryEvaluationOptions{});
  EXPECT_EQ(none.status, TrajectoryEvaluation::Status::kNoPairs);
}

TEST(RelativePoseErrors, FramesTakeEveryDeltaThPose) {
  // Estimate steps 1.1 m where the truth steps 1 m.
  const Trajectory gt = Line(5);
  Trajectory est = gt;
  for (int i = 0; i < 5; ++i) est[i].world_from_cam.translation.x() = 1.1 * i;
  TrajectoryEvaluationOptions options;
  options.delta = 2;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
  ASSERT_EQ(e.rpe.errors.size(), 2u);  // (0, 2) and (2, 4).
  EXPECT_EQ(e.rpe.errors[0].from, 0);
  EXPECT_EQ(e.rpe.errors[1].to, 4);
  EXPECT_NEAR(e.rpe.translation_m.rmse, 0.2, 1e-12);
  EXPECT_NEAR(e.rpe.errors[0].gt_path_m, 2.0, 1e-12);
  EXPECT_NEAR(e.rpe.translation_per_m, 0.1, 1e-12);
  EXPECT_NEAR(e.rpe.translation_per_s, 0.1, 1e-12);
}

TEST(RelativePoseErrors, MetresFollowEvosPathRule) {
  // evo's first id is the first pose whose travel from the start reaches
  // delta, not pose 0: 6 poses 1 m apart with delta 2 m give ids 2 and 4.
  const Trajectory gt = Line(6);
  TrajectoryEvaluationOptions options;
  options.delta = 2;
  options.delta_unit = DeltaUnit::kMetres;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, gt, options);
  ASSERT_EQ(e.rpe.errors.size(), 1u);
  EXPECT_EQ(e.rpe.errors[0].from, 2);
  EXPECT_EQ(e.rpe.errors[0].to, 4);
  // Travel is measured on the estimate: half-size steps need twice as many.
  Trajectory est = gt;
  for (int i = 0; i < 6; ++i) est[i].world_from_cam.translation.x() = 0.5 * i;
  const TrajectoryEvaluation half = EvaluateTrajectory(gt, est, options);
  ASSERT_EQ(half.rpe.errors.size(), 0u);  // Ids 4 only: no pair.
  options.delta = 1;
  const TrajectoryEvaluation one = EvaluateTrajectory(gt, est, options);
  ASSERT_EQ(one.rpe.errors.size(), 1u);  // Ids 2 and 4.
  EXPECT_NEAR(one.rpe.errors[0].translation_m, 1.0, 1e-12);
}

TEST(RelativePoseErrors, SecondsAccumulateTime) {
  const Trajectory gt = Line(7, 0.5);  // t = 0, 0.5, ..., 3.
  TrajectoryEvaluationOptions options;
  options.delta = 1.0;
  options.delta_unit = DeltaUnit::kSeconds;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, gt, options);
  ASSERT_EQ(e.rpe.errors.size(), 2u);  // Ids 2, 4, 6.
  EXPECT_EQ(e.rpe.errors[0].from, 2);
  EXPECT_EQ(e.rpe.errors[1].to, 6);
  EXPECT_NEAR(e.rpe.errors[0].dt_s, 1.0, 1e-12);
}

TEST(RelativePoseErrors, RotationAndLocalFrame) {
  // The truth turns 10 deg per frame, the estimate 11: 1 deg of RPE each.
  // The estimate also steps along its own x while the truth steps along the
  // world's: with rotations RPE compares the steps in each pose's frame.
  Trajectory gt, est;
  for (int i = 0; i < 4; ++i) {
    gt.push_back(Pose(i, Eigen::Vector3d::Zero(), 10.0 * i));
    est.push_back(Pose(i, Eigen::Vector3d::Zero(), 11.0 * i));
  }
  const TrajectoryEvaluation e =
      EvaluateTrajectory(gt, est, TrajectoryEvaluationOptions{});
  ASSERT_EQ(e.rpe.errors.size(), 3u);
  for (const RelativeError& r : e.rpe.errors) {
    EXPECT_NEAR(r.rotation_deg, 1.0, 1e-9);
    EXPECT_NEAR(r.translation_m, 0.0, 1e-12);
  }
  EXPECT_NEAR(e.rpe.rotation_deg_per_s, 1.0, 1e-9);
}

TEST(EvaluateTrajectory, PositionOnlyGroundTruth) {
  Trajectory gt = Line(4);
  for (StampedPose& p : gt) p.has_rotation = false;
  Trajectory est = Line(4);
  est[3].world_from_cam.translation.z() = 0.5;
  const TrajectoryEvaluation e =
      EvaluateTrajectory(gt, est, TrajectoryEvaluationOptions{});
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.ape_rotation_deg.count, 0);
  EXPECT_TRUE(std::isnan(e.pairs[0].rotation_deg));
  ASSERT_EQ(e.rpe.errors.size(), 3u);
  EXPECT_NEAR(e.rpe.errors[2].translation_m, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(e.rpe.errors[2].rotation_deg));
}

TEST(EvaluateTrajectory, JitterIsTheFrameToFrameChangeOfTheError) {
  const Trajectory gt = Line(6);
  Trajectory est = gt;
  // A constant offset has no jitter; alternating +-1 cm has 2 cm.
  for (StampedPose& p : est) p.world_from_cam.translation.y() += 0.3;
  EXPECT_NEAR(EvaluateTrajectory(gt, est, {}).jitter_m.max, 0.0, 1e-12);
  for (int i = 0; i < 6; ++i) {
    est[i].world_from_cam.translation.z() = i % 2 == 0 ? 0.01 : -0.01;
  }
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, {});
  EXPECT_EQ(e.jitter_m.count, 5);
  EXPECT_NEAR(e.jitter_m.median, 0.02, 1e-12);
  // A gap in tracking is not a frame step: pairs across it are skipped.
  est.erase(est.begin() + 3);
  EXPECT_EQ(EvaluateTrajectory(gt, est, {}).jitter_m.count, 3);
}

TEST(EvaluateTrajectory, InterpolatedGroundTruth) {
  Trajectory gt = {Pose(0, {0, 0, 0}, 0), Pose(1, {1, 0, 0}, 20)};
  const Trajectory est = {Pose(0.25, {0.25, 0, 0}, 5)};
  TrajectoryEvaluationOptions options;
  options.max_dt_s = 0.3;
  EXPECT_NEAR(EvaluateTrajectory(gt, est, options).ape_m.max, 0.25, 1e-12);
  options.interpolate = true;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
  EXPECT_NEAR(e.ape_m.max, 0.0, 1e-12);
  EXPECT_NEAR(e.ape_rotation_deg.max, 0.0, 1e-9);
}

TEST(EvaluateTrajectory, RecallOverAllGroundTruthPoses) {
  // 4 ground-truth poses, 3 estimated: errors 0.1 m / 1 deg, 0.4 m / 1 deg,
  // 0.1 m / 3 deg.
  const Trajectory gt = Line(4);
  Trajectory est = {gt[0], gt[1], gt[2]};
  est[0].world_from_cam.translation.y() = 0.1;
  est[1].world_from_cam.translation.y() = 0.4;
  est[2].world_from_cam.translation.y() = 0.1;
  const double yaw[] = {1, 1, 3};
  for (int i = 0; i < 3; ++i) {
    est[i].world_from_cam.rotation =
        Eigen::AngleAxisd(yaw[i] * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  }
  TrajectoryEvaluationOptions options;
  options.recall.bins = {{0.25, 2.0}, {0.5, 5.0}};
  options.recall.position_thresholds_m = {0.25};
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
  EXPECT_DOUBLE_EQ(e.coverage, 0.75);
  ASSERT_EQ(e.within_bin.size(), 2u);
  EXPECT_DOUBLE_EQ(e.within_bin[0], 0.25);
  EXPECT_DOUBLE_EQ(e.within_bin[1], 0.75);
  EXPECT_DOUBLE_EQ(e.within_m[0], 0.5);
}

TEST(EvaluateTrajectory, WithoutPairsCoverageAndRecallAreZero) {
  const TrajectoryEvaluation e =
      EvaluateTrajectory(Line(5), {}, TrajectoryEvaluationOptions{});
  EXPECT_EQ(e.status, TrajectoryEvaluation::Status::kNoPairs);
  EXPECT_EQ(e.gt_poses, 5);
  EXPECT_EQ(e.coverage, 0.0);
  EXPECT_EQ(e.ape_m.count, 0);
  ASSERT_EQ(e.within_m.size(), 4u);
  EXPECT_EQ(e.within_m[3], 0.0);
  ASSERT_EQ(e.within_bin.size(), 3u);
  EXPECT_EQ(e.within_bin[2], 0.0);
}

TEST(EvaluateTrajectory, PairsKeepTheGroundTruthsTime) {
  const Trajectory gt = Line(3);
  const Trajectory est = {At(1.004)};
  const TrajectoryEvaluation e =
      EvaluateTrajectory(gt, est, TrajectoryEvaluationOptions{});
  ASSERT_EQ(e.pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(e.pairs[0].t, 1.004);
  EXPECT_DOUBLE_EQ(e.pairs[0].gt_t, 1.0);
  TrajectoryEvaluationOptions interpolated;
  interpolated.interpolate = true;
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(gt, est, interpolated).pairs[0].gt_t,
                   1.004);
}

TEST(TrajectoryEvaluationOptions, DefaultsPassAndBadValuesThrow) {
  EXPECT_NO_THROW(TrajectoryEvaluationOptions{}.Check());
  TrajectoryEvaluationOptions o;
  o.delta = 1.5;
  EXPECT_THROW(o.Check(), ConfigError);
  o.delta_unit = DeltaUnit::kMetres;
  EXPECT_NO_THROW(o.Check());
  o.max_dt_s = -1;
  EXPECT_THROW(o.Check(), ConfigError);
  o = TrajectoryEvaluationOptions{};
  o.align_first_n = 2;
  EXPECT_THROW(o.Check(), ConfigError);
}

}  // namespace
}  // namespace vl
