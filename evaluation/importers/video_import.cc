#include "evaluation/importers/video_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <set>

#include <spdlog/spdlog.h>

#include "evaluation/importers/import_files.h"
#include "groundtruth/annotate/audio.h"
#include "groundtruth/annotate/clicks.h"
#include "groundtruth/annotate/pace.h"
#include "groundtruth/annotate/path.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/calibration/calibration.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/dataset/video_file.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/tum.h"

namespace vl {
namespace fs = std::filesystem;

void VideoImportOptions::Check() const {
  if (camera.empty() == calibration.empty()) {
    throw UsageError(
        "give the camera: --camera camera.yaml or --calibration "
        "VIDEO_OR_DIR (self-calibration is not provided)");
  }
  if (!calibration.empty() && board.empty()) {
    throw UsageError("--calibration needs --board (as vl-calibrate's)");
  }
  if (!marks.empty() && path.empty()) {
    throw UsageError("--marks DIR needs --path PATH.csv");
  }
  if (!std::isfinite(height_m)) {
    throw UsageError("--height-m must be a number of metres");
  }
  if (!(mark_spacing_m > 0.0) || !std::isfinite(mark_spacing_m)) {
    throw UsageError("--spacing-m must be a positive number of metres");
  }
  if (!IsReadoutTime(rolling_shutter_s)) {
    throw UsageError("--rolling-shutter-s must be in [0, 1) seconds");
  }
  std::set<std::string> names;
  const auto known = [&](const std::string& name) {
    return name == "survey" ||
           std::any_of(queries.begin(), queries.end(),
                       [&](const auto& q) { return q.first == name; });
  };
  std::set<std::string> truths;
  for (const auto& [name, file] : ground_truth) {
    if (!known(name) || !truths.insert(name).second) {
      throw UsageError("--ground-truth names 'survey' or a --query, once: '" +
                       name + "'");
    }
  }
  for (const auto& [name, video] : queries) {
    const bool word =
        !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '-' ||
                 c == '_';
        });
    if (!word || name == "survey" || !names.insert(name).second) {
      throw UsageError(
          "query names must be unique words (letters, digits, - and _), "
          "not 'survey': '" +
          name + "'");
    }
  }
}

std::pair<std::string, fs::path> ParseQueryVideo(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw UsageError("--query must be NAME=VIDEO, not '" + text + "'");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::pair<std::string, fs::path> ParseGroundTruth(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw UsageError("--ground-truth must be NAME=TUM, not '" + text + "'");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

// Everything read from the inputs, before anything is written.
struct VideoInputs {
  VideoFileInfo survey;
  Camera camera;
  std::optional<GpxTrack> gpx;
  std::vector<annotate::Click> clicks;  // On the survey's audio track.
  // Per query: ground truth from its clicks at the landmarks, if any.
  std::vector<std::optional<annotate::PaceGroundTruth>> query_gt;
  std::vector<std::string> notes;
};

// The camera of the survey's upright frames: the given camera.yaml (turned
// by the survey's rotation tag where it was written for the stored frames),
// or the calibration's.
Camera ReadUprightCamera(const FrameSource& survey,
                         const VideoImportOptions& options) {
  if (!options.camera.empty()) {
    return CameraForFrames(ReadCameraYaml(options.camera),
                           options.camera.string(), survey);
  }
  const CalibrationBoard board = CalibrationBoard::Parse(options.board);
  FrameSourceOptions source_options;
  source_options.fps = 1.0;  // Photos carry no frame times; none are needed.
  const std::unique_ptr<FrameSource> source =
      OpenFrameSource(options.calibration.string(), source_options);
  const CalibrationResult result =
      Calibrate(*source, board, CalibrationOptions{}, options.progress);
  spdlog::info("import video: calibrated on {} views, rms {:.3f} px",
               result.views_used, result.rms_px);
  return CameraForFrames(result.camera, options.calibration.string(), survey);
}

// That camera with the rolling shutter the user gave.
Camera ReadCamera(const fs::path& survey_video,
                  const VideoImportOptions& options) {
  const std::unique_ptr<FrameSource> survey =
      OpenFrameSource(survey_video.string());
  Camera camera = ReadUprightCamera(*survey, options);
  if (options.rolling_shutter_s > 0.0) {
    camera.readout_s = options.rolling_shutter_s;
    camera.readout = ReadoutTurnedClockwise(survey->rotation_deg());
  }
  return camera;
}

// The GPS track, which must overlap the survey in time where the survey
// knows when it was recorded.
GpxTrack ReadSurveyGps(const fs::path& gpx, const VideoFileInfo& survey,
                       std::vector<std::string>* notes) {
  const GpxTrack track = ReadGpx(gpx);
  if (track.points.empty()) throw FileError(gpx.string(), "no track points");
  if (!survey.creation_time_s) {
    notes->push_back(
        "the survey has no creation time: vl-build takes the GPS "
        "track's first fix as its start (--gps-offset S|auto)");
    return track;
  }
  const double begin = *survey.creation_time_s;
  const double end =
      begin + (survey.frame_times.empty() ? 0.0 : survey.frame_times.back());
  if (track.points.back().t < begin || track.points.front().t > end) {
    throw FileError(gpx.string(),
                    "the track does not overlap the survey video in time "
                    "(its creation time, UTC)");
  }
  return track;
}

// The clicks on a video's audio track (`what` names it in notes).
std::vector<annotate::Click> ClicksOn(const fs::path& video,
                                      const VideoFileInfo& info,
                                      const std::string& what,
                                      std::vector<std::string>* notes) {
  if (!info.has_audio) {
    notes->push_back(what + " has no audio track: no landmark clicks");
    return {};
  }
  const annotate::ClickDetection detection = annotate::DetectClicks(
      annotate::DecodeAudio(video), annotate::ClickDetectorOptions{});
  if (detection.status != annotate::ClickStatus::kOk) {
    notes->push_back("no clicks found on the audio track of " + what);
    return {};
  }
  return detection.clicks;
}

// The clicks on the survey's audio track, which mark the landmarks passed.
std::vector<annotate::Click> SurveyClicks(const fs::path& survey_video,
                                          const VideoFileInfo& survey,
                                          int landmarks,
                                          std::vector<std::string>* notes) {
  std::vector<annotate::Click> clicks =
      ClicksOn(survey_video, survey, "the survey", notes);
  if (!clicks.empty() && static_cast<int>(clicks.size()) != landmarks) {
    notes->push_back(std::to_string(clicks.size()) +
                     " clicks on the survey's audio track for " +
                     std::to_string(landmarks) +
                     " landmarks: vl-build --align distance needs one click "
                     "per landmark (edit survey_clicks.csv)");
  }
  return clicks;
}

// A query's ground truth at constant pace between its clicks at the
// landmarks (as vl-annotate clicks --landmarks), or nullopt with a note.
std::optional<annotate::PaceGroundTruth> QueryGroundTruth(
    const std::string& name, const fs::path& video,
    const VideoImportOptions& options, std::vector<std::string>* notes) {
  const VideoFileInfo info = ProbeVideoFile(video);
  const std::vector<annotate::Click> clicks =
      ClicksOn(video, info, "query " + name, notes);
  if (clicks.empty()) return std::nullopt;
  std::vector<double> times;
  for (const annotate::Click& c : clicks) times.push_back(c.t);
  try {
    return annotate::ClickGroundTruth(
        times, info.frame_times, options.landmarks, options.path,
        annotate::PaceOptions{}, options.height_m);
  } catch (const Error& e) {
    notes->push_back("query " + name + " has no ground truth: " + e.what());
    return std::nullopt;
  }
}

// The reference trajectory given for sequence `name`, or an empty path.
fs::path GroundTruthOf(const VideoImportOptions& options,
                       const std::string& name) {
  for (const auto& [n, file] : options.ground_truth) {
    if (n == name) return file;
  }
  return {};
}

VideoInputs ReadInputs(const fs::path& survey_video,
                       const VideoImportOptions& options) {
  VideoInputs in;
  in.survey = ProbeVideoFile(survey_video);
  for (const auto& [name, file] : options.ground_truth) ReadTum(file);
  for (const auto& [name, video] : options.queries) {
    ProbeVideoFile(video);
    in.query_gt.push_back(
        options.landmarks.empty()
            ? std::nullopt
            : QueryGroundTruth(name, video, options, &in.notes));
  }
  in.camera = ReadCamera(survey_video, options);
  if (!options.gpx.empty()) {
    in.gpx = ReadSurveyGps(options.gpx, in.survey, &in.notes);
  }
  if (!options.landmarks.empty()) {
    const CsvTable landmarks = ReadCsv(options.landmarks);
    landmarks.RequireColumns({"id"});
    in.clicks =
        SurveyClicks(survey_video, in.survey, landmarks.size(), &in.notes);
  }
  if (!options.marks.empty() && !fs::is_directory(options.marks)) {
    throw FileError(options.marks.string(), "is not a folder of photos");
  }
  if (!options.path.empty()) annotate::ReadPathCsv(options.path);
  return in;
}

// The folder for the dataset: refused if it holds one, unless force.
void PrepareOut(const fs::path& out, bool force) {
  if (fs::exists(out / "dataset.yaml") && !force) {
    throw FileError(out.string(),
                    "already holds a dataset (use --force to replace it)");
  }
  EnsureWritableDirectory(out);
}

// out/stem plus the source's extension, linked or copied from it.
fs::path Place(const fs::path& source, const fs::path& out,
               const std::string& stem, bool copy) {
  const fs::path target = out / (stem + source.extension().string());
  std::error_code ec;
  if (fs::equivalent(source, target, ec)) return target;
  fs::remove_all(target, ec);
  LinkOrCopy(source, target, copy);
  return target;
}

}  // namespace

ImportResult ImportVideo(const fs::path& survey_video, const fs::path& out,
                         const VideoImportOptions& options) {
  options.Check();
  VideoInputs in = ReadInputs(survey_video, options);
  PrepareOut(out, options.force);
  DatasetManifest m;
  m.name = fs::absolute(out).lexically_normal().filename().string();
  if (m.name.empty()) m.name = "recording";
  m.camera = out / "camera.yaml";
  WriteCameraYaml(m.camera, in.camera);
  m.survey.name = "survey";
  m.survey.video = Place(survey_video, out, "survey", options.copy);
  if (const fs::path gt = GroundTruthOf(options, "survey"); !gt.empty()) {
    m.survey.ground_truth = Place(gt, out, "survey_gt", true);
  }
  ImportResult result;
  result.sequences.push_back(
      {"survey", static_cast<int>(in.survey.frame_times.size()), 0});
  for (std::size_t i = 0; i < options.queries.size(); ++i) {
    const auto& [name, video] = options.queries[i];
    Sequence q;
    q.name = name;
    q.video = Place(video, out, "query_" + name, options.copy);
    const std::optional<annotate::PaceGroundTruth>& gt = in.query_gt[i];
    const fs::path reference = GroundTruthOf(options, name);
    int with_truth = gt ? static_cast<int>(gt->positions.size()) : 0;
    if (!reference.empty()) {
      q.ground_truth = Place(reference, out, "query_" + name + "_gt", true);
      with_truth = static_cast<int>(ReadTum(reference).size());
    } else if (gt) {
      q.ground_truth = out / ("query_" + name + "_gt.txt");
      WriteTum(q.ground_truth, gt->positions,
               annotate::ClickGroundTruthHeader(video.string(), *gt));
    }
    m.queries.push_back(q);
    result.sequences.push_back(
        {name, static_cast<int>(ProbeVideoFile(video).frame_times.size()),
         with_truth});
  }
  if (in.gpx) {
    m.survey.gps = Place(options.gpx, out, "survey", true);
    m.geo_origin = in.gpx->points.front().position;
  }
  if (!options.landmarks.empty()) {
    m.landmarks = Place(options.landmarks, out, "landmarks", true);
    if (!in.clicks.empty()) {
      m.survey.clicks = out / "survey_clicks.csv";
      annotate::WriteClicksCsv(m.survey.clicks, in.clicks);
    }
  }
  const fs::path path = options.path.empty()
                            ? fs::path()
                            : Place(options.path, out, "path", true);
  if (!options.marks.empty()) {
    m.marks = MarksSurvey{Place(options.marks, out, "marks", options.copy),
                          options.mark_spacing_m, path};
  }
  result.manifest = out / "dataset.yaml";
  WriteDatasetManifest(result.manifest, m);
  result.notes = std::move(in.notes);
  return result;
}

}  // namespace vl
