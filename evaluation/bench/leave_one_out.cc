#include "evaluation/bench/leave_one_out.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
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
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(sequence.video)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) {
      files.push_back(fs::absolute(entry.path()));
    }
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) {
              return a.filename().string() < b.filename().string();
            });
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

std::vector<LeaveOneOutFold> WriteLeaveOneOutFolds(
    const DatasetManifest& dataset, const fs::path& dir) {
  const Sequence& survey = dataset.survey;
  if (!fs::is_directory(survey.video)) {
    throw FileError(survey.video.string(),
                    "leave-one-out needs the survey as an image folder");
  }
  const std::vector<SequenceImage> listed = ListSequenceImages(survey);
  const int n = static_cast<int>(listed.size());
  if (n < 3) {
    throw FileError(
        survey.video.string(),
        "leave-one-out needs at least 3 images, found " + std::to_string(n));
  }
  std::vector<fs::path> images;
  std::vector<double> times;
  for (const SequenceImage& image : listed) {
    images.push_back(image.file);
    times.push_back(image.t);
  }
  const Trajectory gt =
      survey.ground_truth.empty() ? Trajectory() : ReadTum(survey.ground_truth);
  // Ground truth of image i: the pose at its time (to 1 ms), if any.
  const auto pose_of = [&](int i) -> std::optional<StampedPose> {
    for (const StampedPose& p : gt) {
      if (std::abs(p.t - times[i]) <= 1e-3) return p;
    }
    return std::nullopt;
  };

  std::vector<LeaveOneOutFold> folds;
  for (int k = 0; k < n; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "fold-%03d", k);
    const fs::path fold_dir = fs::absolute(dir) / name;
    fs::remove_all(fold_dir);
    fs::create_directories(fold_dir / "survey");
    fs::create_directories(fold_dir / kLeftOutQuery);
    std::vector<double> survey_times;
    Trajectory survey_gt, query_gt;
    for (int i = 0; i < n; ++i) {
      const bool left_out = i == k;
      LinkOrCopy(images[i], fold_dir / (left_out ? kLeftOutQuery : "survey") /
                                images[i].filename());
      if (!left_out) survey_times.push_back(times[i]);
      if (const auto p = pose_of(i)) {
        (left_out ? query_gt : survey_gt).push_back(*p);
      }
    }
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
                   images[k].filename().string() + ": world_from_cam");
    }
    Sequence query;
    query.name = kLeftOutQuery;
    query.video = fold_dir / kLeftOutQuery;
    query.times = fold_dir / (std::string(kLeftOutQuery) + "_times.txt");
    query.kind = "intermittent";
    WriteFileAtomic(query.times, TimesText({times[k]}));
    if (!query_gt.empty()) {
      query.ground_truth = fold_dir / (std::string(kLeftOutQuery) + "_gt.txt");
      WriteTum(query.ground_truth, query_gt,
               "image " + images[k].filename().string() + " of " +
                   dataset.name + ": world_from_cam");
    }
    fold.queries.push_back(query);
    LeaveOneOutFold f;
    f.index = k;
    f.image = images[k].filename().string();
    f.t = times[k];
    f.manifest = fold_dir / "dataset.yaml";
    WriteDatasetManifest(f.manifest, fold);
    folds.push_back(f);
  }
  return folds;
}

}  // namespace vl
