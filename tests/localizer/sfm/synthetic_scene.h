#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "localizer/features/keypoints.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl::testing {

// Cameras moving along +x looking at a textured wall (+y), as a survey video
// would: every 3D point carries one descriptor, seen with noise in each view.
struct SyntheticScene {
  Camera camera = Camera::Pinhole(640, 480, 500, 500, 319.5, 239.5);
  std::vector<Eigen::Vector3d> points;
  std::vector<int> frame_indices;
  std::vector<Rigid3d> world_from_cam;      // Per frame.
  std::vector<FrameFeatures> features;      // Per frame.
  std::vector<std::vector<int>> point_ids;  // Per frame, per keypoint.
};

// `turn_rad` > 0 also turns each camera about the world's vertical and the
// walk's axis, by up to that angle (its focal length is then observable: a
// translation alone trades it against depth).
inline SyntheticScene MakeSyntheticScene(int num_frames, int frame_step,
                                         double step_m, unsigned seed,
                                         double turn_rad = 0.0) {
  std::mt19937 rng(seed);
  SyntheticScene s;
  const double length = num_frames * step_m;
  std::uniform_real_distribution<double> x(-8, length + 8), y(8, 14), z(-3, 3);
  std::uniform_int_distribution<int> byte(0, 120), jitter(-4, 4);
  std::normal_distribution<double> noise(0, 0.3);
  const int n_points = 150 * num_frames;
  DescriptorMatrix descriptors(n_points, kDescriptorDim);
  for (int i = 0; i < n_points; ++i) {
    s.points.emplace_back(x(rng), y(rng), z(rng));
    for (int k = 0; k < kDescriptorDim; ++k)
      descriptors(i, k) = uint8_t(byte(rng));
  }
  Eigen::Matrix3d r;  // Camera z to world +y, camera x to +x, camera y down.
  r.col(0) = Eigen::Vector3d::UnitX();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitY();
  for (int f = 0; f < num_frames; ++f) {
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(turn_rad * std::sin(0.9 * f),
                           Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(0.5 * turn_rad * std::cos(0.7 * f),
                           Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Rigid3d world_from_cam(turn * r, Eigen::Vector3d(f * step_m, 0, 0));
    const Rigid3d cam_from_world = world_from_cam.Inverse();
    FrameFeatures features;
    std::vector<int> ids;
    for (int i = 0; i < n_points; ++i) {
      const auto uv = s.camera.Project(cam_from_world * s.points[i]);
      if (!uv || !s.camera.InImage(*uv, 2.0)) continue;
      Keypoint k;
      k.xy = Eigen::Vector2f(float(uv->x() + noise(rng)),
                             float(uv->y() + noise(rng)));
      k.scale = 4.0f;
      ids.push_back(i);
      features.keypoints.push_back(k);
    }
    features.descriptors.resize(static_cast<Eigen::Index>(ids.size()),
                                kDescriptorDim);
    for (size_t k = 0; k < ids.size(); ++k) {
      for (int d = 0; d < kDescriptorDim; ++d) {
        features.descriptors(k, d) =
            uint8_t(std::clamp(descriptors(ids[k], d) + jitter(rng), 0, 255));
      }
    }
    s.frame_indices.push_back(f * frame_step);
    s.world_from_cam.push_back(world_from_cam);
    s.features.push_back(std::move(features));
    s.point_ids.push_back(std::move(ids));
  }
  return s;
}

// A camera walking along +y and looking along it, down a corridor of textured
// walls (x = +-3..6 m) with a floor and ceiling band: a survey walk's pure
// forward motion, where the baseline lies along the optical axis.
inline SyntheticScene MakeForwardScene(int num_frames, int frame_step,
                                       double step_m, unsigned seed) {
  std::mt19937 rng(seed);
  SyntheticScene s;
  const double length = num_frames * step_m;
  std::uniform_real_distribution<double> side(3, 6), along(-2, length + 30),
      height(-1.5, 4), lateral(-3, 3);
  std::bernoulli_distribution on_wall(0.8), left(0.5);
  std::uniform_int_distribution<int> byte(0, 120), jitter(-4, 4);
  std::normal_distribution<double> noise(0, 0.3);
  const int n_points = 150 * num_frames;
  DescriptorMatrix descriptors(n_points, kDescriptorDim);
  for (int i = 0; i < n_points; ++i) {
    if (on_wall(rng)) {
      s.points.emplace_back(left(rng) ? -side(rng) : side(rng), along(rng),
                            height(rng));
    } else {
      s.points.emplace_back(lateral(rng), along(rng), -1.5);
    }
    for (int k = 0; k < kDescriptorDim; ++k)
      descriptors(i, k) = uint8_t(byte(rng));
  }
  Eigen::Matrix3d r;  // Camera z to world +y, camera x to +x, camera y down.
  r.col(0) = Eigen::Vector3d::UnitX();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitY();
  for (int f = 0; f < num_frames; ++f) {
    const Rigid3d world_from_cam(r, Eigen::Vector3d(0, f * step_m, 0));
    const Rigid3d cam_from_world = world_from_cam.Inverse();
    FrameFeatures features;
    std::vector<int> ids;
    for (int i = 0; i < n_points; ++i) {
      const Eigen::Vector3d p = cam_from_world * s.points[i];
      if (p.z() < 1.0) continue;
      const auto uv = s.camera.Project(p);
      if (!uv || !s.camera.InImage(*uv, 2.0)) continue;
      Keypoint k;
      k.xy = Eigen::Vector2f(float(uv->x() + noise(rng)),
                             float(uv->y() + noise(rng)));
      k.scale = 4.0f;
      ids.push_back(i);
      features.keypoints.push_back(k);
    }
    features.descriptors.resize(static_cast<Eigen::Index>(ids.size()),
                                kDescriptorDim);
    for (size_t k = 0; k < ids.size(); ++k) {
      for (int d = 0; d < kDescriptorDim; ++d) {
        features.descriptors(k, d) =
            uint8_t(std::clamp(descriptors(ids[k], d) + jitter(rng), 0, 255));
      }
    }
    s.frame_indices.push_back(f * frame_step);
    s.world_from_cam.push_back(world_from_cam);
    s.features.push_back(std::move(features));
    s.point_ids.push_back(std::move(ids));
  }
  return s;
}

}  // namespace vl::testing
