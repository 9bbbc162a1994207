#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <future>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "localizer/base/thread_pool.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/features/sift.h"
#include "localizer/filter/pose_filter.h"
#include "localizer/geometry/camera.h"
#include "localizer/model/model.h"
#include "localizer/model/model_index.h"
#include "localizer/pose/pnp.h"
#include "localizer/tracking/klt_tracker.h"

namespace vl {

// How frames reach the localizer.
enum class Pacing {
  kOffline,   // Read as fast as they are processed; results are reproducible.
  kRealtime,  // Played by the wall clock; a frame finding the queue full drops.
};

// What the frames are.
enum class QueryKind {
  kVideo,   // Consecutive frames: tracked, filtered, matched every few frames.
  kStills,  // Intermittent stills: each localized from its own matches.
};

// A dataset query's kind: "intermittent" sequences are stills.
QueryKind QueryKindOf(const Sequence& sequence);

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
  // If > 0, frames are matched resized to about this many pixels (never
  // enlarged, never above match_scale): a fixed matching cost whatever the
  // video's size. 120k pixels (448x252 of a 1280x720 frame) halves SIFT and
  // search against half scale and localizes as accurately offline on the
  // synthetic street and cafe; on a slow device a match's points reach the
  // present sooner.
  double match_pixels = 0.0;
  int match_every = 5;  // Match every N-th frame (deterministic mode).
  // Also match a frame when fewer points than this are tracked (deterministic
  // mode; in asynchronous mode the worker matches whenever it is idle).
  int rematch_below = 40;
  // Also match a frame on which tracking lost more than this fraction of the
  // set (deterministic mode): image motion KLT keeps up with badly, as a
  // car's at 5 fps, whose poses between matches drift. 1: never (default;
  // localize/README.md says what 0.1 does on KITTI 07 and the streets).
  double rematch_lost_fraction = 1.0;
  bool asynchronous = false;  // Match on a pool worker; results join late.
  // Whether asynchronous matching also splits its SIFT tiles and searches
  // over the pool. Off: it keeps to its one worker, leaving the other cores to
  // tracking and the pose (on 2 cores, splitting starved them), except while
  // nothing is tracked, when it takes the pool.
  bool async_match_parallel = false;
  // Most frames kept to carry late matches forward (a memory bound: about
  // 6 MB each at 1280x720). The buffer keeps every frame processed since
  // the frame the matching worker has reached, so a match is lost only when
  // it lags by more than this.
  int buffer_frames = 120;
  // Late matches are carried forward to the current frame in hops of at
  // most this much video time, skipping the buffered frames in between
  // (seconds; 0 visits every buffered frame).
  double carry_hop_s = 0.2;
  // Each point's tracking search starts where its model point projects with
  // the frame's predicted pose (a late match's hop: that frame's estimate),
  // so that a slow device's large steps between frames stay trackable.
  bool predict_tracking = false;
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
  // The defaults with the mode's preset applied (see ApplyMode).
  static LocalizerOptions ForMode(Pacing pacing, QueryKind kind);
  // The factor frames of `width` x `height` are matched at.
  double MatchScaleFor(int width, int height) const;
  // Sets the fields a mode decides, leaving the others as they are:
  // - a real-time video matches asynchronously on a pool worker (late matches
  //   are tracked forward), resized to match_pixels so that SIFT keeps up,
  //   and seeds tracking by the predicted pose;
  // - stills are matched synchronously, each on its own: with nothing to
  //   track between arrivals, a match finishing after the next still arrives
  //   is of no use (in real time, stills arriving meanwhile drop); real-time
  //   stills are resized for matching too;
  // - an offline video matches synchronously every match_every frames, at
  //   full scale.
  void ApplyMode(Pacing pacing, QueryKind kind);
  void Check() const;
};

// Wall-clock milliseconds of each localizer stage for one frame (0 if not
// run).
struct FrameStageMs {
  double read = 0.0;  // Reading (decoding) the frame, on the reader.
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
  // "dropped" (real-time frame not processed), "waiting" (real time, nothing
  // tracked while a match is in flight: the frame was not kept).
  std::string status;
  int tracked = 0;  // Points in the tracking set after tracking this frame.
  int matched = 0;  // 2D-3D matches that joined the set on this frame.
  int gated = 0;    // Correspondences handed to PnP after gating and top-k.
  int inliers = 0;  // PnP inliers.
  FrameStageMs ms;
  std::optional<Rigid3d> raw_world_from_cam;       // PnP pose.
  std::optional<Rigid3d> filtered_world_from_cam;  // Kalman filter pose.
  int matched_frame =
      -1;  // Frame whose matches joined on this frame; -1 if none.
  // Frame arrival to pose: on the emulated device clock in real-time runs
  // (wall clock times the slowdown), from reading the frame otherwise.
  double latency_ms = 0.0;
  // Real time: device-clock seconds from the video start at which the pose
  // was published; NaN offline or without a pose.
  double published_t = std::numeric_limits<double>::quiet_NaN();
  std::optional<Rigid3d> published_world_from_cam;  // The pose published.
  std::string
      nearest_location;  // Model's nearest named location; empty if none.
};

// Asynchronous matches (real time) joined after the frame they were computed
// on, and those of them lost because that frame had left the buffer.
struct LateMatches {
  int count = 0;
  int discarded = 0;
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

  // The filter's pose `ahead_s` seconds after the last processed frame (its
  // own pose for stills, which are not filtered); nullopt without a pose.
  std::optional<Rigid3d> PredictedPose(double ahead_s) const;
  const LateMatches& late_matches() const { return late_matches_; }
  // Workers of the pool handed in (0 without one).
  int pool_threads() const { return pool_ ? pool_->num_threads() : 0; }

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
    double at_t = 0.0;         // Seconds from the video start of at_frame.
    bool fell_behind = false;  // at_frame left the buffer while carrying.
  };
  // A processed frame, kept for the next frame's tracking and late matches.
  struct Buffered {
    int index = 0;
    double t = 0.0;  // Seconds from the video start.
    TrackingFrame frame;
    // The pose estimated on it (predicted, for the frame being processed);
    // none if none.
    std::optional<Rigid3d> cam_from_world;
  };
  // What the merge-matches step brought into the tracking set on one frame.
  struct MatchStep {
    int matched_frame = -1;   // Frame whose matches joined; -1 if none.
    int joined = 0;           // Points that joined the set.
    double extract_ms = 0.0;  // SIFT on the matched frame.
    double match_ms = 0.0;    // 2D-3D search of the matched frame.
    double track_ms = 0.0;    // Carrying the matches onto this frame.
  };
  // Whether the filter accepted the frame's PnP pose, and its output.
  struct FilterStep {
    std::optional<Rigid3d> world_from_cam;  // Filtered pose; none if none.
    bool rejected = false;  // The PnP pose fell outside the filter's gate.
  };

  // The steps of Process, in order.
  void CheckFrameSize(const Frame& frame) const;
  // Real time, with nothing tracked and a match in flight: the frame cannot
  // be posed, and carrying the match forward needs only frames carry_hop_s
  // apart, so it is skipped, leaving the cores to the match.
  bool WaitingForMatch(double t) const;
  // Stills: nothing carries over from one frame to the next.
  void ForgetPreviousFrames();
  // Track: the set from the previous frame onto `current`.
  void Track(const Buffered& current);
  // Merge-matches: in asynchronous mode, joins the worker's finished job and
  // hands it this frame when idle; otherwise matches this frame when due.
  MatchStep MergeMatches(const Frame& frame, const Buffered& current);
  // Gate and pose: RANSAC PnP on the set's best correspondences near the
  // prediction (on a frame dt seconds after the previous one); drops PnP's
  // outliers from the set.
  void Pose(int frame_index, double dt,
            const std::optional<Rigid3d>& predicted_cam_from_world,
            FrameResult* result);
  // Filter: the PnP pose (if any) through the Kalman filter, `dt` seconds
  // after the previous frame (stills pass it through unfiltered).
  FilterStep Filter(const std::optional<Rigid3d>& raw_world_from_cam, double dt,
                    int frame_index);
  // Tracking loss and re-localisation, from whether PnP gave a pose.
  void UpdateTrackingState(bool posed, int frame_index);
  // Keeps the frame's pyramid for the next frame (and late matches).
  void BufferFrame(Buffered current);

  // Matching jobs.
  bool MatchDue(int frame_index) const;
  MatchJob Match(int frame_index, const Image& image, ThreadPool* pool) const;
  // Hands `frame` to a pool worker (asynchronous mode, none in flight).
  void StartMatchingJob(const Frame& frame, const Buffered& current);
  // Whether the job in flight has finished.
  bool JobFinished() const;
  // The job in flight, if it has finished.
  std::optional<MatchJob> TakeFinishedJob();
  // Tracks a job's points onto `to` (seeded by its pose, if predicting).
  void Hop(MatchJob* job, const Buffered& to) const;
  // Tracks a job's points onto the last of `frames` (newer than its frame,
  // in order), in hops of at most carry_hop_s.
  void CarryThrough(MatchJob* job, const std::vector<Buffered>& frames) const;
  // On the worker: tracks a job's points through the frames buffered since,
  // until it has caught up with the processing thread.
  void CarryForward(MatchJob* job) const;
  // Carries a job's points forward through the buffer to `current` and
  // merges them into the set.
  MatchStep Join(MatchJob job, const Buffered& current);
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
  // The oldest frame the job in flight still needs (the one its points have
  // reached); no buffered frame at or after it is released.
  mutable std::atomic<int> needed_from_{std::numeric_limits<int>::max()};
  LateMatches late_matches_;
  mutable std::atomic<int> jobs_done_{0};
  bool have_previous_ = false;
  int set_before_track_ = 0;  // The set's size before the last Track().
  double previous_t_ = 0.0;
  int frames_without_pose_ = 0;
  bool lost_ = true;
};

}  // namespace vl
