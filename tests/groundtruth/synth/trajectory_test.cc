#include "groundtruth/synth/trajectory.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

std::vector<Eigen::Vector3d> StraightRoute(double length) {
  return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, length, 0)};
}

std::vector<Eigen::Vector3d> BentRoute() {
  return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 30, 0),
          Eigen::Vector3d(20, 30, 0)};
}

double MeanHorizontalSpeed(const Trajectory& traj) {
  double dist = 0.0;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    dist += (traj[i].world_from_cam.translation -
             traj[i - 1].world_from_cam.translation)
                .head<2>()
                .norm();
  }
  return dist / (traj.back().t - traj.front().t);
}

TEST(MotionOptions, DefaultsAndPresetsAreValid) {
  EXPECT_NO_THROW(MotionOptions{}.Check());
  EXPECT_NO_THROW(WalkMotion(3).Check());
  EXPECT_NO_THROW(VehicleMotion(3).Check());
  MotionOptions bad;
  bad.speed_mps = 0.0;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(Motion, RejectsRouteShorterThanMargins) {
  EXPECT_THROW(MakeMotion(StraightRoute(2.5), WalkMotion(1)), ConfigError);
}

TEST(Motion, WalkSpeedHeightAndBob) {
  const Motion m = MakeMotion(StraightRoute(60.0), WalkMotion(5));
  const Trajectory traj = SampleMotion(m, 30.0);
  ASSERT_GT(traj.size(), 100u);
  EXPECT_NEAR(MeanHorizontalSpeed(traj), 1.4, 0.1);
  double zmin = 1e9, zmax = -1e9, zmean = 0.0;
  for (const StampedPose& p : traj) {
    const double z = p.world_from_cam.translation.z();
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
    zmean += z / traj.size();
  }
  EXPECT_NEAR(zmean, 1.6, 0.01);
  // About 2 cm amplitude: 4 cm peak to peak.
  EXPECT_GT(zmax - zmin, 0.03);
  EXPECT_LT(zmax - zmin, 0.05);
  // Bob frequency from upward crossings of the mean height.
  int crossings = 0;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    const double a = traj[i - 1].world_from_cam.translation.z() - zmean;
    const double b = traj[i].world_from_cam.translation.z() - zmean;
    if (a < 0 && b >= 0) ++crossings;
  }
  EXPECT_NEAR(crossings / traj.back().t, 1.8, 0.1);
}

TEST(Motion, CameraLooksAlongTheRouteWithOpenCvAxes) {
  const Motion m = MakeMotion(BentRoute(), WalkMotion(2));
  const Trajectory traj = SampleMotion(m, 10.0);
  for (const StampedPose& p : traj) {
    const Eigen::Matrix3d r = p.world_from_cam.RotationMatrix();
    const double s =
        ProjectOntoRoute(m.route, m.arc_length, p.world_from_cam.translation);
    const Eigen::Vector3d heading = RouteHeading(m.route, m.arc_length, s);
    EXPECT_GT(r.col(2).dot(heading), 0.95) << "t=" << p.t;  // z forward.
    EXPECT_LT(r.col(1).z(), -0.95) << "t=" << p.t;          // y down.
    EXPECT_LT(r.col(2).z(), 0.0) << "t=" << p.t;            // Pitched down.
    EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
  }
}

TEST(Motion, LateralOffsetIsKeptAlongABentRoute) {
  MotionOptions o = WalkMotion(4);
  o.lateral_offset_m = 0.6;
  const Motion m = MakeMotion(BentRoute(), o);
  const Trajectory traj = SampleMotion(m, 10.0);
  for (const StampedPose& p : traj) {
    const Eigen::Vector3d c = p.world_from_cam.translation;
    const double s = ProjectOntoRoute(m.route, m.arc_length, c);
    const double d =
        (RoutePoint(m.route, m.arc_length, s) - c).head<2>().norm();
    // Near the corner the offset path cuts the inside; elsewhere 0.6 +- sway.
    if (std::abs(s - 30.0) > 2.0) EXPECT_NEAR(d, 0.6, 0.02) << "s=" << s;
  }
}

TEST(Motion, VehicleIsFastAndSmooth) {
  const Motion m = MakeMotion(StraightRoute(200.0), VehicleMotion(1));
  const Trajectory traj = SampleMotion(m, 30.0);
  EXPECT_NEAR(MeanHorizontalSpeed(traj), 10.0, 0.5);
  for (const StampedPose& p : traj) {
    EXPECT_NEAR(p.world_from_cam.translation.z(), 1.5, 0.005);
  }
}

TEST(Motion, SameSeedSameTrajectoryOtherSeedDiffers) {
  const Trajectory a = SampleMotion(MakeMotion(BentRoute(), WalkMotion(9)), 30);
  const Trajectory b = SampleMotion(MakeMotion(BentRoute(), WalkMotion(9)), 30);
  const Trajectory c =
      SampleMotion(MakeMotion(BentRoute(), WalkMotion(10)), 30);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].world_from_cam.translation, b[i].world_from_cam.translation);
    EXPECT_EQ(a[i].world_from_cam.rotation.coeffs(),
              b[i].world_from_cam.rotation.coeffs());
  }
  double diff = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), c.size()); ++i) {
    diff = std::max(diff, (a[i].world_from_cam.translation -
                           c[i].world_from_cam.translation)
                              .norm());
  }
  EXPECT_GT(diff, 0.005);
}

TEST(Motion, TimeAtArcLengthInvertsArcLengthAt) {
  const Motion m = MakeMotion(StraightRoute(40.0), WalkMotion(3));
  for (double s = 2.0; s < 38.0; s += 3.7) {
    EXPECT_NEAR(ArcLengthAt(m, TimeAtArcLength(m, s)), s, 1e-6);
  }
}

}  // namespace
}  // namespace vl::synth
