#include "localizer/sfm/reconstruction.h"

#include <cstdio>
#include <string_view>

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
  constexpr std::string_view kPrefix = "frame_", kSuffix = ".png";
  const std::string_view n(name);
  if (n.size() <= kPrefix.size() + kSuffix.size() || !n.starts_with(kPrefix) ||
      !n.ends_with(kSuffix)) {
    return -1;
  }
  const std::string_view digits =
      n.substr(kPrefix.size(), n.size() - kPrefix.size() - kSuffix.size());
  if (digits.size() > 9) return -1;
  int value = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return -1;
    value = value * 10 + (c - '0');
  }
  return value;
}

}  // namespace vl
