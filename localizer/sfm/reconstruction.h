#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl {

// A sparse reconstruction as COLMAP's mapper leaves it, in vl's types. Frames
// are identified by their index in the source video.
struct ReconstructedImage {
  int frame_index = 0;
  Rigid3d cam_from_world;  // World = the reconstruction's own (model) frame.
};

struct TrackElement {
  int frame_index = 0;     // Video frame the observation is in.
  int keypoint_index = 0;  // Into that frame's FrameFeatures.
};

struct ReconstructedPoint {
  Eigen::Vector3d xyz;     // Model frame.
  double error_px = 0.0;   // Mean reprojection error.
  std::vector<TrackElement> track;
};

struct Reconstruction {
  Camera camera;
  std::map<int, ReconstructedImage> images;  // By frame index.
  std::vector<ReconstructedPoint> points;
};

}  // namespace vl
