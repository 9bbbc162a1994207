#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vl {

// The one pose type of vl: a rigid transform, named for what it maps.
//
//   Rigid3d world_from_cam;             // camera coordinates -> world
//   coordinates Eigen::Vector3d p_world = world_from_cam * p_cam; Rigid3d
//   cam_from_world = world_from_cam.Inverse(); Rigid3d a_from_c = a_from_b *
//   b_from_c;
//
// p_a = rotation * p_b + translation. For world_from_cam the translation is
// the camera centre in the world. Cameras use OpenCV's axes (x right, y down,
// z forward); see docs/frames.md.
struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : rotation(r.normalized()), translation(t) {}
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  static Rigid3d Identity() { return Rigid3d(); }

  Rigid3d Inverse() const {
    const Eigen::Quaterniond inv = rotation.conjugate();
    return Rigid3d(inv, -(inv * translation));
  }

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  // [R | t], 3x4.
  Eigen::Matrix<double, 3, 4> Matrix3x4() const;
  Eigen::Matrix4d Matrix() const;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const {
    return rotation * p + translation;
  }
};

inline Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return Rigid3d(
      a_from_b.rotation * b_from_c.rotation,
      a_from_b.rotation * b_from_c.translation + a_from_b.translation);
}

// Interpolates between poses: slerp of rotation, linear translation; t in [0,
// 1].
Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double t);

// Angle of the relative rotation between two poses, in radians, in [0, pi].
double RotationAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// A similarity transform: p_a = scale * rotation * p_b + translation.
// Used for model-to-world alignment (`world_from_model`).
struct Sim3d {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Sim3d() = default;
  Sim3d(double s, const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : scale(s), rotation(r.normalized()), translation(t) {}

  static Sim3d Identity() { return Sim3d(); }

  Sim3d Inverse() const {
    const Eigen::Quaterniond inv = rotation.conjugate();
    return Sim3d(1.0 / scale, inv, -(inv * translation) / scale);
  }

  Eigen::Matrix4d Matrix() const;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }

  // Maps a pose b_from_cam to a_from_cam: the camera centre is transformed and
  // the orientation rotated; scale does not change a camera's axes.
  Rigid3d TransformPose(const Rigid3d& b_from_cam) const {
    return Rigid3d(rotation * b_from_cam.rotation,
                   (*this) * b_from_cam.translation);
  }
};

inline Sim3d operator*(const Sim3d& a_from_b, const Sim3d& b_from_c) {
  return Sim3d(a_from_b.scale * b_from_c.scale,
               a_from_b.rotation * b_from_c.rotation,
               a_from_b * b_from_c.translation);
}

}  // namespace vl
