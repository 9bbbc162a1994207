#include "localizer/pipeline/run.h"

#include <chrono>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "localizer/base/bounded_queue.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"

namespace vl {

namespace {

using Clock = std::chrono::steady_clock;

struct Arrival {
  Frame frame;
  Clock::time_point arrived;
};

FrameResult Dropped(const Frame& frame) {
  FrameResult r;
  r.index = frame.index;
  r.t = frame.timestamp;
  r.status = "dropped";
  return r;
}

}  // namespace

RunOptions RunOptions::ForMode(Pacing pacing) {
  RunOptions options;
  options.ApplyMode(pacing);
  return options;
}

void RunOptions::ApplyMode(Pacing pacing) {
  realtime = pacing == Pacing::kRealtime;
}

void RunOptions::Check() const {
  CheckOption(clock_scale > 0.0, "clock scale must be positive");
  CheckOption(queue_frames >= 1, "queue_frames must be >= 1");
}

RunSummary RunLocalizer(FrameSource& source, Localizer& localizer,
                        const RunOptions& options,
                        const ProgressCallback& progress,
                        const FrameCallback& on_frame) {
  options.Check();
  RunSummary run;
  ProgressMeter meter("localize", std::max(0, source.frame_count()), progress);
  const Clock::time_point start = Clock::now();
  if (!options.realtime) {
    while (std::optional<Frame> frame = source.Next()) {
      // Off the clock, a frame "arrives" when it has been read.
      const Clock::time_point arrived = Clock::now();
      run.frames.push_back(localizer.Process(*frame));
      run.frames.back().latency_ms =
          std::chrono::duration<double, std::milli>(Clock::now() - arrived)
              .count();
      if (on_frame) on_frame(*frame, run.frames.back());
      meter.Update(static_cast<long>(run.frames.size()));
    }
  } else {
    BoundedQueue<Arrival> queue(options.queue_frames);
    std::vector<FrameResult> dropped;
    std::exception_ptr reader_error;
    // The reader plays the source by the wall clock; it sleeps, never spins.
    std::thread reader([&] {
      try {
        double first_t = -1.0;
        while (std::optional<Frame> frame = source.Next()) {
          if (first_t < 0.0) first_t = frame->timestamp;
          const auto due =
              start +
              std::chrono::duration_cast<Clock::duration>(
                  std::chrono::duration<double>((frame->timestamp - first_t) /
                                                options.clock_scale));
          std::this_thread::sleep_until(due);
          Arrival arrival{*frame, Clock::now()};
          if (!queue.TryPush(std::move(arrival)))
            dropped.push_back(Dropped(*frame));
        }
      } catch (...) {
        reader_error = std::current_exception();
      }
      queue.Close();
    });
    try {
      while (std::optional<Arrival> arrival = queue.Pop()) {
        FrameResult r = localizer.Process(arrival->frame);
        r.latency_ms = std::chrono::duration<double, std::milli>(
                           Clock::now() - arrival->arrived)
                           .count();
        if (on_frame) on_frame(arrival->frame, r);
        run.frames.push_back(std::move(r));
        meter.Update(static_cast<long>(run.frames.size()));
      }
    } catch (...) {
      queue.Close();
      reader.join();
      throw;
    }
    reader.join();
    if (reader_error) std::rethrow_exception(reader_error);
    run.frames.insert(run.frames.end(), dropped.begin(), dropped.end());
    std::sort(run.frames.begin(), run.frames.end(),
              [](const FrameResult& a, const FrameResult& b) {
                return a.index < b.index;
              });
    spdlog::info("localizer: {} of {} frames dropped in real time",
                 dropped.size(), run.frames.size());
  }
  // Until the last frame's pose: matching still in flight can no longer
  // give one.
  run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  localizer.Finish();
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

std::string TimingJson(const RunSummary& run, bool realtime) {
  std::vector<double> latency;
  std::vector<double> stages[5];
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
    const double ms[5] = {r.ms.extract, r.ms.match, r.ms.track, r.ms.pose,
                          r.ms.filter};
    // Extraction and matching count only on frames where they ran.
    for (int s = 0; s < 5; ++s) {
      if (s < 2 && r.matched_frame < 0) continue;
      stages[s].push_back(ms[s]);
    }
  }
  nlohmann::json j;
  j["frames"] = run.frames.size();
  j["frames_with_pose"] = with_pose;
  j["frames_with_raw_pose"] = raw;
  j["frames_without_pose"] = static_cast<int>(run.frames.size()) - with_pose;
  j["frames_dropped"] = dropped;
  j["realtime"] = realtime;
  j["wall_s"] = run.wall_s;
  j["poses_per_s"] = run.wall_s > 0.0 ? with_pose / run.wall_s : 0.0;
  const SummaryStats lat = Summarize(latency);
  j["latency_ms"] = {
      {"median", lat.median}, {"p95", lat.p95}, {"max", lat.max}};
  const char* names[5] = {"extract", "match", "track", "pose", "filter"};
  for (int s = 0; s < 5; ++s) {
    const SummaryStats st = Summarize(stages[s]);
    j["stages"][names[s]] = {{"count", st.count},
                             {"mean_ms", st.mean},
                             {"median_ms", st.median},
                             {"p95_ms", st.p95},
                             {"max_ms", st.max}};
  }
  return j.dump(2) + "\n";
}

void WriteDiagnosticsCsv(const std::filesystem::path& path,
                         const RunSummary& run) {
  CsvWriter csv({"frame",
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
                 "nearest_location"});
  const auto number = [](double v) { return FormatGeneral(v, 9); };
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
                r.nearest_location});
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
                     bool realtime, const std::string& comment) {
  if (!paths.trajectory.empty()) {
    WriteTrajectory(paths.trajectory,
                    FilteredTrajectory(run, paths.frame_names),
                    paths.trajectory_format, comment);
  }
  if (!paths.diagnostics.empty()) WriteDiagnosticsCsv(paths.diagnostics, run);
  if (!paths.timing.empty()) {
    WriteFileAtomic(paths.timing, TimingJson(run, realtime));
  }
}

}  // namespace vl
