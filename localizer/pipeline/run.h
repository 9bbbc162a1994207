#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "localizer/base/progress.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/geometry/trajectory_io.h"
#include "localizer/geometry/tum.h"
#include "localizer/pipeline/localizer.h"

namespace vl {

struct RunOptions {
  // Frames arrive at the video's rate by the wall clock; a frame that finds
  // the input queue full is dropped (status "dropped").
  bool realtime = false;
  double clock_scale =
      1.0;               // Real-time clock speed-up (2 = twice as fast), > 0.
  int queue_frames = 2;  // Input queue capacity in real-time mode, frames.

  // The defaults with the pacing's preset applied (see ApplyMode).
  static RunOptions ForMode(Pacing pacing);
  // Sets `realtime` for the pacing, leaving the other fields as they are.
  void ApplyMode(Pacing pacing);
  void Check() const;
};

struct RunSummary {
  std::vector<FrameResult> frames;  // Every frame of the source, in order.
  // Wall-clock seconds from the start to the last frame's result.
  double wall_s = 0.0;
};

// Feeds every frame of `source` to `localizer` (deterministically, or by the
// wall clock with a reader thread and a bounded queue) and collects results.
// `on_frame`, if set, sees each processed frame right after Process (on the
// processing thread, while localizer.tracking_set() describes that frame).
using FrameCallback = std::function<void(const Frame&, const FrameResult&)>;
RunSummary RunLocalizer(FrameSource& source, Localizer& localizer,
                        const RunOptions& options,
                        const ProgressCallback& progress,
                        const FrameCallback& on_frame = nullptr);

// Filtered poses as a trajectory (frames without a pose have none). With
// `frame_names` (one per frame of the source, e.g. an image folder's file
// names), each pose is named after its frame.
Trajectory FilteredTrajectory(const RunSummary& run,
                              const std::vector<std::string>& frame_names = {});
// TIMING.json per docs/outputs.md: frames, frames_with_pose, poses_per_s,
// latency_ms {median, p95}, stages {extract|match|track|pose|filter: {count,
// mean_ms, median_ms, p95_ms, max_ms}}, plus realtime and dropped frames.
std::string TimingJson(const RunSummary& run, bool realtime);
// One CSV line per frame (see the header written), atomically.
void WriteDiagnosticsCsv(const std::filesystem::path& path,
                         const RunSummary& run);
// Frames with a PnP (raw) pose.
int FramesWithRawPose(const RunSummary& run);

// The files a localization run writes; an empty path is not written.
struct RunOutputPaths {
  std::filesystem::path trajectory;   // Filtered poses.
  std::filesystem::path diagnostics;  // Per-frame CSV (WriteDiagnosticsCsv).
  std::filesystem::path timing;       // TIMING.json (TimingJson).
  // TUM, KITTI (times beside it) or visuallocalization.net results
  // (docs/trajectory.md).
  TrajectoryFormat trajectory_format = TrajectoryFormat::kTum;
  // One name per source frame (an image folder's file names), naming the
  // poses; empty for a video.
  std::vector<std::string> frame_names;
};
// Writes each output atomically; `comment` heads the trajectory.
void WriteRunOutputs(const RunSummary& run, const RunOutputPaths& paths,
                     bool realtime, const std::string& comment);

}  // namespace vl
