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
  // The observed keypoint, pixels (pixel-centre convention); filled by
  // ReadColmapBinaryModel and used by bundle adjustment.
  Eigen::Vector2f xy = Eigen::Vector2f::Zero();
};

struct ReconstructedPoint {
  Eigen::Vector3d xyz;    // Model frame.
  double error_px = 0.0;  // Mean reprojection error.
  std::vector<TrackElement> track;
};

struct Reconstruction {
  Camera camera;
  std::map<int, ReconstructedImage> images;  // By frame index.
  std::vector<ReconstructedPoint> points;
};

}  // namespace vl

namespace vl {

// Summary figures of a reconstruction, as vl-build reports them.
struct ReconstructionStats {
  int registered_frames = 0;
  int points = 0;
  int observations = 0;
  double mean_track_length = 0.0;           // Observations per point.
  double mean_reprojection_error_px = 0.0;  // Mean of the points' error_px.
};

ReconstructionStats ComputeStats(const Reconstruction& reconstruction);

// Image names used in COLMAP databases and models: "frame_000123.png" for
// frame 123. FrameIndexFromImageName returns -1 for a name not in that form.
std::string ImageNameForFrame(int frame_index);
int FrameIndexFromImageName(const std::string& name);

}  // namespace vl
