#pragma once

#include <random>
#include <vector>

#include "localizer/pose/correspondences.h"

namespace vl::testing {

inline Camera TestCamera() {
  return Camera::Pinhole(1280, 720, 900, 900, 639.5, 359.5);
}

// A camera a few metres from the origin looking roughly at it.
inline Rigid3d TestCamFromWorld() {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()));
  return Rigid3d(r, Eigen::Vector3d(0.3, -0.2, 8.0));
}

// `n` correspondences seen by `cam_from_world`, pixels with noise_px Gaussian
// noise; a fraction `outliers` of them get a random pixel instead. Outliers
// have larger descriptor distances on average, like real mismatches.
inline std::vector<Correspondence> SyntheticCorrespondences(
    int n, double outliers, double noise_px, const Rigid3d& cam_from_world,
    unsigned seed, std::vector<bool>* is_outlier = nullptr) {
  const Camera camera = TestCamera();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  std::vector<Correspondence> out;
  if (is_outlier) is_outlier->clear();
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector2d uv(u(rng) * (camera.width - 1),
                             u(rng) * (camera.height - 1));
    const double depth = 3.0 + 12.0 * u(rng);
    const Eigen::Vector3d ray((uv.x() - camera.cx) / camera.fx,
                              (uv.y() - camera.cy) / camera.fy, 1.0);
    Correspondence c;
    c.xyz = world_from_cam * (ray * depth);
    const bool bad = u(rng) < outliers;
    c.xy = bad ? Eigen::Vector2d(u(rng) * (camera.width - 1),
                                 u(rng) * (camera.height - 1))
               : uv + Eigen::Vector2d(noise(rng), noise(rng));
    c.descriptor_distance =
        static_cast<float>(bad ? 150 + 150 * u(rng) : 200 * u(rng));
    c.point_id = static_cast<int64_t>(out.size());
    out.push_back(c);
    if (is_outlier) is_outlier->push_back(bad);
  }
  return out;
}

}  // namespace vl::testing
