#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vl {

// SIFT descriptors as OpenCV computes them (128 floats, each in [0, 255]),
// stored as bytes: one row of 128 per keypoint.
constexpr int kDescriptorDim = 128;
using DescriptorMatrix =
    Eigen::Matrix<uint8_t, Eigen::Dynamic, kDescriptorDim, Eigen::RowMajor>;

struct Keypoint {
  Eigen::Vector2f xy;  // Pixels, pixel-centre convention (docs/frames.md).
  float scale = 0.0f;  // Keypoint size (diameter), pixels.
  float angle = 0.0f;  // Orientation, degrees.
  float response = 0.0f;
};

struct FrameFeatures {
  std::vector<Keypoint> keypoints;
  DescriptorMatrix descriptors;  // keypoints.size() rows.
};

}  // namespace vl
