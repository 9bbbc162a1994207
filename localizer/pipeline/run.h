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

// Which pose a real-time run publishes for a processed frame.
enum class Publish {
  kEstimate,   // The filter's estimate at the frame's time.
  kPredicted,  // That estimate predicted by the filter to the publish time.
};
// "estimate" or "predicted"; ParsePublish throws ConfigError for others.
std::string ToString(Publish publish);
Publish ParsePublish(const std::string& name);

struct RunOptions {
  // Frames arrive at the video's rate by the wall clock; a frame that finds
  // the input queue full is dropped (status "dropped").
  bool realtime = false;
  // Emulated device slowdown (>= 1, real time): the clock runs this many
  // times faster, so every stage's cost relative to the frame interval grows
  // by this factor, as on a device this many times slower than this machine.
  double slowdown = 1.0;
  int queue_frames = 2;  // Input queue capacity in real-time mode, frames.
  // A frame arriving at a full queue: evicts the oldest queued frame (the
  // localizer always works on the newest), or else is dropped itself.
  bool drop_stale = false;
  // What a real-time run publishes. The prediction to the present: a pose is
  // at least one frame's processing old when shown, more on a slow device,
  // and the filter's velocity carries it most of that way (docs/realtime.md).
  Publish publish = Publish::kPredicted;
  // Frames decoded, as grey images, before the real-time clock starts: a
  // device's camera hands frames over decoded, and decoding them here, at up
  // to `slowdown` times the video's rate, would spend the emulated device's
  // CPUs. Frames after these (a long video; 1800 grey 1280x720 frames are
  // 1.6 GB) are decoded live, on the device's budget. 0 decodes all live.
  int preload_frames = 1800;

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
  bool realtime = false;     // Frames were played by the (sped-up) wall clock.
  double slowdown = 1.0;     // Device slowdown emulated (1 offline).
  LateMatches late_matches;  // Asynchronous matches joined late / discarded.
  // The compute budget the run had: CPUs in the affinity mask, the
  // localizer's pool workers and OpenCV's threads.
  int cpus = 0;
  int threads = 0;
  int opencv_threads = 0;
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
// TIMING.json per docs/outputs.md: frames, frames_with_pose, poses_per_s
// (wall clock), device_poses_per_s, slowdown, latency_ms {median, p95} in
// device milliseconds, stages {read|extract|match|track|pose|filter: {count,
// mean_ms, median_ms, p95_ms, max_ms}} in this machine's milliseconds,
// late_matches {count, discarded}, the budget (cpus, threads,
// opencv_threads), plus realtime and dropped frames.
std::string TimingJson(const RunSummary& run);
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
                     const std::string& comment);

}  // namespace vl
