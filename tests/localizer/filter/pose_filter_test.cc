#include "localizer/filter/pose_filter.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

TEST(FilterOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(FilterOptions().Check());
}

TEST(FilterOptions, RejectsBadGate) {
  FilterOptions options;
  options.gate_sigma = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
  EXPECT_THROW(PoseFilter{options}, ConfigError);
}

TEST(FilterGate, ParsesAndPrintsBothGates) {
  for (const FilterGate gate : {FilterGate::kJoint, FilterGate::kPerComponent})
    EXPECT_EQ(ParseFilterGate(ToString(gate)), gate);
  EXPECT_EQ(ToString(FilterGate::kPerComponent), "per-component");
  EXPECT_THROW(ParseFilterGate("chi2"), ConfigError);
}

TEST(WrapAngle, IntoHalfOpenRange) {
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_NEAR(WrapAngle(0.1 + 4 * kPi), 0.1, 1e-12);
}

TEST(Euler, LevelForwardCameraIsZero) {
  // Camera z (forward) along world +x, camera y (down) along world -z.
  Eigen::Matrix3d world_from_cam;
  world_from_cam.col(0) = Eigen::Vector3d(0, -1, 0);
  world_from_cam.col(1) = Eigen::Vector3d(0, 0, -1);
  world_from_cam.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d rpy =
      RollPitchYawFromWorldFromCam(Eigen::Quaterniond(world_from_cam));
  EXPECT_LT(rpy.norm(), 1e-12);
}

TEST(Euler, RoundTripsIncludingNearTheWrap) {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0.1, -0.2, 0.3),
                                     Eigen::Vector3d(-0.05, 0.1, 179.9 * kDeg),
                                     Eigen::Vector3d(0.02, 0.03, -179.9 * kDeg),
                                     Eigen::Vector3d(179.0 * kDeg, 0.4, -2.0),
                                     Eigen::Vector3d(0.0, 80.0 * kDeg, 1.0)}) {
    const Eigen::Vector3d back =
        RollPitchYawFromWorldFromCam(WorldFromCamFromRollPitchYaw(rpy));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(WrapAngle(back(i) - rpy(i)), 0.0, 1e-9) << i;
  }
  // Yaw about world z: a camera turned left by 90 degrees looks along +y.
  const Eigen::Quaterniond q =
      WorldFromCamFromRollPitchYaw(Eigen::Vector3d(0, 0, kPi / 2));
  EXPECT_LT((q * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(),
            1e-12);
}

struct Truth {
  Eigen::Vector3d p0{1, 2, 1.5}, v0{1.5, -0.5, 0.1}, a{0.4, 0.2, -0.05};
  Eigen::Vector3d rpy0{0.02, -0.03, 0.5}, rate{0.01, 0.0, 0.3},
      rpy_acc{0.0, 0.0, 0.1};
  Eigen::Vector3d Position(double t) const {
    return p0 + v0 * t + 0.5 * a * t * t;
  }
  Eigen::Vector3d Rpy(double t) const {
    return rpy0 + rate * t + 0.5 * rpy_acc * t * t;
  }
  Rigid3d Pose(double t) const {
    return Rigid3d(WorldFromCamFromRollPitchYaw(Rpy(t)), Position(t));
  }
};

Rigid3d Noisy(const Rigid3d& pose, double sd_m, double sd_rad,
              std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d rv(n(*rng) * sd_rad, n(*rng) * sd_rad,
                           n(*rng) * sd_rad);
  const Eigen::Quaterniond dq(Eigen::AngleAxisd(rv.norm(), rv.normalized()));
  return Rigid3d(
      dq * pose.rotation,
      pose.translation + Eigen::Vector3d(n(*rng), n(*rng), n(*rng)) * sd_m);
}

TEST(PoseFilter, ConvergesOnConstantAcceleration) {
  const Truth truth;
  // Little process noise: the truth has exactly constant acceleration.
  FilterOptions options;
  options.position_jerk_psd = 0.01;
  options.angle_jerk_psd = 0.001;
  PoseFilter filter(options);
  std::mt19937 rng(1);
  const double dt = 1.0 / 30.0;
  int rejected = 0;
  EXPECT_FALSE(filter.Pose());
  for (int i = 0; i <= 300; ++i) {
    if (i > 0) filter.Predict(dt);
    const FilterUpdate u =
        filter.Update(Noisy(truth.Pose(i * dt), 0.05, 0.01, &rng));
    if (i == 0) {
      EXPECT_EQ(u.outcome, FilterOutcome::kInitialised);
    }
    rejected += u.outcome == FilterOutcome::kRejected ? 1 : 0;
  }
  // A 4-sigma Mahalanobis gate in 6 dimensions rejects ~1.4% of good data.
  EXPECT_LE(rejected, 9);
  const double t = 300 * dt;
  const PoseFilter::State& x = filter.state();
  EXPECT_LT((x.segment<3>(0) - truth.Position(t)).norm(), 0.05);
  EXPECT_LT((x.segment<3>(3) - (truth.v0 + truth.a * t)).norm(), 0.15);
  EXPECT_LT((x.segment<3>(6) - truth.a).norm(), 0.3);
  EXPECT_NEAR(x(11), WrapAngle(truth.Rpy(t).z()), 0.01);
  EXPECT_NEAR(x(14), truth.rate.z() + truth.rpy_acc.z() * t, 0.05);
  // Filtering beats the raw measurement noise.
  const Rigid3d pose = *filter.Pose();
  EXPECT_LT((pose.translation - truth.Position(t)).norm(), 0.05);
  EXPECT_LT(RotationAngle(pose.rotation, truth.Pose(t).rotation), 0.01);
}

TEST(PoseFilter, PredictionExtrapolates) {
  const Truth truth;
  PoseFilter filter;
  const double dt = 0.05;
  for (int i = 0; i <= 100; ++i) {
    if (i > 0) filter.Predict(dt);
    filter.Update(truth.Pose(i * dt));
  }
  const double ahead = 0.5;
  const Rigid3d predicted = *filter.PredictedPose(ahead);
  EXPECT_LT((predicted.translation - truth.Position(100 * dt + ahead)).norm(),
            0.02);
  // PredictedPose leaves the state alone.
  EXPECT_LT((filter.Pose()->translation - truth.Position(100 * dt)).norm(),
            0.01);
}

TEST(PoseFilter, RejectsInjectedOutliers) {
  const Truth truth;
  PoseFilter filter;
  std::mt19937 rng(2);
  const double dt = 1.0 / 30.0;
  int outliers_rejected = 0, outliers = 0;
  for (int i = 0; i <= 200; ++i) {
    if (i > 0) filter.Predict(dt);
    Rigid3d measured = Noisy(truth.Pose(i * dt), 0.05, 0.01, &rng);
    const bool outlier = i > 30 && i % 10 == 0;
    if (outlier) {
      measured.translation +=
          Eigen::Vector3d(3.0, -2.0, 0.5) * (i % 20 == 0 ? 1 : -1);
      ++outliers;
    }
    if (i > 30 && i % 15 == 0 && !outlier) {
      // A rotation-only outlier: 20 degrees of yaw.
      measured.rotation =
          Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitZ()) *
          measured.rotation;
      ++outliers;
      if (filter.Update(measured).outcome == FilterOutcome::kRejected)
        ++outliers_rejected;
      continue;
    }
    const FilterUpdate u = filter.Update(measured);
    if (outlier && u.outcome == FilterOutcome::kRejected) ++outliers_rejected;
    if (outlier) {
      EXPECT_GT(u.mahalanobis, 4.0);
    }
  }
  EXPECT_EQ(outliers_rejected, outliers);
  EXPECT_LT((filter.Pose()->translation - truth.Position(200 * dt)).norm(),
            0.1);
}

// A measurement off by 3 standard deviations in each position axis: its joint
// Mahalanobis distance is about 5.2 (outside 4), no single component is.
TEST(PoseFilter, GatesDisagreeOnManyModerateComponents) {
  const Truth truth;
  const double dt = 1.0 / 30.0;
  for (const FilterGate gate :
       {FilterGate::kJoint, FilterGate::kPerComponent}) {
    FilterOptions options;
    options.gate = gate;
    PoseFilter filter(options);
    for (int i = 0; i <= 60; ++i) {
      if (i > 0) filter.Predict(dt);
      filter.Update(truth.Pose(i * dt));
    }
    filter.Predict(dt);
    const PoseFilter::Covariance& p = filter.covariance();
    Rigid3d measured = *filter.Pose();
    for (int axis = 0; axis < 3; ++axis) {
      const double sd = std::sqrt(p(axis, axis) + options.position_sd_m *
                                                      options.position_sd_m);
      measured.translation(axis) += 3.0 * sd;
    }
    const FilterUpdate u = filter.Update(measured);
    EXPECT_NEAR(u.max_component_sd, 3.0, 1e-6);
    EXPECT_GT(u.mahalanobis, 5.0);
    EXPECT_EQ(u.outcome, gate == FilterGate::kJoint ? FilterOutcome::kRejected
                                                    : FilterOutcome::kAccepted)
        << ToString(gate);
  }
}

TEST(PoseFilter, PerComponentGateRejectsInjectedOutliers) {
  const Truth truth;
  FilterOptions options;
  options.gate = FilterGate::kPerComponent;
  PoseFilter filter(options);
  std::mt19937 rng(3);
  const double dt = 1.0 / 30.0;
  int good_rejected = 0;
  for (int i = 0; i <= 200; ++i) {
    if (i > 0) filter.Predict(dt);
    Rigid3d measured = Noisy(truth.Pose(i * dt), 0.05, 0.01, &rng);
    if (i > 30 && i % 10 == 0) {
      // One axis only: 1.5 m along y, or 15 degrees of roll.
      if (i % 20 == 0) {
        measured.translation.y() += 1.5;
      } else {
        measured.rotation =
            Eigen::AngleAxisd(15 * kDeg,
                              measured.rotation * Eigen::Vector3d::UnitZ()) *
            measured.rotation;
      }
      const FilterUpdate u = filter.Update(measured);
      EXPECT_EQ(u.outcome, FilterOutcome::kRejected) << "frame " << i;
      EXPECT_GT(u.max_component_sd, 4.0);
      continue;
    }
    good_rejected +=
        filter.Update(measured).outcome == FilterOutcome::kRejected ? 1 : 0;
  }
  // Six 4-sigma tests reject ~0.04% of good data.
  EXPECT_LE(good_rejected, 2);
  EXPECT_LT((filter.Pose()->translation - truth.Position(200 * dt)).norm(),
            0.1);
}

TEST(PoseFilter, YawCrossingPiIsSmooth) {
  PoseFilter filter;
  const double dt = 1.0 / 30.0;
  const double rate = 30 * kDeg;  // rad/s, crossing +180 deg after 1/3 s.
  std::mt19937 rng(3);
  int rejected = 0;
  double max_error = 0.0;
  for (int i = 0; i <= 90; ++i) {
    const double yaw = 170 * kDeg + rate * i * dt;
    const Rigid3d truth(
        WorldFromCamFromRollPitchYaw(Eigen::Vector3d(0.01, 0.02, yaw)),
        Eigen::Vector3d(i * 0.1, 0, 1.5));
    if (i > 0) filter.Predict(dt);
    const FilterUpdate u = filter.Update(Noisy(truth, 0.02, 0.005, &rng));
    rejected += u.outcome == FilterOutcome::kAccepted ||
                        u.outcome == FilterOutcome::kInitialised
                    ? 0
                    : 1;
    const double yaw_state = filter.state()(11);
    EXPECT_GT(yaw_state, -kPi);
    EXPECT_LE(yaw_state, kPi);
    max_error = std::max(max_error, std::abs(WrapAngle(yaw_state - yaw)));
  }
  EXPECT_EQ(rejected, 0);
  EXPECT_LT(max_error, 2 * kDeg);
  EXPECT_LT(filter.state()(11),
            0.0);  // Wrapped past +180 to the negative side.
  EXPECT_NEAR(filter.state()(14), rate, 3 * kDeg);
}

TEST(PoseFilter, CameraLookingUpTheWorldZAxisAvoidsGimbalLock) {
  // An unaligned SfM world: the first camera is the identity, looking along +z,
  // which is pitch -90 degrees in the world's Euler angles.
  PoseFilter filter;
  const double dt = 1.0 / 30.0;
  int accepted = 0;
  for (int i = 0; i <= 60; ++i) {
    const Eigen::Quaterniond r(
        Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(0.005 * i, Eigen::Vector3d::UnitX()));
    const Rigid3d truth(r, Eigen::Vector3d(0.05 * i, 0, 0.02 * i));
    if (i > 0) filter.Predict(dt);
    accepted +=
        filter.Update(truth).outcome == FilterOutcome::kAccepted ? 1 : 0;
    EXPECT_LT(RotationAngle(filter.Pose()->rotation, truth.rotation), 1e-3)
        << i;
    EXPECT_LT((filter.Pose()->translation - truth.translation).norm(), 0.01)
        << i;
  }
  EXPECT_EQ(accepted, 60);
  EXPECT_GT(
      RotationAngle(filter.frame_from_world(), Eigen::Quaterniond::Identity()),
      1.0);
}

TEST(PoseFilter, ReinitialisesAfterConsecutiveRejections) {
  FilterOptions options;
  options.max_consecutive_rejections = 4;
  PoseFilter filter(options);
  const Rigid3d here(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0));
  const Rigid3d there(Eigen::Quaterniond::Identity(),
                      Eigen::Vector3d(50, 0, 0));
  for (int i = 0; i < 30; ++i) {
    if (i > 0) filter.Predict(0.1);
    filter.Update(here);
  }
  for (int i = 0; i < 3; ++i) {
    filter.Predict(0.1);
    EXPECT_EQ(filter.Update(there).outcome, FilterOutcome::kRejected);
    EXPECT_EQ(filter.consecutive_rejections(), i + 1);
  }
  filter.Predict(0.1);
  EXPECT_EQ(filter.Update(there).outcome, FilterOutcome::kReinitialised);
  EXPECT_LT((filter.Pose()->translation - there.translation).norm(), 1e-9);
  filter.Predict(0.1);
  EXPECT_EQ(filter.Update(there).outcome, FilterOutcome::kAccepted);
  EXPECT_EQ(filter.consecutive_rejections(), 0);
}

TEST(PoseFilter, ResetsAfterTrackingLossOrLongCoast) {
  PoseFilter filter;
  filter.Update(Rigid3d());
  ASSERT_TRUE(filter.initialized());
  filter.Reset();
  EXPECT_FALSE(filter.initialized());
  EXPECT_FALSE(filter.PredictedPose(0.1));
  EXPECT_EQ(filter.Update(Rigid3d()).outcome, FilterOutcome::kInitialised);
  filter.Predict(FilterOptions().max_coast_s + 0.1);
  EXPECT_FALSE(filter.initialized());
}

TEST(PoseFilter, NonFiniteMeasurementNeverEntersTheState) {
  PoseFilter filter;
  filter.Update(Rigid3d());
  Rigid3d bad;
  bad.translation.x() = std::nan("");
  EXPECT_EQ(filter.Update(bad).outcome, FilterOutcome::kRejected);
  EXPECT_TRUE(filter.state().allFinite());
}

}  // namespace
}  // namespace vl
