#include "localizer/mapping/build_stages.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/video_file.h"
#include "localizer/sfm/colmap_database.h"
#include "localizer/sfm/colmap_model.h"
#include "localizer/sfm/two_view_consistency.h"

namespace vl {
namespace {

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The frames of the survey that pass IsCandidate, with their measures.
struct Candidates {
  std::vector<FrameMeasure> measures;
  std::vector<Frame> frames;
  int frames_read = 0;
};

Candidates ReadCandidates(const DatasetManifest& manifest,
                          const FrameSelectionOptions& options,
                          const ProgressCallback& progress) {
  FrameSourceOptions source_options;
  source_options.fps = manifest.survey.fps;
  source_options.times = manifest.survey.times;
  source_options.grey = true;
  const std::unique_ptr<FrameSource> source =
      OpenFrameSource(manifest.survey.video.string(), source_options);
  Candidates candidates;
  ProgressMeter meter("read survey", source->frame_count(), progress);
  while (std::optional<Frame> frame = source->Next()) {
    ++candidates.frames_read;
    meter.Update(candidates.frames_read);
    if (!IsCandidate(frame->index, options) || frame->image.empty()) continue;
    candidates.measures.push_back(
        MeasureFrame(frame->image, frame->index, options));
    candidates.frames.push_back(std::move(*frame));
  }
  return candidates;
}

std::string SelectionFailure(const FrameSelection& selection) {
  return "frame selection kept " + std::to_string(selection.selected.size()) +
         " of " + std::to_string(selection.candidates) + " candidate frames (" +
         std::to_string(selection.black) + " black, " +
         std::to_string(selection.blurred) + " blurred, " +
         std::to_string(selection.static_frames) +
         " static); at least 2 are needed";
}

}  // namespace

MapperRun RunMapperAttempt(const BuildOptions& options,
                           const InitialPairSetting& setting,
                           const std::filesystem::path& database,
                           const std::filesystem::path& work_dir,
                           const std::vector<int>& selected_frames,
                           const std::vector<PairResult>& pairs,
                           ThreadPool* pool) {
  MapperOptions mapper = options.mapper;
  mapper.init_max_forward_motion = setting.max_forward_motion;
  mapper.init_min_tri_angle = setting.min_tri_angle_deg;
  MapperRun run;
  run.mapped = RunColmapMapper(database, work_dir, mapper, pool);
  const Reconstruction& reconstruction = run.mapped.reconstruction;
  run.attempt.setting = setting;
  run.attempt.seconds = run.mapped.seconds;
  run.attempt.sub_models = static_cast<int>(run.mapped.models.size());
  const bool has_model = run.mapped.success && !reconstruction.images.empty() &&
                         !reconstruction.points.empty();
  if (has_model) {
    run.attempt.registered_frames =
        static_cast<int>(reconstruction.images.size());
    run.attempt.consistency = MeasureTwoViewConsistency(
        reconstruction, selected_frames, pairs, options.consistency);
    spdlog::info(
        "build: mapper (init_max_forward_motion {}, init_min_tri_angle {}): "
        "{}/{} frames, {}",
        setting.max_forward_motion, setting.min_tri_angle_deg,
        run.attempt.registered_frames, selected_frames.size(),
        run.attempt.consistency.Summary());
  } else {
    run.failure = run.mapped.success
                      ? "COLMAP reconstructed no model"
                      : "COLMAP mapper failed: " + run.mapped.failure_reason;
    spdlog::info(
        "build: mapper (init_max_forward_motion {}, "
        "init_min_tri_angle {}): {}",
        setting.max_forward_motion, setting.min_tri_angle_deg, run.failure);
  }
  return run;
}

namespace {

// The survey ground truth (read here if the alignment did not), else the
// priors, else the GPS track, in ENU about the geo origin (or the first fix).
TravelTrack ChooseTravelTrack(const BuildInputs& inputs) {
  const Sequence& survey = inputs.manifest.survey;
  TravelTrack travel;
  if (!inputs.survey_gt.empty()) {
    travel = {inputs.survey_gt, "survey ground truth", false};
  } else if (!survey.ground_truth.empty()) {
    travel = {ReadTum(survey.ground_truth), "survey ground truth", false};
  } else if (!inputs.priors.empty()) {
    travel = {inputs.priors.positions, "priors", inputs.priors.source == "gpx"};
  } else {
    const GpxTrack gpx = !inputs.gpx.points.empty() ? inputs.gpx
                         : !survey.gps.empty()      ? ReadGpx(survey.gps)
                                                    : GpxTrack{};
    if (!gpx.points.empty()) {
      const GeoPoint origin =
          inputs.manifest.geo_origin.value_or(gpx.points.front().position);
      travel = {GpsTrajectory(gpx, origin), "gps", true};
    }
  }
  return travel;
}

// The GPS clock offset to start from (seconds the video started after the
// track's first fix) and where it came from: the flag's, else the survey
// video's creation time against the track's first fix, else none.
std::pair<double, std::string> GpsClockStart(
    const GpxTrack& gpx, const GpsOffsetSpec& spec,
    const std::filesystem::path& video) {
  if (spec.mode == GpsOffsetSpec::Mode::kGiven) return {spec.offset_s, "flag"};
  if (!std::filesystem::is_regular_file(video)) return {0.0, "first-fix"};
  const VideoFileInfo info = ProbeVideoFile(video);
  if (!info.creation_time_s) return {0.0, "first-fix"};
  return {*info.creation_time_s - gpx.points.front().t, "creation-time"};
}

void StartGpsClock(BuildInputs* inputs) {
  if (inputs->gpx.points.empty()) {
    throw FileError(inputs->gps_file.string(), "GPX track has no points");
  }
  std::tie(inputs->gps_start_offset_s, inputs->gps_start_offset_from) =
      GpsClockStart(inputs->gpx, inputs->gps_offset,
                    inputs->manifest.survey.video);
}

// --priors: a TUM file, the survey's ground truth (survey-gt), or a GPX
// track (by its extension) on the video's clock as the gps: alignment's
// starts (GpsClockStart; not estimated).
PriorTrack ReadPriors(const BuildOptions& options, const BuildInputs& inputs) {
  if (options.priors == kSurveyGtPriors) {
    if (inputs.manifest.survey.ground_truth.empty()) {
      throw ConfigError("--priors survey-gt: " + inputs.manifest.file.string() +
                        " has no survey ground_truth");
    }
    return ReadTumPriors(inputs.manifest.survey.ground_truth);
  }
  std::string extension = options.priors.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (extension != ".gpx") return ReadTumPriors(options.priors);
  if (!inputs.manifest.geo_origin) {
    throw ConfigError("--priors " + options.priors.string() + ": " +
                      inputs.manifest.file.string() +
                      " has no geo_origin to place a GPX track about");
  }
  const GpxTrack gpx = ReadGpx(options.priors);
  if (gpx.points.empty()) {
    throw FileError(options.priors.string(), "GPX track has no points");
  }
  const double offset_s =
      GpsClockStart(gpx, inputs.gps_offset, inputs.manifest.survey.video).first;
  return GpxPriors(gpx, *inputs.manifest.geo_origin, offset_s,
                   options.prior_sources);
}

// Fails naming the GPX file when its fixes, on the video's clock, miss the
// mapped frames' time span.
void CheckGpsOverlap(const BuildInputs& inputs,
                     const std::vector<TimedCentre>& centres, double offset_s) {
  if (centres.empty()) return;
  const double first = inputs.gpx.points.front().t;
  const double gps_begin = -offset_s;
  const double gps_end = inputs.gpx.points.back().t - first - offset_s;
  double begin = centres.front().t, end = centres.front().t;
  for (const TimedCentre& c : centres) {
    begin = std::min(begin, c.t);
    end = std::max(end, c.t);
  }
  if (gps_end >= begin && gps_begin <= end) return;
  char text[256];
  std::snprintf(text, sizeof(text),
                "the track (%.1f to %.1f s on the video's clock, offset %.2f "
                "s) does not overlap the mapped survey frames (%.1f to %.1f "
                "s); --gps-offset sets the clock offset",
                gps_begin, gps_end, offset_s, begin, end);
  throw FileError(inputs.gps_file.string(), text);
}

// --gps-offset auto: the offset the survey's fit finds from `start_s`,
// refused, naming the GPX, when none fits or the survey does not fix it (its
// standard error is over gps_offset_max_sigma_s, or another offset fits as
// well).
GpsOffsetEstimate EstimatedGpsOffset(const BuildInputs& inputs,
                                     const std::vector<TimedCentre>& centres,
                                     double start_s, const Sim3Options& sim3,
                                     const AlignmentOptions& options) {
  std::string why;
  const std::optional<GpsOffsetEstimate> found =
      EstimateGpsOffset(centres, inputs.gpx, *inputs.manifest.geo_origin,
                        start_s, sim3, options, &why);
  const std::string file = inputs.gps_file.string();
  if (!found) {
    throw FileError(file, "no GPS clock offset within " +
                              FormatGeneral(options.gps_offset_range_s, 6) +
                              " s of the start fits the survey (" + why + ")");
  }
  std::string unfixed;
  if (!(found->sigma_s <= options.gps_offset_max_sigma_s)) {
    unfixed = " (" + FormatFixed(found->offset_s, 2) + " +- " +
              FormatFixed(found->sigma_s, 2) + " s, more than " +
              FormatGeneral(options.gps_offset_max_sigma_s, 6) + " s)";
  } else if (std::isfinite(found->rival_s)) {
    unfixed = ": " + FormatFixed(found->rival_s, 2) +
              " s fits it nearly as well as " +
              FormatFixed(found->offset_s, 2) + " s";
  }
  if (!unfixed.empty()) {
    throw FileError(file,
                    "the survey does not fix the GPS clock offset" + unfixed +
                        "; the walk hardly turns or changes speed for "
                        "fixes this noisy: give "
                        "--gps-offset SECONDS, or leave it out to use the "
                        "video's creation time");
  }
  return *found;
}

AlignmentResult AlignToGps(const BuildInputs& inputs,
                           const std::vector<TimedCentre>& centres,
                           const AlignmentOptions& options) {
  Sim3Options sim3 = options.sim3;
  sim3.robust = true;
  sim3.huber_m = options.gps_huber_m;
  const GeoPoint& origin = *inputs.manifest.geo_origin;
  double offset = inputs.gps_start_offset_s;
  std::string from = inputs.gps_start_offset_from;
  GpsOffsetEstimate found;  // sigma_s 0 when the offset is given.
  if (inputs.gps_offset.mode == GpsOffsetSpec::Mode::kEstimate) {
    found = EstimatedGpsOffset(inputs, centres, offset, sim3, options);
    offset = found.offset_s;
    from = "estimated";
  } else {
    CheckGpsOverlap(inputs, centres, offset);
  }
  const Trajectory gps = GpsTrajectory(inputs.gpx, origin, offset);
  AlignmentResult result = LevelWithCameras(
      AlignCentresUpright(centres, gps, sim3, options.gps_max_time_gap_s, "gps",
                          options.gps_up_lever_m),
      centres, gps, options);
  result.source_file = inputs.gps_file;
  result.gps_offset_s = offset;
  result.gps_offset_from = from;
  result.gps_offset_sigma_s = found.sigma_s;
  result.gps_fix_correlation = found.fix_correlation;
  spdlog::info(
      "build: GPS clock offset {:.2f} +- {:.2f} s ({}); vertical tilted {:.2f} "
      "deg toward the cameras'",
      offset, found.sigma_s, from, result.levelled_deg);
  return result;
}

// distance: the survey's landmark passes, which must include both landmarks.
void ReadDistanceInputs(BuildInputs* inputs) {
  inputs->passes = ReadLandmarkPasses(inputs->manifest);
  for (const std::string& id :
       {inputs->align.landmark_a, inputs->align.landmark_b}) {
    const bool found =
        std::any_of(inputs->passes.begin(), inputs->passes.end(),
                    [&](const LandmarkPass& p) { return p.id == id; });
    if (!found) {
      throw FileError(inputs->manifest.landmarks.string(),
                      "no landmark '" + id + "' (--align distance)");
    }
  }
}

// distance: the scale from the taped distance, then, with --orient gps:, the
// rotation and translation fitted to the GPS track at that scale.
AlignmentResult AlignToDistance(const BuildInputs& inputs,
                                const std::vector<TimedCentre>& centres,
                                const AlignmentOptions& options) {
  AlignmentResult scaled =
      AlignDistance(centres, inputs.passes, inputs.align, options);
  // The passes' times, which place the landmarks, are the survey's clicks.
  scaled.source_file = inputs.manifest.survey.clicks;
  if (!scaled.ok || !inputs.orient.gps) return scaled;
  const double scale = scaled.world_from_model.scale;
  std::vector<TimedCentre> metric = centres;
  for (TimedCentre& c : metric) c.centre *= scale;
  AlignmentOptions rigid = options;
  rigid.sim3.estimate_scale = false;
  AlignmentResult oriented = AlignToGps(inputs, metric, rigid);
  if (!oriented.ok) return oriented;
  oriented.method = scaled.method;
  oriented.orientation = "gps";
  oriented.model_distance = scaled.model_distance;
  oriented.taped_distance_m = scaled.taped_distance_m;
  oriented.world_from_model =
      oriented.world_from_model *
      Sim3d(scale, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  return oriented;
}

}  // namespace

BuildInputs ReadBuildInputs(const BuildOptions& options) {
  BuildInputs inputs;
  inputs.align = AlignSpec::Parse(options.align);
  inputs.orient = OrientSpec::Parse(options.orient);
  const AlignSpec::Method method = inputs.align.method;
  inputs.manifest = ReadDatasetManifest(options.dataset);
  const DatasetManifest& manifest = inputs.manifest;
  inputs.camera = ReadCameraYaml(manifest.camera);
  if (method == AlignSpec::Method::kSurveyGt) {
    if (manifest.survey.ground_truth.empty()) {
      throw ConfigError("--align survey-gt: " + manifest.file.string() +
                        " has no survey ground_truth");
    }
    inputs.survey_gt = ReadTum(manifest.survey.ground_truth);
  }
  const bool uses_gps = method == AlignSpec::Method::kGps || inputs.orient.gps;
  if ((method == AlignSpec::Method::kControl || uses_gps) &&
      !manifest.geo_origin) {
    throw ConfigError("--align " + inputs.align.Name() + ": " +
                      manifest.file.string() +
                      " has no geo_origin to align about");
  }
  if (method == AlignSpec::Method::kControl) {
    inputs.control = ReadControlPoints(inputs.align.file);
  }
  if (method == AlignSpec::Method::kDistance) ReadDistanceInputs(&inputs);
  inputs.gps_offset = GpsOffsetSpec::Parse(options.gps_offset);
  if (uses_gps) {
    inputs.gps_file =
        inputs.orient.gps ? inputs.orient.file : inputs.align.file;
    if (inputs.gps_file.empty()) {  // gps alone: the dataset's own track.
      if (manifest.survey.gps.empty()) {
        throw ConfigError("--align/--orient gps: " + manifest.file.string() +
                          " gives the survey no gps track");
      }
      inputs.gps_file = manifest.survey.gps;
    }
    inputs.gpx = ReadGpx(inputs.gps_file);
    StartGpsClock(&inputs);
  }
  if (!options.priors.empty()) inputs.priors = ReadPriors(options, inputs);
  if (!options.locations.empty()) {
    inputs.locations = ReadLocations(options.locations);
  }
  inputs.travel = ChooseTravelTrack(inputs);
  return inputs;
}

SurveySelection SelectSurveyFrames(const DatasetManifest& manifest,
                                   const FrameSelectionOptions& options,
                                   const ProgressCallback& progress) {
  Candidates candidates = ReadCandidates(manifest, options, progress);
  if (candidates.frames.empty()) {
    throw Error("no readable frames in " + manifest.survey.video.string());
  }
  SurveySelection result;
  result.frames_read = candidates.frames_read;
  result.selection = SelectFrames(candidates.measures, options);
  if (result.selection.selected.size() < 2) {
    throw Error(SelectionFailure(result.selection));
  }
  for (int i : result.selection.selected) {
    const Frame& frame = candidates.frames[i];
    result.selected_frames.push_back(frame.index);
    result.frame_times[frame.index] = frame.timestamp;
    result.images.push_back(frame.image);
  }
  spdlog::info(
      "build: selected {} of {} candidate frames ({} black, {} blurred, {} "
      "static)",
      result.selected_frames.size(), result.selection.candidates,
      result.selection.black, result.selection.blurred,
      result.selection.static_frames);
  return result;
}

std::vector<FrameFeatures> ExtractSurveyFeatures(
    const std::vector<Image>& images, const SiftOptions& options,
    ThreadPool* pool, const ProgressCallback& progress) {
  std::vector<FrameFeatures> features(images.size());
  ProgressMeter meter("features", static_cast<long>(images.size()), progress);
  std::atomic<long> done{0};
  const auto extract = [&](std::size_t i) {
    features[i] = ExtractSift(images[i], options, nullptr);
    meter.Update(++done);
  };
  if (pool != nullptr) {
    pool->ParallelFor(0, images.size(), extract);
  } else {
    for (std::size_t i = 0; i < images.size(); ++i) extract(i);
  }
  return features;
}

WindowSchedule ScheduleForPlaces(const WindowSchedule& schedule,
                                 const std::vector<SurveyPlace>& places) {
  const bool travel_known = std::any_of(
      places.begin(), places.end(),
      [](const SurveyPlace& p) { return std::isfinite(p.travelled_m); });
  if (schedule.window_m <= 0.0 || travel_known) return schedule;
  if (schedule.window <= 0 && schedule.window_s <= 0.0) {
    throw ConfigError(
        "a matching window in metres needs the survey's travel: survey "
        "ground truth, priors or GPS");
  }
  spdlog::warn(
      "build: the survey's travel is unknown (no ground truth, priors or "
      "GPS): the matching window has no limit in metres");
  WindowSchedule used = schedule;
  used.window_m = 0.0;
  return used;
}

MatchingResult MatchSurveyFrames(const DatasetManifest& manifest,
                                 const std::vector<SurveyPlace>& places,
                                 const std::vector<FrameFeatures>& features,
                                 const Camera& camera,
                                 const MatchingOptions& options,
                                 ThreadPool* pool,
                                 const ProgressCallback& progress) {
  MatchingOptions matching_options = options;
  if (manifest.survey.kind == "intermittent" && !matching_options.unordered) {
    spdlog::info("build: {} is a set of stills: matching all pairs",
                 manifest.survey.video.string());
    matching_options.unordered = true;
  }
  MatchingResult matching =
      MatchFrames(places, features, camera, matching_options, pool, progress);
  if (matching.pairs_verified == 0) {
    throw Error("no frame pair passed geometric verification (" +
                std::to_string(matching.pairs.size()) + " pairs tried)");
  }
  return matching;
}

void WriteSurveyDatabase(const std::filesystem::path& path,
                         const Camera& camera,
                         const std::vector<int>& selected_frames,
                         const std::vector<FrameFeatures>& features,
                         const std::vector<PairResult>& pairs) {
  std::filesystem::remove(path);
  WriteColmapDatabase(path, camera, selected_frames, features, pairs);
}

std::vector<InitialPairSetting> MapperSettingsToTry(
    const BuildOptions& options) {
  std::vector<InitialPairSetting> settings = {
      {options.mapper.init_max_forward_motion,
       options.mapper.init_min_tri_angle}};
  const bool forced_pair = options.mapper.init_image_id1 != -1;
  if (!forced_pair) {
    settings.insert(settings.end(), options.mapper_retries.begin(),
                    options.mapper_retries.end());
  }
  return settings;
}

std::size_t BestMapperAttempt(
    const std::vector<BuildResult::MapperAttempt>& attempts) {
  auto better = [](const BuildResult::MapperAttempt& a,
                   const BuildResult::MapperAttempt& b) {
    if (a.consistency.consistent != b.consistency.consistent)
      return a.consistency.consistent;
    if (a.registered_frames != b.registered_frames)
      return a.registered_frames > b.registered_frames;
    return a.consistency.DisagreeingFraction() <
           b.consistency.DisagreeingFraction();
  };
  std::size_t best = 0;
  for (std::size_t i = 1; i < attempts.size(); ++i) {
    if (better(attempts[i], attempts[best])) best = i;
  }
  return best;
}

Camera MapperStartCamera(const Camera& survey, bool refine_intrinsics) {
  Camera camera = survey;
  if (refine_intrinsics && camera.model == Camera::Model::kPinhole) {
    camera.model = Camera::Model::kOpenCV;
  }
  return camera;
}

MappingResult MapWithRetries(const BuildOptions& options,
                             const std::filesystem::path& database,
                             const std::filesystem::path& scratch,
                             const std::vector<int>& selected_frames,
                             const std::vector<PairResult>& pairs,
                             ThreadPool* pool,
                             const ProgressCallback& progress) {
  const std::vector<InitialPairSetting> settings = MapperSettingsToTry(options);
  const int enough_frames = static_cast<int>(std::ceil(
      options.min_registered_fraction * selected_frames.size() - 1e-9));
  MappingResult result;
  std::vector<Reconstruction> models;
  std::string last_failure;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const std::string retry = std::to_string(i);
    const std::string label = i == 0 ? std::string("COLMAP mapper")
                                     : "COLMAP mapper, retry " + retry + "/" +
                                           std::to_string(settings.size() - 1);
    if (progress) progress(Progress{label, 0, 0, 0.0, 0.0});
    MapperRun run = RunMapperAttempt(
        options, settings[i], database,
        scratch / (i == 0 ? std::string("mapper") : "mapper-retry" + retry),
        selected_frames, pairs, pool);
    if (!run.failure.empty()) last_failure = run.failure;
    result.attempts.push_back(run.attempt);
    models.push_back(std::move(run.mapped.reconstruction));
    if (run.attempt.consistency.consistent &&
        run.attempt.registered_frames >= enough_frames) {
      break;
    }
  }
  // The passing run if there is one, since every earlier run was
  // inconsistent or had fewer frames.
  const std::size_t kept = BestMapperAttempt(result.attempts);
  BuildResult::MapperAttempt& attempt = result.attempts[kept];
  if (attempt.registered_frames == 0) throw Error(last_failure);
  attempt.kept = true;
  if (!attempt.consistency.consistent) {
    spdlog::warn(
        "build: no mapper run agrees with the frame pairs' own geometry; "
        "keeping the most consistent ({}): the model may be bent",
        attempt.consistency.Summary());
  }
  result.reconstruction = std::move(models[kept]);
  return result;
}

PriorBundleResult AdjustWithPriors(const Reconstruction& reconstruction,
                                   const PriorTrack& priors,
                                   double fallback_sigma_m,
                                   const std::map<int, double>& frame_times,
                                   const AlignmentOptions& alignment,
                                   const PriorBundleOptions& options,
                                   ThreadPool* pool) {
  // GPS fixes come once a second and err by metres: matched as far and
  // fitted as robustly as the gps: alignment's.
  const bool gps = priors.source == "gpx";
  Sim3Options sim3 = alignment.sim3;
  if (gps) {
    sim3.robust = true;
    sim3.huber_m = alignment.gps_huber_m;
  }
  const double max_gap_s =
      gps ? alignment.gps_max_time_gap_s : alignment.max_time_gap_s;
  const AlignmentResult fit =
      AlignCentres(CameraCentres(reconstruction, frame_times), priors.positions,
                   sim3, max_gap_s, "priors");
  if (!fit.ok) throw Error("--priors: " + fit.message);
  std::vector<PositionPrior> position_priors;
  for (const auto& [frame, time] : frame_times) {
    const auto p = PositionAt(priors.positions, time, max_gap_s);
    if (p) {
      position_priors.push_back(PositionPrior{
          frame, *p, PriorSigmaAt(priors, time, fallback_sigma_m)});
    }
  }
  return BundleAdjustWithPriors(reconstruction, position_priors,
                                fit.world_from_model, options, pool);
}

AlignmentResult AlignToWorld(const BuildInputs& inputs,
                             const Reconstruction& reconstruction,
                             const std::map<int, double>& frame_times,
                             const AlignmentOptions& options) {
  AlignmentResult alignment;
  switch (inputs.align.method) {
    case AlignSpec::Method::kNone:
      alignment.ok = true;
      alignment.method = "none";
      break;
    case AlignSpec::Method::kSurveyGt:
      alignment = AlignCentres(CameraCentres(reconstruction, frame_times),
                               inputs.survey_gt, options.sim3,
                               options.max_time_gap_s, "survey-gt");
      alignment.source_file = inputs.manifest.survey.ground_truth;
      break;
    case AlignSpec::Method::kControl:
      alignment = AlignControlPoints(inputs.control,
                                     *inputs.manifest.geo_origin, options.sim3);
      alignment.source_file = inputs.align.file;
      break;
    case AlignSpec::Method::kGps:
      alignment = AlignToGps(inputs, CameraCentres(reconstruction, frame_times),
                             options);
      break;
    case AlignSpec::Method::kDistance:
      alignment = AlignToDistance(
          inputs, CameraCentres(reconstruction, frame_times), options);
      break;
  }
  if (!alignment.ok) {
    // A fit the input cannot give is that file's problem.
    if (!alignment.source_file.empty()) {
      throw FileError(alignment.source_file.string(), alignment.message);
    }
    throw Error(alignment.message);
  }
  return alignment;
}

double PriorFallbackSigma(const BuildOptions& options,
                          const PriorTrack& priors) {
  return options.prior_sigma_m > 0.0
             ? options.prior_sigma_m
             : DefaultPriorSigma(priors, options.prior_sources);
}

ModelCheck CheckPlacedScale(const Reconstruction& reconstruction,
                            const AlignmentResult& alignment,
                            const BuildInputs& inputs,
                            const std::map<int, double>& frame_times,
                            const BuildOptions& options) {
  Trajectory reference;
  double segment_m = options.checks.scale_segment_m;
  double max_gap_s = options.alignment.max_time_gap_s;
  if (inputs.align.method == AlignSpec::Method::kSurveyGt) {
    reference = inputs.survey_gt;
  } else if (inputs.align.method == AlignSpec::Method::kGps) {
    reference = GpsTrajectory(inputs.gpx, *inputs.manifest.geo_origin,
                              alignment.gps_offset_s);
    segment_m = options.checks.gps_scale_segment_m;
    max_gap_s = options.alignment.gps_max_time_gap_s;
  } else {
    return UncheckedSegmentScale("no reference track (alignment " +
                                 alignment.method + ")");
  }
  std::sort(
      reference.begin(), reference.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  std::vector<TimedCentre> centres = CameraCentres(reconstruction, frame_times);
  std::sort(
      centres.begin(), centres.end(),
      [](const TimedCentre& a, const TimedCentre& b) { return a.t < b.t; });
  std::vector<Eigen::Vector3d> aligned, positions;
  for (const TimedCentre& c : centres) {
    const std::optional<Eigen::Vector3d> p =
        PositionAt(reference, c.t, max_gap_s);
    if (!p) continue;
    aligned.push_back(alignment.world_from_model * c.centre);
    positions.push_back(*p);
  }
  return CheckSegmentScale(aligned, positions, segment_m, options.checks);
}

PlacedModel PlaceModel(Reconstruction mapped, const BuildInputs& inputs,
                       const std::map<int, double>& frame_times,
                       const BuildOptions& options, ThreadPool* pool) {
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
  };
  PlacedModel placed;
  placed.mapped_stats = ComputeStats(mapped);
  Clock::time_point start = Clock::now();
  if (!inputs.priors.empty()) {
    placed.prior_bundle = AdjustWithPriors(
        mapped, inputs.priors, PriorFallbackSigma(options, inputs.priors),
        frame_times, options.alignment, options.prior_bundle, pool);
    mapped = std::move(placed.prior_bundle.reconstruction);
    placed.prior_bundle.reconstruction = {};
    placed.priors_used = true;
    placed.priors_s = seconds_since(start);
    start = Clock::now();
  }
  placed.alignment =
      AlignToWorld(inputs, mapped, frame_times, options.alignment);
  placed.segment_scale =
      CheckPlacedScale(mapped, placed.alignment, inputs, frame_times, options);
  placed.reconstruction = std::move(mapped);
  placed.align_s = seconds_since(start);
  return placed;
}

CompressionResult CompressSurvey(const Reconstruction& reconstruction,
                                 const std::vector<int>& selected_frames,
                                 std::vector<FrameFeatures> features,
                                 const CompressionOptions& options) {
  std::map<int, FrameFeatures> by_frame;
  for (std::size_t i = 0; i < features.size(); ++i) {
    by_frame[selected_frames[i]] = std::move(features[i]);
  }
  features.clear();
  return CompressReconstruction(reconstruction, by_frame, options);
}

Model AssembleModel(const Reconstruction& reconstruction,
                    const BuildInputs& inputs,
                    const std::map<int, double>& frame_times,
                    const AlignmentResult& alignment,
                    CompressionResult* compression, bool refined_intrinsics) {
  Model model;
  model.camera =
      reconstruction.camera.width > 0 ? reconstruction.camera : inputs.camera;
  model.camera.source =
      refined_intrinsics ? "self-calibration" : inputs.camera.source;
  model.camera.rms_px = refined_intrinsics ? 0.0 : inputs.camera.rms_px;
  // COLMAP knows nothing of the shutter: it is the survey camera's.
  model.camera.readout_s = inputs.camera.readout_s;
  model.camera.readout = inputs.camera.readout;
  model.points = std::move(compression->points);
  model.observations = std::move(compression->observations);
  model.descriptors = std::move(compression->descriptors);
  model.descriptor_point = std::move(compression->descriptor_point);
  model.world_from_model = alignment.world_from_model;
  model.geo_origin = inputs.manifest.geo_origin;
  model.locations = inputs.locations;
  for (const auto& [frame, image] : reconstruction.images) {
    model.frames.push_back(
        ModelFrame{frame, frame_times.at(frame), image.cam_from_world});
  }
  return model;
}

ModelProvenance BuildProvenance(
    const BuildOptions& options, const DatasetManifest& manifest,
    const std::vector<BuildResult::MapperAttempt>& attempts) {
  ModelProvenance provenance;
  provenance.tool_version = "vl-build " VL_VERSION;
  provenance.dataset = manifest.file.string();
  provenance.created_utc = NowUtc();
  nlohmann::json settings = nlohmann::json::parse(BuildSettingsJson(options));
  for (const BuildResult::MapperAttempt& kept : attempts) {
    if (!kept.kept) continue;
    settings["mapper_init_max_forward_motion"] =
        kept.setting.max_forward_motion;
    settings["mapper_init_min_tri_angle_deg"] = kept.setting.min_tri_angle_deg;
  }
  settings["mapper_runs"] = attempts.size();
  provenance.settings_json = settings.dump();
  return provenance;
}

}  // namespace vl
