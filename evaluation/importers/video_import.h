#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/importers/importers.h"
#include "localizer/base/progress.h"

namespace vl {

// `vl-data import video`: a user's own recordings (a survey video, query
// videos, a GPS track, the camera, landmarks and chalk marks) as a dataset
// (docs/dataset.md) that vl-build, vl-localize and vl-bench take as it is.
struct VideoImportOptions {
  // Query videos by name (NAME=VIDEO on the command line).
  std::vector<std::pair<std::string, std::filesystem::path>> queries;
  std::filesystem::path gpx;  // The survey's GPS track; empty: none.
  // The camera: a camera.yaml, or a calibration video or photo folder of
  // `board` (vl-calibrate's CalibrationBoard::Parse). Exactly one.
  std::filesystem::path camera;
  std::filesystem::path calibration;
  std::string board;
  // Landmarks (id,x,y,z or id,distance_m along `path`) passed on the walks
  // and clicked on their audio tracks; empty: none. The survey's clicks are
  // kept for vl-build --align distance, each query's make its ground truth
  // (constant pace between clicks, as vl-annotate clicks --landmarks).
  std::filesystem::path landmarks;
  double height_m = 0.0;  // The camera above the landmarks' points, metres.
  // The walked path (x,y,z CSV): the chalk marks lie along it, and landmarks
  // given as distances. Chalk-mark photos need it.
  std::filesystem::path marks;
  std::filesystem::path path;
  double mark_spacing_m = 1.524;  // Between chalk marks, metres.
  // Reference trajectories by sequence ("survey" or a query's name; TUM on
  // its video's clock, NAME=TUM on the command line): copied as that
  // sequence's ground truth, a query's instead of one from its clicks (a
  // synthetic recording's exact truth, an external reference's).
  std::vector<std::pair<std::string, std::filesystem::path>> ground_truth;
  // The sensor's rolling-shutter read-out, first row to last, seconds (0:
  // global, or unknown): written into the camera, sweeping the stored rows
  // top to bottom as turned by the survey's rotation tag (docs/camera.md).
  double rolling_shutter_s = 0.0;
  bool copy = false;   // Copy videos and photos instead of symlinking them.
  bool force = false;  // Replace an earlier import in the folder.
  ProgressCallback progress;  // Optional.

  void Check() const;  // Throws UsageError.
};

// "NAME=VIDEO" of --query; throws UsageError otherwise.
std::pair<std::string, std::filesystem::path> ParseQueryVideo(
    const std::string& text);
// "NAME=TUM" of --ground-truth; throws UsageError otherwise.
std::pair<std::string, std::filesystem::path> ParseGroundTruth(
    const std::string& text);

// Reads and checks every input before anything is written (a video that does
// not open, a camera that contradicts the survey's frames, a calibration that
// sees too few boards, a GPS track that does not overlap the survey in time:
// errors naming the file); then writes DIR/survey.<ext>, DIR/query_<name>.<ext>
// (links or copies) with DIR/query_<name>_gt.txt where a query's clicks
// match the landmarks, camera.yaml, survey.gpx with geo_origin its first
// fix, landmarks.csv and survey_clicks.csv (the clicks found on the survey's
// audio track), marks/ and path.csv, and dataset.yaml last. What it could
// not find (no audio, clicks that do not match) is in the result's notes.
ImportResult ImportVideo(const std::filesystem::path& survey_video,
                         const std::filesystem::path& out,
                         const VideoImportOptions& options);

}  // namespace vl
