#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace vl {

// One pipeline stage of vl-localize's TIMING.json (docs/outputs.md).
struct StageTiming {
  int count = 0;
  double mean_ms = 0.0;    // Milliseconds.
  double median_ms = 0.0;  // Milliseconds.
  double p95_ms = 0.0;     // Milliseconds.
  double max_ms = 0.0;     // Milliseconds.
};

struct TimingSummary {
  int frames = 0;
  int frames_with_pose = 0;
  double poses_per_s = 0.0;        // Wall clock.
  double latency_median_ms = 0.0;  // Frame arrival to pose, milliseconds.
  double latency_p95_ms = 0.0;     // Milliseconds.
  std::map<std::string, StageTiming> stages;  // By stage name.
  // Real-time runs (docs/realtime.md); offline: false, 1 and 0.
  bool realtime = false;
  double slowdown = 1.0;            // Device slowdown emulated.
  double device_poses_per_s = 0.0;  // Per emulated device second.
  int frames_dropped = 0;
  int late_matches = 0;            // Matches joined after their frame.
  int late_matches_discarded = 0;  // Of them lost: their frame had gone.
};

// Parses TIMING.json text; `source` names it in errors. Keys beyond
// docs/outputs.md's are ignored and missing optional ones stay 0, so newer
// localizers still parse; malformed JSON or a wrong type throws FileError
// naming `source`.
TimingSummary ParseTiming(const std::string& text, const std::string& source);
TimingSummary ReadTiming(const std::filesystem::path& path);

}  // namespace vl
