#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl {

// One 2D-3D correspondence for PnP.
struct Correspondence {
  Eigen::Vector2d xy =
      Eigen::Vector2d::Zero();  // Pixels (distorted, as observed).
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // World point.
  float descriptor_distance = 0.0f;               // Lower is better.
  int64_t point_id = -1;                          // Model point id; -1 if none.
};

struct SelectionOptions {
  double gate_px =
      10.0;         // Max reprojection error against the prediction, pixels.
  int top_k = 100;  // Keep at most this many, by descriptor distance.

  void Check() const;
};

// Indices into `correspondences` to hand to PnP: those whose reprojection
// through `predicted_cam_from_world` lies within gate_px (no gate without a
// prediction; points behind the predicted camera fail it), then the top_k with
// the smallest descriptor distance (ties by index, so the result is stable).
// Returned in ascending descriptor distance.
std::vector<int> SelectCorrespondences(
    const std::vector<Correspondence>& correspondences, const Camera& camera,
    const std::optional<Rigid3d>& predicted_cam_from_world,
    const SelectionOptions& options);

// Pixel projection with the camera's distortion; nullopt behind the camera.
// Uses only the camera's fields (no dependency on camera.cc).
std::optional<Eigen::Vector2d> ProjectPoint(const Camera& camera,
                                            const Rigid3d& cam_from_world,
                                            const Eigen::Vector3d& xyz);

}  // namespace vl
