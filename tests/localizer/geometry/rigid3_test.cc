#include "localizer/geometry/rigid3.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vl {
namespace {

Eigen::Quaterniond Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

TEST(Rigid3d, CompositionMatchesMatrices) {
  const Rigid3d a_from_b(Rot(0.3, {1, 2, 3}), Eigen::Vector3d(1, -2, 0.5));
  const Rigid3d b_from_c(Rot(-1.1, {0, 1, 0}), Eigen::Vector3d(-3, 4, 2));
  const Eigen::Vector3d p(0.7, -0.2, 5.0);
  EXPECT_LT(((a_from_b * b_from_c) * p - a_from_b * (b_from_c * p)).norm(),
            1e-12);
  EXPECT_LT(
      ((a_from_b * b_from_c).Matrix() - a_from_b.Matrix() * b_from_c.Matrix())
          .norm(),
      1e-12);
  const Eigen::Matrix<double, 3, 4> m = a_from_b.Matrix3x4();
  EXPECT_LT((m.leftCols<3>() * p + m.col(3) - a_from_b * p).norm(), 1e-12);
}

TEST(Rigid3d, InverseUndoes) {
  const Rigid3d world_from_cam(Rot(2.0, {0.2, -1, 0.4}),
                               Eigen::Vector3d(10, 20, -3));
  const Rigid3d identity = world_from_cam * world_from_cam.Inverse();
  EXPECT_LT(identity.translation.norm(), 1e-12);
  EXPECT_LT(RotationAngle(identity.rotation, Eigen::Quaterniond::Identity()),
            1e-7);
  // The camera centre is the translation of world_from_cam.
  EXPECT_LT((world_from_cam.Inverse() * world_from_cam.translation).norm(),
            1e-12);
}

TEST(Rigid3d, InterpolateSlerps) {
  const Rigid3d a(Rot(0.0, {0, 0, 1}), Eigen::Vector3d(0, 0, 0));
  const Rigid3d b(Rot(1.0, {0, 0, 1}), Eigen::Vector3d(2, 4, 6));
  const Rigid3d mid = Interpolate(a, b, 0.25);
  EXPECT_LT((mid.translation - Eigen::Vector3d(0.5, 1, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(RotationAngle(a.rotation, mid.rotation), 0.25, 1e-9);
  EXPECT_NEAR(RotationAngle(mid.rotation, b.rotation), 0.75, 1e-9);
  EXPECT_LT((Interpolate(a, b, 1.0).translation - b.translation).norm(), 1e-12);
}

TEST(Rigid3d, RotationAngle) {
  EXPECT_NEAR(RotationAngle(Rot(0.1, {1, 0, 0}), Rot(0.4, {1, 0, 0})), 0.3,
              1e-9);
  // q and -q are the same rotation.
  const Eigen::Quaterniond q = Rot(0.5, {1, 1, 0});
  EXPECT_NEAR(RotationAngle(q, Eigen::Quaterniond(-q.coeffs())), 0.0, 1e-7);
  EXPECT_NEAR(RotationAngle(Rot(0, {1, 0, 0}), Rot(M_PI, {0, 1, 0})), M_PI,
              1e-9);
}

TEST(Sim3d, CompositionInverseAndMatrix) {
  const Sim3d a_from_b(2.5, Rot(0.7, {1, -1, 2}), Eigen::Vector3d(1, 2, 3));
  const Sim3d b_from_c(0.3, Rot(-0.2, {0, 0, 1}), Eigen::Vector3d(-4, 0, 1));
  const Eigen::Vector3d p(3, -1, 2);
  EXPECT_LT(((a_from_b * b_from_c) * p - a_from_b * (b_from_c * p)).norm(),
            1e-12);
  EXPECT_LT((a_from_b.Inverse() * (a_from_b * p) - p).norm(), 1e-12);
  const Eigen::Vector4d h = a_from_b.Matrix() * p.homogeneous();
  EXPECT_LT((h.head<3>() - a_from_b * p).norm(), 1e-12);
  EXPECT_NEAR(a_from_b.Inverse().scale, 0.4, 1e-15);
}

TEST(Sim3d, TransformPoseKeepsAxes) {
  const Sim3d world_from_model(3.0, Rot(0.5, {0, 0, 1}),
                               Eigen::Vector3d(1, 0, 0));
  const Rigid3d model_from_cam(Rot(0.2, {1, 0, 0}), Eigen::Vector3d(0, 1, 0));
  const Rigid3d world_from_cam = world_from_model.TransformPose(model_from_cam);
  EXPECT_LT((world_from_cam.translation -
             world_from_model * model_from_cam.translation)
                .norm(),
            1e-12);
  // A point 1 m ahead of the camera in the model lies `scale` m ahead in the
  // world.
  const Eigen::Vector3d ahead_model = model_from_cam * Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector3d ahead_world = world_from_model * ahead_model;
  EXPECT_LT(((ahead_world - world_from_cam.translation) / 3.0 -
             world_from_cam.rotation * Eigen::Vector3d(0, 0, 1))
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace vl
