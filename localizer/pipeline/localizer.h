#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "localizer/base/thread_pool.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/features/sift.h"
#include "localizer/filter/pose_filter.h"
#include "localizer/geometry/camera.h"
#include "localizer/model/model.h"
#include "localizer/model/model_index.h"
#include "localizer/pose/pnp.h"
#include "localizer/tracking/klt_tracker.h"

namespace vl {

struct LocalizerOptions {
  TrackerOptions tracker;
  SelectionOptions selection;
  PnpOptions pnp;
  FilterOptions filter;
  SiftOptions sift;  // Query features (tiled by default, see ctor).
  ModelIndexOptions index;
  double match_ratio = 0.8;  // Lowe's ratio test for 2D-3D matches (0, 1].
  // Frames are matched resized by this factor, (0, 1]; SIFT's cost falls with
  // the area, at the price of the finest-scale features (real-time mode).
  double match_scale = 1.0;
  int match_every = 5;  // Match every N-th frame (deterministic mode).
  // Also match a frame when fewer points than this are tracked (deterministic
  // mode; in asynchronous mode the worker matches whenever it is idle).
  int rematch_below = 40;
  bool asynchronous = false;  // Match on a pool worker; results join late.
  // Whether asynchronous matching also splits its SIFT tiles and searches
  // over the pool. Off: it keeps to its one worker, leaving the other cores to
  // tracking and the pose (on 2 cores, splitting starved them).
  bool async_match_parallel = false;
  int buffer_frames = 30;  // Recent frames kept to carry late matches forward.
  // Tracking set cap (best descriptor distance kept); 3x the PnP's top k
  // leaves room for gating and PnP outliers at half the tracking cost of 600.
  int max_tracked = 300;
  // Stills (intermittent queries): every frame matched on its own, no tracking
  // or filtering across frames.
  bool stills = false;
  int lost_after_frames =
      15;             // Frames without a PnP pose before tracking is lost.
  uint64_t seed = 0;  // Seeds RANSAC (per frame: seed + frame index).

  LocalizerOptions();
  void Check() const;
};

// Wall-clock milliseconds of each stage for one frame (0 if not run).
struct StageTimes {
  double extract = 0.0;
  double match = 0.0;
  double track = 0.0;
  double pose = 0.0;
  double filter = 0.0;
};

struct FrameResult {
  int index = 0;
  double t = 0.0;  // Seconds from the video start.
  // "ok" (pose accepted by the filter), "rejected" (PnP pose outside the
  // filter's gate), "too_few", "no_consensus", "degenerate" (PnP statuses),
  // "dropped" (real-time frame not processed).
  std::string status;
  int tracked = 0;  // Points in the tracking set after tracking this frame.
  int matched = 0;  // 2D-3D matches that joined the set on this frame.
  int gated = 0;    // Correspondences handed to PnP after gating and top-k.
  int inliers = 0;  // PnP inliers.
  StageTimes ms;
  std::optional<Rigid3d> raw_world_from_cam;       // PnP pose.
  std::optional<Rigid3d> filtered_world_from_cam;  // Kalman filter pose.
  int matched_frame =
      -1;  // Frame whose matches joined on this frame; -1 if none.
  // Frame arrival to pose: by the wall clock in real-time runs, from reading
  // the frame otherwise.
  double latency_ms = 0.0;
  std::string
      nearest_location;  // Model's nearest named location; empty if none.
};

// The per-frame localizer: tracks a set of 2D-3D correspondences from frame
// to frame, adds matches of sampled frames, estimates the pose with RANSAC
// PnP and smooths it with a Kalman filter. Frames must come in order.
class Localizer {
 public:
  // `model` and `pool` must outlive the localizer; `camera` is the query
  // camera (its size must match the frames).
  Localizer(const Model& model, const Camera& camera,
            const LocalizerOptions& options, ThreadPool* pool);
  ~Localizer();
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  FrameResult Process(const Frame& frame);
  // Waits for matching in flight (asynchronous mode).
  void Finish();

  // Asynchronous matching jobs finished so far; WaitForMatchingJobs blocks
  // (without spinning) until at least `count` have. Safe from any thread.
  int matching_jobs_completed() const { return jobs_done_.load(); }
  void WaitForMatchingJobs(int count) const;

  const std::vector<TrackedPoint>& tracking_set() const { return set_; }
  const std::vector<int>& last_inliers() const {
    return last_inliers_;
  }  // Into set.

 private:
  struct MatchJob {
    int frame_index = 0;               // Frame matched.
    int at_frame = 0;                  // Frame the points have reached.
    TrackingFrame at;                  // That frame's pyramid.
    std::vector<TrackedPoint> points;  // At at_frame.
    double extract_ms = 0.0;
    double match_ms = 0.0;
  };
  struct Buffered {
    int index = 0;
    TrackingFrame frame;
  };

  MatchJob Match(int frame_index, const Image& image, ThreadPool* pool) const;
  // On the worker: tracks a job's points through the frames buffered since,
  // until it has caught up with the processing thread.
  void CarryForward(MatchJob* job) const;
  // Carries a job's points forward through the buffer to `current` and
  // merges them into the set; returns how many joined.
  int Join(MatchJob job, const TrackingFrame& current, int current_index,
           double* track_ms);
  void Merge(std::vector<TrackedPoint> points);

  const Model& model_;
  Camera camera_;
  LocalizerOptions options_;
  ThreadPool* pool_;
  std::unique_ptr<ModelIndex> index_;
  std::vector<Eigen::Vector3d> world_points_;
  PoseFilter filter_;

  std::vector<TrackedPoint> set_;
  std::vector<int> last_inliers_;
  // Written by the processing thread only, under the mutex; the matching
  // worker reads it under the mutex.
  mutable std::mutex buffer_mutex_;
  std::deque<Buffered> buffer_;
  std::optional<std::future<MatchJob>> in_flight_;
  mutable std::atomic<int> jobs_done_{0};
  bool have_previous_ = false;
  double previous_t_ = 0.0;
  int frames_without_pose_ = 0;
  bool lost_ = true;
};

}  // namespace vl
