#include "evaluation/bench/leave_one_out.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "evaluation/metrics/timing.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/geometry/tum.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

std::string TimesText(const std::vector<double>& times) {
  std::string text;
  char buffer[64];
  for (double t : times) {
    std::snprintf(buffer, sizeof(buffer), "%.6f\n", t);
    text += buffer;
  }
  return text;
}

// Links `target` at `link` (a copy where links are not possible).
void LinkOrCopy(const fs::path& target, const fs::path& link) {
  std::error_code ec;
  fs::create_symlink(target, link, ec);
  if (ec) fs::copy_file(target, link, fs::copy_options::overwrite_existing);
}

}  // namespace

std::vector<SequenceImage> ListSequenceImages(const Sequence& sequence) {
  if (!fs::is_directory(sequence.video)) {
    throw FileError(sequence.video.string(), "is not an image folder");
  }
  std::vector<fs::path> files = ListImageFiles(sequence.video);
  for (fs::path& file : files) file = fs::absolute(file);
  std::vector<double> times;
  if (!sequence.times.empty()) {
    times = ReadTimesFile(sequence.times);
    if (times.size() != files.size()) {
      throw FileError(sequence.times.string(),
                      std::to_string(times.size()) + " times for " +
                          std::to_string(files.size()) + " images in " +
                          sequence.video.string());
    }
  } else {
    const double fps = sequence.fps > 0 ? sequence.fps : 1.0;
    for (std::size_t i = 0; i < files.size(); ++i) times.push_back(i / fps);
  }
  std::vector<SequenceImage> images;
  for (std::size_t i = 0; i < files.size(); ++i) {
    images.push_back({files[i], times[i]});
  }
  return images;
}

namespace {

// The survey's images, checked to be a leave-one-out image set.
std::vector<SequenceImage> FoldImages(const Sequence& survey) {
  if (!fs::is_directory(survey.video)) {
    throw FileError(survey.video.string(),
                    "leave-one-out needs the survey as an image folder");
  }
  std::vector<SequenceImage> images = ListSequenceImages(survey);
  if (images.size() < 3) {
    throw FileError(survey.video.string(),
                    "leave-one-out needs at least 3 images, found " +
                        std::to_string(images.size()));
  }
  return images;
}

// The query of a fold: image `left_out` with its time and ground truth.
Sequence LeftOutQuery(const DatasetManifest& dataset,
                      const SequenceImage& left_out, const Trajectory& query_gt,
                      const fs::path& fold_dir) {
  Sequence query;
  query.name = kLeftOutQuery;
  query.video = fold_dir / kLeftOutQuery;
  query.times = fold_dir / (std::string(kLeftOutQuery) + "_times.txt");
  query.kind = "intermittent";
  WriteFileAtomic(query.times, TimesText({left_out.t}));
  if (!query_gt.empty()) {
    query.ground_truth = fold_dir / (std::string(kLeftOutQuery) + "_gt.txt");
    WriteTum(query.ground_truth, query_gt,
             "image " + left_out.file.filename().string() + " of " +
                 dataset.name + ": world_from_cam");
  }
  return query;
}

// Writes fold `k` (every image but image k as the survey) under `dir`.
LeaveOneOutFold WriteFold(const DatasetManifest& dataset,
                          const std::vector<SequenceImage>& images,
                          const Trajectory& gt, int k, const fs::path& dir) {
  char name[32];
  std::snprintf(name, sizeof(name), "fold-%03d", k);
  const fs::path fold_dir = fs::absolute(dir) / name;
  fs::remove_all(fold_dir);
  fs::create_directories(fold_dir / "survey");
  fs::create_directories(fold_dir / kLeftOutQuery);
  std::vector<double> survey_times;
  Trajectory survey_gt, query_gt;
  for (int i = 0; i < static_cast<int>(images.size()); ++i) {
    const bool left_out = i == k;
    LinkOrCopy(images[i].file, fold_dir /
                                   (left_out ? kLeftOutQuery : "survey") /
                                   images[i].file.filename());
    if (!left_out) survey_times.push_back(images[i].t);
    // Ground truth of image i: the pose at its time (to 1 ms), if any.
    for (const StampedPose& p : gt) {
      if (std::abs(p.t - images[i].t) <= 1e-3) {
        (left_out ? query_gt : survey_gt).push_back(p);
        break;
      }
    }
  }
  const Sequence& survey = dataset.survey;
  DatasetManifest fold;
  fold.name = dataset.name + "-" + name;
  fold.camera = dataset.camera;
  fold.geo_origin = dataset.geo_origin;
  fold.survey.name = "survey";
  fold.survey.video = fold_dir / "survey";
  fold.survey.times = fold_dir / "survey_times.txt";
  fold.survey.kind = survey.kind;
  WriteFileAtomic(fold.survey.times, TimesText(survey_times));
  if (!survey.ground_truth.empty()) {
    fold.survey.ground_truth = fold_dir / "survey_gt.txt";
    WriteTum(fold.survey.ground_truth, survey_gt,
             "survey of " + dataset.name + " without image " +
                 images[k].file.filename().string() + ": world_from_cam");
  }
  fold.queries.push_back(LeftOutQuery(dataset, images[k], query_gt, fold_dir));
  LeaveOneOutFold f;
  f.index = k;
  f.image = images[k].file.filename().string();
  f.t = images[k].t;
  f.manifest = fold_dir / "dataset.yaml";
  WriteDatasetManifest(f.manifest, fold);
  return f;
}

// Percentile of per-fold figures. With one frame per fold the per-fold
// medians and p95s are the frames' own values, so this is exact.
double FoldPercentile(const std::vector<double>& values, double q) {
  return values.empty() ? 0.0 : Percentile(values, q);
}

void MergeTrajectories(const std::vector<fs::path>& fold_dirs,
                       const fs::path& dir) {
  Trajectory trajectory;
  for (const fs::path& fold : fold_dirs) {
    if (!fs::exists(fold / "trajectory.txt")) continue;
    for (const StampedPose& p : ReadTum(fold / "trajectory.txt")) {
      trajectory.push_back(p);
    }
  }
  std::sort(
      trajectory.begin(), trajectory.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  WriteTum(dir / "trajectory.txt", trajectory,
           "leave-one-out: each pose from a model without its image; "
           "world_from_cam");
}

// Concatenates the folds' frames.csv (same columns as the first), the
// frame column renumbered in fold order: vl-localize numbers frames per run.
void MergeDiagnostics(const std::vector<fs::path>& fold_dirs,
                      const fs::path& dir) {
  std::optional<CsvWriter> merged;
  std::vector<std::string> header;
  int frame_column = -1;
  int row_number = 0;
  for (const fs::path& fold : fold_dirs) {
    const fs::path file = fold / "frames.csv";
    if (!fs::exists(file)) continue;
    const CsvTable table = ReadCsv(file, {.allow_short_rows = true});
    if (!merged) {
      header = table.header();
      merged.emplace(header);
      if (!header.empty() && header.front() == "frame") frame_column = 0;
    }
    if (table.header() != header) {
      spdlog::warn("{}: columns differ from the first fold's; skipped",
                   file.string());
      continue;
    }
    for (CsvRow row : table.rows()) {
      if (frame_column >= 0) {
        row.fields[frame_column] = std::to_string(row_number);
      }
      ++row_number;
      merged->AddRow(row.fields);
    }
  }
  if (merged) merged->Write(dir / "frames.csv");
}

// Per-stage figures over the folds: counts add up, means are weighted by
// count, medians and p95s are taken over the folds' own.
struct StageMerge {
  int count = 0;
  double max_ms = 0.0;
  double frame_sum = 0.0;
  std::vector<double> medians, p95s;
};

nlohmann::json MergedTimingJson(const std::vector<TimingSummary>& folds,
                                std::size_t fold_count) {
  int frames = 0, frames_with_pose = 0;
  double pose_seconds = 0.0;
  std::vector<double> latency_medians, latency_p95s;
  std::map<std::string, StageMerge> stages;
  for (const TimingSummary& t : folds) {
    frames += t.frames;
    frames_with_pose += t.frames_with_pose;
    if (t.poses_per_s > 0) pose_seconds += t.frames_with_pose / t.poses_per_s;
    latency_medians.push_back(t.latency_median_ms);
    latency_p95s.push_back(t.latency_p95_ms);
    for (const auto& [name, stage] : t.stages) {
      StageMerge& m = stages[name];
      m.count += stage.count;
      m.max_ms = std::max(m.max_ms, stage.max_ms);
      // Summed once per frame, as a mean over all the folds' frames.
      for (int i = 0; i < stage.count; ++i) m.frame_sum += stage.mean_ms;
      m.medians.push_back(stage.median_ms);
      m.p95s.push_back(stage.p95_ms);
    }
  }
  nlohmann::json stage_json = nlohmann::json::object();
  for (const auto& [name, m] : stages) {
    stage_json[name] = {{"count", m.count},
                        {"mean_ms", m.count > 0 ? m.frame_sum / m.count : 0.0},
                        {"median_ms", FoldPercentile(m.medians, 0.5)},
                        {"p95_ms", FoldPercentile(m.p95s, 0.95)},
                        {"max_ms", m.max_ms}};
  }
  return {
      {"frames", frames},
      {"frames_with_pose", frames_with_pose},
      {"poses_per_s", pose_seconds > 0 ? frames_with_pose / pose_seconds : 0.0},
      {"latency_ms",
       {{"median", FoldPercentile(latency_medians, 0.5)},
        {"p95", FoldPercentile(latency_p95s, 0.95)}}},
      {"stages", stage_json},
      {"folds", fold_count}};
}

}  // namespace

std::vector<LeaveOneOutFold> WriteLeaveOneOutFolds(
    const DatasetManifest& dataset, const fs::path& dir) {
  const std::vector<SequenceImage> images = FoldImages(dataset.survey);
  const Trajectory gt = dataset.survey.ground_truth.empty()
                            ? Trajectory()
                            : ReadTum(dataset.survey.ground_truth);
  std::vector<LeaveOneOutFold> folds;
  for (int k = 0; k < static_cast<int>(images.size()); ++k) {
    folds.push_back(WriteFold(dataset, images, gt, k, dir));
  }
  return folds;
}

void MergeFoldOutputs(const std::vector<fs::path>& fold_dirs,
                      const fs::path& dir) {
  MergeTrajectories(fold_dirs, dir);
  MergeDiagnostics(fold_dirs, dir);
  std::vector<TimingSummary> timings;
  for (const fs::path& fold : fold_dirs) {
    if (fs::exists(fold / "timing.json")) {
      timings.push_back(ReadTiming(fold / "timing.json"));
    }
  }
  if (timings.empty()) return;
  WriteFileAtomic(dir / "timing.json",
                  MergedTimingJson(timings, fold_dirs.size()).dump(2) + "\n");
}

}  // namespace vl
