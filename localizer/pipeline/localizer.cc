#include "localizer/pipeline/localizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {

namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now() - start)
      .count();
}

bool ByDistance(const TrackedPoint& a, const TrackedPoint& b) {
  // A total order, so that results do not depend on the order in which
  // features arrive (OpenCV's SIFT collects keypoints from several threads).
  if (a.descriptor_distance != b.descriptor_distance) {
    return a.descriptor_distance < b.descriptor_distance;
  }
  if (a.point_id != b.point_id) return a.point_id < b.point_id;
  if (a.xy.x() != b.xy.x()) return a.xy.x() < b.xy.x();
  return a.xy.y() < b.xy.y();
}

// Whether `a` should replace `b` for the same model point: the more recent
// match wins, then the better one.
bool Preferred(const TrackedPoint& a, const TrackedPoint& b) {
  if (a.matched_frame != b.matched_frame)
    return a.matched_frame > b.matched_frame;
  return ByDistance(a, b);
}

// The set as PnP's correspondences on a frame `dt` seconds after the
// previous one. A rolling shutter saw each point at its row's read-out time,
// not the frame's: it is moved back along its own image motion (its last
// track's step over dt) to where it was at the frame's time. Image motion
// rather than the filter's: it is measured on this frame, point by point,
// while the filter lags a hand-held camera's sway (docs/camera.md).
std::vector<Correspondence> AsCorrespondences(
    const std::vector<TrackedPoint>& set, const Camera& camera, double dt) {
  const bool rolling = camera.readout_s > 0.0 && dt > 0.0;
  std::vector<Correspondence> all;
  all.reserve(set.size());
  for (const TrackedPoint& p : set) {
    Eigen::Vector2d xy = p.xy;
    if (rolling) xy -= (camera.ReadoutOffset(p.xy) / dt) * p.last_step;
    all.push_back({xy, p.xyz, p.descriptor_distance, p.point_id});
  }
  return all;
}

// The correspondences handed to PnP and its estimate.
struct PoseStep {
  std::vector<int> selected;           // Into the tracking set.
  std::vector<Correspondence> chosen;  // The selected correspondences.
  PnpResult estimate;
};

// Gate: the correspondences that project near the predicted pose (all, with
// no prediction), best first, at most top_k.
PoseStep Gate(const std::vector<Correspondence>& all, const Camera& camera,
              const std::optional<Rigid3d>& predicted_cam_from_world,
              const SelectionOptions& selection) {
  PoseStep step;
  step.selected =
      SelectCorrespondences(all, camera, predicted_cam_from_world, selection);
  step.chosen.reserve(step.selected.size());
  for (int i : step.selected) step.chosen.push_back(all[i]);
  return step;
}

// Gate and pose: RANSAC PnP on the gated correspondences. A diverged
// prediction must not lock the localizer out, so a failure under a
// prediction is retried ungated (and kept if that succeeds).
PoseStep EstimateGatedPose(
    const std::vector<Correspondence>& all, const Camera& camera,
    const std::optional<Rigid3d>& predicted_cam_from_world,
    const SelectionOptions& selection, const PnpOptions& pnp) {
  PoseStep step = Gate(all, camera, predicted_cam_from_world, selection);
  step.estimate = EstimatePose(step.chosen, camera, pnp);
  if (!step.estimate.ok() && predicted_cam_from_world) {
    PoseStep retry = Gate(all, camera, std::nullopt, selection);
    retry.estimate = EstimatePose(retry.chosen, camera, pnp);
    if (retry.estimate.ok()) step = std::move(retry);
  }
  return step;
}

// The tracking set without the selected correspondences that PnP rejected.
std::vector<TrackedPoint> WithoutRejected(const std::vector<TrackedPoint>& set,
                                          const PoseStep& pose) {
  std::vector<char> keep(set.size(), 1);
  std::vector<char> inlier(pose.chosen.size(), 0);
  for (int i : pose.estimate.inliers) inlier[i] = 1;
  for (std::size_t j = 0; j < pose.selected.size(); ++j) {
    if (!inlier[j]) keep[pose.selected[j]] = 0;
  }
  std::vector<TrackedPoint> kept;
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (!keep[i]) continue;
    kept.push_back(set[i]);
  }
  return kept;
}

// Indices into `set` of the points that are PnP inliers.
std::vector<int> InliersInSet(const std::vector<TrackedPoint>& set,
                              const PoseStep& pose) {
  std::vector<int64_t> inlier_ids;
  for (int i : pose.estimate.inliers) {
    inlier_ids.push_back(pose.chosen[i].point_id);
  }
  std::vector<int> inliers;
  for (int i = 0; i < static_cast<int>(set.size()); ++i) {
    if (std::find(inlier_ids.begin(), inlier_ids.end(), set[i].point_id) !=
        inlier_ids.end()) {
      inliers.push_back(i);
    }
  }
  return inliers;
}

// Where each point's model point projects with `cam_from_world`: the tracker's
// starting guesses. A point that does not project in front of the camera
// keeps its current position.
std::vector<Eigen::Vector2d> ProjectedPositions(
    const std::vector<TrackedPoint>& points, const Camera& camera,
    const Rigid3d& cam_from_world) {
  std::vector<Eigen::Vector2d> guesses;
  guesses.reserve(points.size());
  for (const TrackedPoint& p : points) {
    const std::optional<Eigen::Vector2d> uv =
        camera.Project(cam_from_world * p.xyz);
    guesses.push_back(uv && uv->allFinite() ? *uv : p.xy);
  }
  return guesses;
}

// The name of the location nearest to `position`; empty if there is none.
std::string NearestLocation(const std::vector<NamedLocation>& locations,
                            const Eigen::Vector3d& position) {
  std::string nearest;
  double best = std::numeric_limits<double>::infinity();
  for (const NamedLocation& location : locations) {
    const double d = (location.position - position).squaredNorm();
    if (d < best) {
      best = d;
      nearest = location.name;
    }
  }
  return nearest;
}

}  // namespace

QueryKind QueryKindOf(const Sequence& sequence) {
  return sequence.kind == "intermittent" ? QueryKind::kStills
                                         : QueryKind::kVideo;
}

LocalizerOptions::LocalizerOptions() {
  // Tiles spread the keypoints over the frame (and over the pool's threads).
  sift.tile_size_px = 384;
  sift.max_features = 3000;
}

LocalizerOptions LocalizerOptions::ForMode(Pacing pacing, QueryKind kind) {
  LocalizerOptions options;
  options.ApplyMode(pacing, kind);
  return options;
}

void LocalizerOptions::ApplyMode(Pacing pacing, QueryKind kind) {
  stills = kind == QueryKind::kStills;
  asynchronous = pacing == Pacing::kRealtime && !stills;
  match_scale = 1.0;
  match_pixels = pacing == Pacing::kRealtime ? 120000.0 : 0.0;
  predict_tracking = asynchronous;
}

double LocalizerOptions::MatchScaleFor(int width, int height) const {
  if (match_pixels <= 0.0 || width <= 0 || height <= 0) return match_scale;
  const double area = static_cast<double>(width) * height;
  return std::min(match_scale, std::sqrt(match_pixels / area));
}

void LocalizerOptions::Check() const {
  tracker.Check();
  selection.Check();
  pnp.Check();
  filter.Check();
  sift.Check();
  index.Check();
  CheckOption(match_ratio > 0.0 && match_ratio <= 1.0,
              "localizer match_ratio must be in (0, 1]");
  CheckOption(match_scale > 0.0 && match_scale <= 1.0,
              "localizer match_scale must be in (0, 1]");
  CheckOption(match_pixels >= 0.0 && std::isfinite(match_pixels),
              "localizer match_pixels must be >= 0");
  CheckOption(match_every >= 1, "localizer match_every must be >= 1");
  CheckOption(rematch_below >= 0, "localizer rematch_below must be >= 0");
  CheckOption(rematch_lost_fraction >= 0.0 && rematch_lost_fraction <= 1.0,
              "localizer rematch_lost_fraction must be in [0, 1]");
  CheckOption(buffer_frames >= 1, "localizer buffer_frames must be >= 1");
  CheckOption(carry_hop_s >= 0.0, "localizer carry_hop_s must be >= 0");
  CheckOption(max_tracked >= selection.top_k,
              "localizer max_tracked must be >= selection top_k");
  CheckOption(lost_after_frames >= 1,
              "localizer lost_after_frames must be >= 1");
}

Localizer::Localizer(const Model& model, const Camera& camera,
                     const LocalizerOptions& options, ThreadPool* pool)
    : model_(model),
      camera_(camera),
      options_(options),
      pool_(pool),
      filter_(options.filter) {
  options_.Check();
  std::string why;
  CheckOption(camera_.IsValid(&why), "query camera is invalid: " + why);
  index_ = std::make_unique<ModelIndex>(model_, options_.index);
  world_points_.reserve(model_.points.size());
  for (std::size_t i = 0; i < model_.points.size(); ++i) {
    world_points_.push_back(model_.WorldPoint(i));
  }
  spdlog::info("localizer: model with {} points, {} descriptors",
               model_.points.size(), index_->size());
  if (options_.asynchronous) {
    // SIFT's first call at a size allocates its pyramids (about 4x a warm
    // call): pay it here, before the clock starts, not on the first frame.
    const double scale = options_.MatchScaleFor(camera_.width, camera_.height);
    const int w =
        std::max(1, static_cast<int>(std::lround(camera_.width * scale)));
    const int h =
        std::max(1, static_cast<int>(std::lround(camera_.height * scale)));
    ExtractSift(Image(w, h, 1), options_.sift, nullptr);
  }
}

Localizer::~Localizer() { Finish(); }

void Localizer::Finish() {
  if (in_flight_) {
    in_flight_->wait();
    in_flight_.reset();
  }
}

void Localizer::WaitForMatchingJobs(int count) const {
  for (int done = jobs_done_.load(); done < count; done = jobs_done_.load()) {
    jobs_done_.wait(done);
  }
}

Localizer::MatchJob Localizer::Match(int frame_index, const Image& image,
                                     ThreadPool* pool) const {
  MatchJob job;
  job.frame_index = frame_index;
  job.at_frame = frame_index;
  auto start = std::chrono::steady_clock::now();
  FrameFeatures features;
  const double scale = options_.MatchScaleFor(image.width(), image.height());
  if (scale < 1.0) {
    cv::Mat small;
    cv::resize(AsMat(image), small, cv::Size(), scale, scale, cv::INTER_AREA);
    features = ExtractSift(ToImage(small), options_.sift, pool);
    // Pixel centres: x_full + 0.5 = (x_small + 0.5) / scale.
    const float inverse = static_cast<float>(1.0 / scale);
    for (Keypoint& k : features.keypoints) {
      k.xy = (k.xy.array() + 0.5f) * inverse - 0.5f;
    }
  } else {
    features = ExtractSift(image, options_.sift, pool);
  }
  job.extract_ms = MsSince(start);
  start = std::chrono::steady_clock::now();
  const std::vector<Match2D3D> matches =
      index_->Match(features.descriptors, options_.match_ratio, pool);
  job.match_ms = MsSince(start);
  job.points.reserve(matches.size());
  for (const Match2D3D& m : matches) {
    TrackedPoint p;
    p.xy = features.keypoints[m.query].xy.cast<double>();
    p.point_id = m.point;
    p.xyz = world_points_[m.point];
    p.descriptor_distance = m.distance;
    p.matched_frame = frame_index;
    job.points.push_back(p);
  }
  // Only the best match of each model point, and only the best max_tracked
  // of those, can stay in the set: carrying the rest forward through
  // buffered frames would be wasted tracking.
  std::sort(job.points.begin(), job.points.end(), ByDistance);
  std::unordered_set<int64_t> seen;
  std::vector<TrackedPoint> best;
  for (const TrackedPoint& p : job.points) {
    if (static_cast<int>(best.size()) == options_.max_tracked) break;
    if (seen.insert(p.point_id).second) best.push_back(p);
  }
  job.points = std::move(best);
  return job;
}

void Localizer::Merge(std::vector<TrackedPoint> points) {
  // A fresh match replaces a tracked point of the same model point; two image
  // points claiming one model point keep the better descriptor distance.
  std::unordered_map<int64_t, std::size_t> slot;
  std::vector<TrackedPoint> merged;
  merged.reserve(set_.size() + points.size());
  auto add = [&](const TrackedPoint& p) {
    const auto [it, inserted] = slot.emplace(p.point_id, merged.size());
    if (inserted) {
      merged.push_back(p);
    } else if (Preferred(p, merged[it->second])) {
      merged[it->second] = p;
    }
  };
  for (const TrackedPoint& p : set_) add(p);
  for (const TrackedPoint& p : points) add(p);
  std::sort(merged.begin(), merged.end(), ByDistance);
  if (static_cast<int>(merged.size()) > options_.max_tracked) {
    merged.resize(options_.max_tracked);
  }
  set_ = std::move(merged);
}

void Localizer::Hop(MatchJob* job, const Buffered& to) const {
  if (options_.predict_tracking && to.cam_from_world) {
    job->points = TrackPoints(job->at, to.frame, job->points, options_.tracker,
                              ProjectedPositions(job->points, camera_,
                                                 *to.cam_from_world))
                      .points;
  } else {
    job->points =
        TrackPoints(job->at, to.frame, job->points, options_.tracker).points;
  }
  job->at = to.frame;
  job->at_frame = to.index;
  job->at_t = to.t;
}

void Localizer::CarryThrough(MatchJob* job,
                             const std::vector<Buffered>& frames) const {
  // Each hop goes as far as carry_hop_s allows (at least one frame): the
  // frames in between cost tracking and add nothing.
  for (std::size_t i = 0; i < frames.size() && !job->points.empty();) {
    std::size_t to = i;
    while (to + 1 < frames.size() &&
           frames[to + 1].t - job->at_t <= options_.carry_hop_s) {
      ++to;
    }
    Hop(job, frames[to]);
    needed_from_ = job->at_frame;  // The frames before it can go.
    i = to + 1;
  }
}

void Localizer::CarryForward(MatchJob* job) const {
  // Rounds, as the processing thread buffers more frames meanwhile; bounded,
  // in case this worker is slower than the video.
  for (int round = 0; round < 4 && !job->points.empty(); ++round) {
    std::vector<Buffered> newer;
    bool fell_out = false;
    {
      std::lock_guard lock(buffer_mutex_);
      // at_frame has left the buffer (a matched frame not buffered yet is
      // newer than every buffered one): the gap is too long to track across.
      fell_out = !buffer_.empty() && buffer_.front().index > job->at_frame;
      for (const Buffered& b : buffer_) {
        if (b.index > job->at_frame) newer.push_back(b);
      }
    }
    if (fell_out) {
      spdlog::debug("localizer: matches of frame {} fell behind the buffer",
                    job->frame_index);
      job->points.clear();
      job->fell_behind = true;
      break;
    }
    if (newer.empty()) break;
    CarryThrough(job, newer);
  }
}

Localizer::MatchStep Localizer::Join(MatchJob job, const Buffered& current) {
  MatchStep step;
  step.extract_ms = job.extract_ms;
  step.match_ms = job.match_ms;
  step.matched_frame = job.frame_index;
  const auto start = std::chrono::steady_clock::now();
  if (job.frame_index != current.index) ++late_matches_.count;
  if (job.fell_behind) ++late_matches_.discarded;
  if (job.at_frame != current.index && !job.points.empty()) {
    // Only this thread writes the buffer: reading it needs no lock.
    auto it = std::find_if(
        buffer_.begin(), buffer_.end(),
        [&](const Buffered& b) { return b.index == job.at_frame; });
    if (it == buffer_.end()) {
      spdlog::debug("localizer: matches of frame {} arrived too late",
                    job.frame_index);
      ++late_matches_.discarded;
      return step;
    }
    // Through the buffered frames after it, then onto the current one.
    std::vector<Buffered> frames(std::next(it), buffer_.end());
    frames.push_back(current);
    CarryThrough(&job, frames);
  }
  step.track_ms = MsSince(start);
  step.joined = static_cast<int>(job.points.size());
  Merge(std::move(job.points));
  return step;
}

void Localizer::CheckFrameSize(const Frame& frame) const {
  CheckOption(frame.image.width() == camera_.width &&
                  frame.image.height() == camera_.height,
              "frame " + std::to_string(frame.index) + " is " +
                  std::to_string(frame.image.width()) + "x" +
                  std::to_string(frame.image.height()) + " but the camera is " +
                  std::to_string(camera_.width) + "x" +
                  std::to_string(camera_.height));
}

void Localizer::ForgetPreviousFrames() {
  set_.clear();
  std::lock_guard lock(buffer_mutex_);
  buffer_.clear();
  have_previous_ = false;
  filter_.Reset();
}

void Localizer::Track(const Buffered& current) {
  set_before_track_ = static_cast<int>(set_.size());
  if (!have_previous_ || set_.empty()) return;
  const TrackingFrame& previous = buffer_.back().frame;
  if (options_.predict_tracking && current.cam_from_world) {
    set_ =
        TrackPoints(previous, current.frame, set_, options_.tracker,
                    ProjectedPositions(set_, camera_, *current.cam_from_world))
            .points;
  } else {
    set_ = TrackPoints(previous, current.frame, set_, options_.tracker).points;
  }
}

bool Localizer::MatchDue(int frame_index) const {
  return options_.stills || frame_index % options_.match_every == 0 ||
         static_cast<int>(set_.size()) < options_.rematch_below ||
         set_.size() < (1.0 - options_.rematch_lost_fraction) *
                           static_cast<double>(set_before_track_);
}

bool Localizer::JobFinished() const {
  return in_flight_ && in_flight_->wait_for(std::chrono::seconds(0)) ==
                           std::future_status::ready;
}

bool Localizer::WaitingForMatch(double t) const {
  // Frames half a hop apart keep every hop within carry_hop_s (at 10 fps
  // and more); only this thread writes the buffer.
  return options_.asynchronous && set_.empty() && in_flight_ &&
         !JobFinished() && have_previous_ && !buffer_.empty() &&
         t - buffer_.back().t < 0.5 * options_.carry_hop_s;
}

std::optional<Localizer::MatchJob> Localizer::TakeFinishedJob() {
  if (!JobFinished()) return std::nullopt;
  MatchJob job = in_flight_->get();
  in_flight_.reset();
  // Join still needs the buffer from job.at_frame: nothing is released
  // until this frame is buffered, after the join.
  needed_from_ = std::numeric_limits<int>::max();
  return job;
}

void Localizer::StartMatchingJob(const Frame& frame, const Buffered& current) {
  // With nothing tracked the processing thread is idle (it only builds
  // pyramids): the job takes the whole pool, so that the first pose, or the
  // first after a loss, comes sooner.
  ThreadPool* match_pool =
      options_.async_match_parallel || set_.empty() ? pool_ : nullptr;
  auto job = [this, index = frame.index, image = frame.image,
              at = current.frame, at_t = current.t, match_pool] {
    MatchJob done = Match(index, image, match_pool);
    done.at = at;
    done.at_t = at_t;
    CarryForward(&done);
    ++jobs_done_;
    jobs_done_.notify_all();
    return done;
  };
  needed_from_ = frame.index;
  in_flight_ = pool_ ? pool_->Submit(job) : std::async(std::launch::async, job);
}

Localizer::MatchStep Localizer::MergeMatches(const Frame& frame,
                                             const Buffered& current) {
  MatchStep step;
  if (options_.asynchronous) {
    // Late results of the worker join now; the worker sees only the frames
    // it can keep up with.
    if (std::optional<MatchJob> job = TakeFinishedJob()) {
      step = Join(std::move(*job), current);
    }
    if (!in_flight_) StartMatchingJob(frame, current);
  } else if (MatchDue(frame.index)) {
    step = Join(Match(frame.index, frame.image, pool_), current);
  }
  return step;
}

Localizer::FilterStep Localizer::Filter(
    const std::optional<Rigid3d>& raw_world_from_cam, double dt,
    int frame_index) {
  FilterStep step;
  if (options_.stills) {
    step.world_from_cam = raw_world_from_cam;
    return step;
  }
  filter_.Predict(dt);
  if (raw_world_from_cam) {
    const FilterUpdate update = filter_.Update(*raw_world_from_cam);
    step.rejected = update.outcome == FilterOutcome::kRejected;
    if (update.outcome == FilterOutcome::kReinitialised) {
      spdlog::info("localizer: filter re-initialised at frame {}", frame_index);
    }
  }
  step.world_from_cam = filter_.Pose();
  return step;
}

void Localizer::UpdateTrackingState(bool posed, int frame_index) {
  // Tracking loss and re-localisation are events, not errors.
  if (posed) {
    if (lost_) spdlog::info("localizer: localized at frame {}", frame_index);
    lost_ = false;
    frames_without_pose_ = 0;
  } else if (++frames_without_pose_ >= options_.lost_after_frames && !lost_) {
    spdlog::info("localizer: tracking lost at frame {}", frame_index);
    lost_ = true;
    if (!options_.stills) filter_.Reset();
  }
}

void Localizer::BufferFrame(Buffered current) {
  std::lock_guard lock(buffer_mutex_);
  const int frame_index = current.index;
  buffer_.push_back(std::move(current));
  // Only late (asynchronous) matches need older frames: those from the one
  // the job in flight has reached, up to the memory bound.
  const int needed = options_.asynchronous ? needed_from_.load() : frame_index;
  while (buffer_.size() > 1 &&
         (buffer_.front().index < needed ||
          static_cast<int>(buffer_.size()) > options_.buffer_frames)) {
    buffer_.pop_front();
  }
}

std::optional<Rigid3d> Localizer::PredictedPose(double ahead_s) const {
  if (options_.stills) return std::nullopt;
  return filter_.PredictedPose(std::max(0.0, ahead_s));
}

void Localizer::Pose(int frame_index, double dt,
                     const std::optional<Rigid3d>& predicted_cam_from_world,
                     FrameResult* result) {
  PnpOptions pnp = options_.pnp;
  pnp.seed = options_.seed + static_cast<uint64_t>(frame_index);
  const PoseStep pose =
      EstimateGatedPose(AsCorrespondences(set_, camera_, dt), camera_,
                        predicted_cam_from_world, options_.selection, pnp);
  result->gated = static_cast<int>(pose.chosen.size());
  result->status = ToString(pose.estimate.status);
  last_inliers_.clear();
  if (pose.estimate.ok()) {
    result->inliers = static_cast<int>(pose.estimate.inliers.size());
    result->raw_world_from_cam = pose.estimate.cam_from_world.Inverse();
    set_ = WithoutRejected(set_, pose);
    last_inliers_ = InliersInSet(set_, pose);
  }
}

FrameResult Localizer::Process(const Frame& frame) {
  CheckFrameSize(frame);
  FrameResult result;
  result.index = frame.index;
  result.t = frame.timestamp;
  if (WaitingForMatch(frame.timestamp)) {
    result.status = "waiting";
    UpdateTrackingState(false, frame.index);
    return result;
  }
  if (options_.stills) ForgetPreviousFrames();
  const double dt =
      have_previous_ ? std::max(0.0, frame.timestamp - previous_t_) : 0.0;
  // The filter's prediction for this frame: seeds tracking (real time) and
  // gates the correspondences.
  Buffered current{frame.index, frame.timestamp, {}, std::nullopt};
  if (const auto predicted = filter_.PredictedPose(dt)) {
    current.cam_from_world = predicted->Inverse();
  }

  // Track the set onto this frame (its pyramid is built once, here, and
  // serves as the previous frame next time), then merge in new matches.
  auto start = std::chrono::steady_clock::now();
  current.frame = TrackingFrame(frame.image, options_.tracker);
  Track(current);
  result.ms.track = MsSince(start);
  const MatchStep matches = MergeMatches(frame, current);
  result.ms.extract = matches.extract_ms;
  result.ms.match = matches.match_ms;
  result.ms.track += matches.track_ms;
  result.matched_frame = matches.matched_frame;
  result.matched = matches.joined;
  result.tracked = static_cast<int>(set_.size());

  // Gate against the filter's prediction, keep the best, RANSAC PnP.
  start = std::chrono::steady_clock::now();
  Pose(frame.index, dt, current.cam_from_world, &result);
  result.ms.pose = MsSince(start);

  start = std::chrono::steady_clock::now();
  const FilterStep filtered =
      Filter(result.raw_world_from_cam, dt, frame.index);
  result.filtered_world_from_cam = filtered.world_from_cam;
  if (filtered.rejected) result.status = "rejected";
  result.ms.filter = MsSince(start);

  UpdateTrackingState(result.raw_world_from_cam.has_value(), frame.index);
  if (result.filtered_world_from_cam) {
    result.nearest_location = NearestLocation(
        model_.locations, result.filtered_world_from_cam->translation);
  }
  // Kept with the pose it was given, to seed late matches' hops onto it.
  current.cam_from_world = std::nullopt;
  if (result.filtered_world_from_cam) {
    current.cam_from_world = result.filtered_world_from_cam->Inverse();
  }
  BufferFrame(std::move(current));
  have_previous_ = true;
  previous_t_ = frame.timestamp;
  return result;
}

}  // namespace vl
