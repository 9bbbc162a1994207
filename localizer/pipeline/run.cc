#include "localizer/pipeline/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/bounded_queue.h"
#include "localizer/base/cpu_affinity.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/base/stats.h"
#include "localizer/features/sift.h"

namespace vl {

namespace {

using Clock = std::chrono::steady_clock;

double MsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// The emulated device's clock: the video's time runs `slowdown` times faster
// than the wall clock from `start`, when the first frame (at `first_t`
// seconds of video) arrives.
class DeviceClock {
 public:
  DeviceClock(Clock::time_point start, double slowdown)
      : start_(start), slowdown_(slowdown) {}
  // Called with the first frame's time before any other use.
  void SetFirstFrameTime(double first_t) { first_t_ = first_t; }
  // When the frame at video time `t` is due, by the wall clock.
  Clock::time_point Due(double t) const {
    return start_ +
           std::chrono::duration_cast<Clock::duration>(
               std::chrono::duration<double>((t - first_t_) / slowdown_));
  }
  // Device seconds from the video start at wall time `wall`.
  double At(Clock::time_point wall) const {
    return first_t_ +
           std::chrono::duration<double>(wall - start_).count() * slowdown_;
  }

 private:
  Clock::time_point start_;
  double slowdown_;
  double first_t_ = 0.0;
};

struct Arrival {
  Frame frame;
  Clock::time_point arrived;
  double read_ms = 0.0;  // Reading the frame from the source.
};

FrameResult Dropped(const Arrival& arrival) {
  FrameResult r;
  r.index = arrival.frame.index;
  r.t = arrival.frame.timestamp;
  r.status = "dropped";
  r.ms.read = arrival.read_ms;
  return r;
}

// What the device shows after processing a frame at device time `now`: the
// frame's filtered pose, or the filter's prediction of it to `now`.
void PublishPose(const Localizer& localizer, Publish publish, double now,
                 FrameResult* r) {
  if (!r->filtered_world_from_cam) return;
  r->published_t = now;
  r->published_world_from_cam = r->filtered_world_from_cam;
  if (publish == Publish::kPredicted) {
    if (std::optional<Rigid3d> ahead = localizer.PredictedPose(now - r->t)) {
      r->published_world_from_cam = *ahead;
    }
  }
}

void RunOffline(FrameSource& source, Localizer& localizer, ProgressMeter& meter,
                const FrameCallback& on_frame, RunSummary* run) {
  for (;;) {
    Clock::time_point read_start = Clock::now();
    std::optional<Frame> frame = source.Next();
    if (!frame) break;
    // Off the clock, a frame "arrives" when it has been read.
    const Clock::time_point arrived = Clock::now();
    run->frames.push_back(localizer.Process(*frame));
    FrameResult& r = run->frames.back();
    r.latency_ms = MsBetween(arrived, Clock::now());
    r.ms.read = MsBetween(read_start, arrived);
    if (on_frame) on_frame(*frame, r);
    meter.Update(static_cast<long>(run->frames.size()));
  }
}

// The next frame of a real-time run: from the preloaded frames, then read
// live from the source; grey, as a device's camera delivers its luma plane.
class FrameFeed {
 public:
  FrameFeed(FrameSource& source, int preload_frames) : source_(source) {
    while (static_cast<int>(preloaded_.size()) < preload_frames) {
      std::optional<Arrival> next = Read();
      if (!next) break;
      preloaded_.push_back(std::move(*next));
    }
    if (!preloaded_.empty()) {
      spdlog::info("localizer: {} frames decoded before the clock starts",
                   preloaded_.size());
    }
  }
  std::optional<Arrival> Next() {
    if (preloaded_.empty()) return Read();
    Arrival next = std::move(preloaded_.front());
    preloaded_.pop_front();
    return next;
  }

 private:
  std::optional<Arrival> Read() {
    const Clock::time_point start = Clock::now();
    std::optional<Frame> frame = source_.Next();
    if (!frame) return std::nullopt;
    if (frame->image.channels() == 3) {
      cv::Mat grey;
      cv::cvtColor(AsMat(frame->image), grey, cv::COLOR_BGR2GRAY);
      frame->image = ToImage(grey);
    }
    return Arrival{std::move(*frame), {}, MsBetween(start, Clock::now())};
  }

  FrameSource& source_;
  std::deque<Arrival> preloaded_;
};

// Plays `feed` by the device clock into `queue` (sleeping, never spinning),
// recording the frames that found it full; closes it at the end.
void PlayFeed(FrameFeed& feed, const RunOptions& options, DeviceClock* clock,
              BoundedQueue<Arrival>* queue, std::vector<FrameResult>* dropped) {
  bool first = true;
  while (std::optional<Arrival> arrival = feed.Next()) {
    if (first) clock->SetFirstFrameTime(arrival->frame.timestamp);
    first = false;
    std::this_thread::sleep_until(clock->Due(arrival->frame.timestamp));
    arrival->arrived = Clock::now();
    if (options.drop_stale) {
      if (std::optional<Arrival> stale =
              queue->PushEvictingOldest(std::move(*arrival))) {
        dropped->push_back(Dropped(*stale));
      }
    } else if (queue->size() >=
               static_cast<std::size_t>(options.queue_frames)) {
      dropped->push_back(Dropped(*arrival));
    } else {
      queue->TryPush(std::move(*arrival));
    }
  }
}

void RunRealtime(FrameFeed& feed, Localizer& localizer,
                 const RunOptions& options, Clock::time_point start,
                 ProgressMeter& meter, const FrameCallback& on_frame,
                 RunSummary* run) {
  DeviceClock clock(start, options.slowdown);
  BoundedQueue<Arrival> queue(options.queue_frames);
  std::vector<FrameResult> dropped;
  std::exception_ptr reader_error;
  std::thread reader([&] {
    try {
      PlayFeed(feed, options, &clock, &queue, &dropped);
    } catch (...) {
      reader_error = std::current_exception();
    }
    queue.Close();
  });
  try {
    while (std::optional<Arrival> arrival = queue.Pop()) {
      FrameResult r = localizer.Process(arrival->frame);
      const Clock::time_point done = Clock::now();
      r.latency_ms = MsBetween(arrival->arrived, done) * options.slowdown;
      r.ms.read = arrival->read_ms;
      PublishPose(localizer, options.publish, clock.At(done), &r);
      if (on_frame) on_frame(arrival->frame, r);
      run->frames.push_back(std::move(r));
      meter.Update(static_cast<long>(run->frames.size()));
    }
  } catch (...) {
    queue.Close();
    reader.join();
    throw;
  }
  reader.join();
  if (reader_error) std::rethrow_exception(reader_error);
  run->frames.insert(run->frames.end(), dropped.begin(), dropped.end());
  std::sort(run->frames.begin(), run->frames.end(),
            [](const FrameResult& a, const FrameResult& b) {
              return a.index < b.index;
            });
  spdlog::info("localizer: {} of {} frames dropped in real time",
               dropped.size(), run->frames.size());
}

}  // namespace

std::string ToString(Publish publish) {
  return publish == Publish::kPredicted ? "predicted" : "estimate";
}

Publish ParsePublish(const std::string& name) {
  if (name == "estimate") return Publish::kEstimate;
  if (name == "predicted") return Publish::kPredicted;
  throw ConfigError("publish must be estimate or predicted, not '" + name +
                    "'");
}

RunOptions RunOptions::ForMode(Pacing pacing) {
  RunOptions options;
  options.ApplyMode(pacing);
  return options;
}

void RunOptions::ApplyMode(Pacing pacing) {
  realtime = pacing == Pacing::kRealtime;
}

void RunOptions::Check() const {
  CheckOption(std::isfinite(slowdown) && slowdown >= 1.0,
              "slowdown must be >= 1");
  CheckOption(realtime || slowdown == 1.0,
              "a slowdown is emulated in real time only");
  CheckOption(queue_frames >= 1, "queue_frames must be >= 1");
  CheckOption(preload_frames >= 0, "preload_frames must be >= 0");
}

RunSummary RunLocalizer(FrameSource& source, Localizer& localizer,
                        const RunOptions& options,
                        const ProgressCallback& progress,
                        const FrameCallback& on_frame) {
  options.Check();
  RunSummary run;
  run.realtime = options.realtime;
  run.slowdown = options.slowdown;
  ProgressMeter meter("localize", std::max(0, source.frame_count()), progress);
  std::optional<FrameFeed> feed;
  if (options.realtime) feed.emplace(source, options.preload_frames);
  const Clock::time_point start = Clock::now();
  if (options.realtime) {
    RunRealtime(*feed, localizer, options, start, meter, on_frame, &run);
  } else {
    RunOffline(source, localizer, meter, on_frame, &run);
  }
  // Until the last frame's pose: matching still in flight can no longer
  // give one.
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  localizer.Finish();
  run.late_matches = localizer.late_matches();
  run.cpus = AllowedCpuCount();
  run.threads = localizer.pool_threads();
  run.opencv_threads = OpenCvThreads();
  return run;
}

Trajectory FilteredTrajectory(const RunSummary& run,
                              const std::vector<std::string>& frame_names) {
  Trajectory trajectory;
  for (const FrameResult& r : run.frames) {
    if (!r.filtered_world_from_cam) continue;
    StampedPose pose;
    pose.t = r.t;
    pose.world_from_cam = *r.filtered_world_from_cam;
    if (r.index >= 0 && r.index < static_cast<int>(frame_names.size())) {
      pose.name = frame_names[r.index];
    }
    trajectory.push_back(pose);
  }
  return trajectory;
}

namespace {

// Per-stage milliseconds of the processed frames; extraction and matching
// count only on frames whose matches joined.
nlohmann::json StagesJson(const RunSummary& run) {
  const char* names[6] = {"read",  "extract", "match",
                          "track", "pose",    "filter"};
  std::vector<double> stages[6];
  for (const FrameResult& r : run.frames) {
    if (r.status == "dropped") continue;
    const double ms[6] = {r.ms.read,  r.ms.extract, r.ms.match,
                          r.ms.track, r.ms.pose,    r.ms.filter};
    for (int s = 0; s < 6; ++s) {
      if ((s == 1 || s == 2) && r.matched_frame < 0) continue;
      stages[s].push_back(ms[s]);
    }
  }
  nlohmann::json j;
  for (int s = 0; s < 6; ++s) {
    const SummaryStats st = Summarize(stages[s]);
    j[names[s]] = {{"count", st.count},
                   {"mean_ms", st.mean},
                   {"median_ms", st.median},
                   {"p95_ms", st.p95},
                   {"max_ms", st.max}};
  }
  return j;
}

}  // namespace

std::string TimingJson(const RunSummary& run) {
  std::vector<double> latency;
  int with_pose = 0, dropped = 0, raw = 0;
  for (const FrameResult& r : run.frames) {
    if (r.status == "dropped") {
      ++dropped;
      continue;
    }
    if (r.filtered_world_from_cam) {
      ++with_pose;
      latency.push_back(r.latency_ms);
    }
    if (r.raw_world_from_cam) ++raw;
  }
  nlohmann::json j;
  j["frames"] = run.frames.size();
  j["frames_with_pose"] = with_pose;
  j["frames_with_raw_pose"] = raw;
  j["frames_without_pose"] = static_cast<int>(run.frames.size()) - with_pose;
  j["frames_dropped"] = dropped;
  j["realtime"] = run.realtime;
  j["slowdown"] = run.slowdown;
  j["wall_s"] = run.wall_s;
  j["poses_per_s"] = run.wall_s > 0.0 ? with_pose / run.wall_s : 0.0;
  const double device_s = run.wall_s * run.slowdown;
  j["device_poses_per_s"] = device_s > 0.0 ? with_pose / device_s : 0.0;
  const SummaryStats lat = Summarize(latency);
  j["latency_ms"] = {
      {"median", lat.median}, {"p95", lat.p95}, {"max", lat.max}};
  j["stages"] = StagesJson(run);
  j["late_matches"] = {{"count", run.late_matches.count},
                       {"discarded", run.late_matches.discarded}};
  j["cpus"] = run.cpus;
  j["threads"] = run.threads;
  j["opencv_threads"] = run.opencv_threads;
  return j.dump(2) + "\n";
}

namespace {

// frames.csv's columns (docs/outputs.md), in order.
const std::vector<std::string> kDiagnosticsColumns = {"frame",
                                                      "t",
                                                      "status",
                                                      "tracked",
                                                      "matched",
                                                      "gated",
                                                      "inliers",
                                                      "extract_ms",
                                                      "match_ms",
                                                      "track_ms",
                                                      "pose_ms",
                                                      "filter_ms",
                                                      "raw_tx",
                                                      "raw_ty",
                                                      "raw_tz",
                                                      "raw_qx",
                                                      "raw_qy",
                                                      "raw_qz",
                                                      "raw_qw",
                                                      "tx",
                                                      "ty",
                                                      "tz",
                                                      "qx",
                                                      "qy",
                                                      "qz",
                                                      "qw",
                                                      "latency_ms",
                                                      "matched_frame",
                                                      "nearest_location",
                                                      "read_ms",
                                                      "published_t",
                                                      "pub_tx",
                                                      "pub_ty",
                                                      "pub_tz",
                                                      "pub_qx",
                                                      "pub_qy",
                                                      "pub_qz",
                                                      "pub_qw"};

}  // namespace

void WriteDiagnosticsCsv(const std::filesystem::path& path,
                         const RunSummary& run) {
  CsvWriter csv(kDiagnosticsColumns);
  const auto number = [](double v) { return FormatGeneral(v, 9); };
  // Seven fields, empty without a pose.
  const auto add_pose = [&](const std::optional<Rigid3d>& p,
                            std::vector<std::string>* row) {
    if (!p) {
      row->insert(row->end(), 7, "");
      return;
    }
    const Eigen::Quaterniond& q = p->rotation;
    for (double v : {p->translation.x(), p->translation.y(), p->translation.z(),
                     q.x(), q.y(), q.z(), q.w()}) {
      row->push_back(number(v));
    }
  };
  for (const FrameResult& r : run.frames) {
    std::vector<std::string> row = {std::to_string(r.index),
                                    number(r.t),
                                    r.status,
                                    std::to_string(r.tracked),
                                    std::to_string(r.matched),
                                    std::to_string(r.gated),
                                    std::to_string(r.inliers),
                                    number(r.ms.extract),
                                    number(r.ms.match),
                                    number(r.ms.track),
                                    number(r.ms.pose),
                                    number(r.ms.filter)};
    add_pose(r.raw_world_from_cam, &row);
    add_pose(r.filtered_world_from_cam, &row);
    // Location names come from the model: CsvWriter quotes their commas.
    row.insert(row.end(),
               {number(r.latency_ms), std::to_string(r.matched_frame),
                r.nearest_location, number(r.ms.read),
                std::isfinite(r.published_t) ? number(r.published_t) : ""});
    add_pose(r.published_world_from_cam, &row);
    csv.AddRow(row);
  }
  csv.Write(path);
}

int FramesWithRawPose(const RunSummary& run) {
  int raw = 0;
  for (const FrameResult& r : run.frames) raw += r.raw_world_from_cam ? 1 : 0;
  return raw;
}

void WriteRunOutputs(const RunSummary& run, const RunOutputPaths& paths,
                     const std::string& comment) {
  if (!paths.trajectory.empty()) {
    WriteTrajectory(paths.trajectory,
                    FilteredTrajectory(run, paths.frame_names),
                    paths.trajectory_format, comment);
  }
  if (!paths.diagnostics.empty()) WriteDiagnosticsCsv(paths.diagnostics, run);
  if (!paths.timing.empty()) {
    WriteFileAtomic(paths.timing, TimingJson(run));
  }
}

}  // namespace vl
