#include "localizer/sfm/reconstruction.h"

#include <cstdio>
#include <regex>

namespace vl {

ReconstructionStats ComputeStats(const Reconstruction& reconstruction) {
  ReconstructionStats stats;
  stats.registered_frames = static_cast<int>(reconstruction.images.size());
  stats.points = static_cast<int>(reconstruction.points.size());
  double error_sum = 0.0;
  for (const ReconstructedPoint& p : reconstruction.points) {
    stats.observations += static_cast<int>(p.track.size());
    error_sum += p.error_px;
  }
  if (stats.points > 0) {
    stats.mean_track_length =
        static_cast<double>(stats.observations) / stats.points;
    stats.mean_reprojection_error_px = error_sum / stats.points;
  }
  return stats;
}

std::string ImageNameForFrame(int frame_index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06d.png", frame_index);
  return name;
}

int FrameIndexFromImageName(const std::string& name) {
  static const std::regex pattern("frame_([0-9]{1,9})\\.png");
  std::smatch match;
  if (!std::regex_match(name, match, pattern)) return -1;
  return std::stoi(match[1].str());
}

}  // namespace vl
