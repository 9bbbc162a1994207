#include "localizer/mapping/build_pipeline.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/tum.h"
#include "localizer/sfm/colmap_database.h"

namespace vl {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Removes the scratch folder on every way out unless asked to keep it.
class ScratchDir {
 public:
  ScratchDir(std::filesystem::path requested, bool keep) : keep_(keep) {
    if (requested.empty()) {
      std::random_device rd;
      requested = std::filesystem::temp_directory_path() /
                  ("vl-build-" + std::to_string(::getpid()) + "-" +
                   std::to_string(rd()));
      owned_ = true;
    }
    path_ = requested;
    EnsureWritableDirectory(path_);
  }
  ~ScratchDir() {
    if (owned_ && !keep_) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
  bool owned_ = false;
};

nlohmann::json SettingsJson(const BuildOptions& o) {
  return {{"dataset", o.dataset.string()},
          {"align", o.align},
          {"priors", o.priors.string()},
          {"frame_step", o.selection.frame_step},
          {"black_mean", o.selection.black_mean},
          {"blur_ratio", o.selection.blur_ratio},
          {"static_diff", o.selection.static_diff},
          {"sift_max_features", o.sift.max_features},
          {"sift_tile_size_px", o.sift.tile_size_px},
          {"window", o.matching.schedule.window},
          {"ratio", o.matching.descriptor.ratio},
          {"min_frames", o.compression.min_frames},
          {"descriptors", DescriptorModeName(o.compression.descriptors)}};
}

nlohmann::json RowJson(const StorageRow& row) {
  return {{"name", row.name},
          {"points", row.points},
          {"descriptors", row.descriptors},
          {"bytes", row.bytes}};
}

// The mapper with options.mapper's initial-pair settings, then with each of
// options.mapper_retries while the model fails the two-view check or misses
// frames (BuildOptions). Records every run in result->mapper_attempts and
// returns the kept one's; throws when no run produced a model.
MapperResult MapWithRetries(const BuildOptions& options,
                            const std::filesystem::path& database,
                            const std::filesystem::path& scratch,
                            const std::vector<PairResult>& pairs,
                            ThreadPool* pool, const ProgressCallback& progress,
                            BuildResult* result) {
  std::vector<InitialPairSetting> settings = {
      {options.mapper.init_max_forward_motion,
       options.mapper.init_min_tri_angle}};
  const bool forced_pair = options.mapper.init_image_id1 != -1;
  if (!forced_pair) {
    settings.insert(settings.end(), options.mapper_retries.begin(),
                    options.mapper_retries.end());
  }
  const int selected = static_cast<int>(result->selected_frames.size());
  const int enough_frames = static_cast<int>(
      std::ceil(options.min_registered_fraction * selected - 1e-9));
  std::vector<MapperResult> runs;
  std::string last_failure;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    MapperOptions mapper = options.mapper;
    mapper.init_max_forward_motion = settings[i].max_forward_motion;
    mapper.init_min_tri_angle = settings[i].min_tri_angle_deg;
    const std::string label = i == 0 ? std::string("COLMAP mapper")
                                     : "COLMAP mapper, retry " +
                                           std::to_string(i) + "/" +
                                           std::to_string(settings.size() - 1);
    if (progress) progress(Progress{label, 0, 0, 0.0, 0.0});
    MapperResult run =
        RunColmapMapper(database,
                        scratch / (i == 0 ? std::string("mapper")
                                          : "mapper-retry" + std::to_string(i)),
                        mapper, pool);
    BuildResult::MapperAttempt attempt;
    attempt.setting = settings[i];
    attempt.seconds = run.seconds;
    attempt.sub_models = static_cast<int>(run.models.size());
    const bool has_model = run.success && !run.reconstruction.images.empty() &&
                           !run.reconstruction.points.empty();
    if (has_model) {
      attempt.registered_frames =
          static_cast<int>(run.reconstruction.images.size());
      attempt.consistency =
          MeasureTwoViewConsistency(run.reconstruction, result->selected_frames,
                                    pairs, options.consistency);
      spdlog::info(
          "build: mapper (init_max_forward_motion {}, init_min_tri_angle {}): "
          "{}/{} frames, {}",
          settings[i].max_forward_motion, settings[i].min_tri_angle_deg,
          attempt.registered_frames, selected, attempt.consistency.Summary());
    } else {
      last_failure = run.success
                         ? "COLMAP reconstructed no model"
                         : "COLMAP mapper failed: " + run.failure_reason;
      spdlog::info(
          "build: mapper (init_max_forward_motion {}, "
          "init_min_tri_angle {}): {}",
          settings[i].max_forward_motion, settings[i].min_tri_angle_deg,
          last_failure);
    }
    result->mapper_attempts.push_back(attempt);
    runs.push_back(std::move(run));
    if (attempt.consistency.consistent &&
        attempt.registered_frames >= enough_frames) {
      break;
    }
  }
  // Best by (consistent, frames, fewest disagreeing pairs): the passing run
  // if there is one, since every earlier run was inconsistent or had fewer
  // frames.
  auto better = [](const BuildResult::MapperAttempt& a,
                   const BuildResult::MapperAttempt& b) {
    if (a.consistency.consistent != b.consistency.consistent)
      return a.consistency.consistent;
    if (a.registered_frames != b.registered_frames)
      return a.registered_frames > b.registered_frames;
    return a.consistency.DisagreeingFraction() <
           b.consistency.DisagreeingFraction();
  };
  std::vector<BuildResult::MapperAttempt>& attempts = result->mapper_attempts;
  std::size_t kept = 0;
  for (std::size_t i = 1; i < attempts.size(); ++i) {
    if (better(attempts[i], attempts[kept])) kept = i;
  }
  if (attempts[kept].registered_frames == 0) throw Error(last_failure);
  attempts[kept].kept = true;
  if (!attempts[kept].consistency.consistent) {
    spdlog::warn(
        "build: no mapper run agrees with the frame pairs' own geometry; "
        "keeping the most consistent ({}): the model may be bent",
        attempts[kept].consistency.Summary());
  }
  return std::move(runs[kept]);
}

}  // namespace

void BuildOptions::Check() const {
  CheckOption(!dataset.empty(), "build: a dataset manifest is required");
  AlignSpec::Parse(align);
  selection.Check();
  sift.Check();
  matching.Check();
  mapper.Check();
  for (const InitialPairSetting& r : mapper_retries) {
    MapperOptions retry = mapper;
    retry.init_max_forward_motion = r.max_forward_motion;
    retry.init_min_tri_angle = r.min_tri_angle_deg;
    retry.Check();
  }
  CheckOption(min_registered_fraction >= 0.0 && min_registered_fraction <= 1.0,
              "build: min_registered_fraction must be in [0, 1]");
  consistency.Check();
  prior_bundle.Check();
  alignment.Check();
  compression.Check();
}

void SetMapperInitialPairs(const std::string& text, BuildOptions* options) {
  const std::string usage =
      "--mapper-init: expected FORWARD:ANGLE[,...] "
      "(e.g. 0.95:16,1.0:2), got '" +
      text + "'";
  // getline drops an empty last item, which is a typo here.
  if (text.empty() || text.back() == ',') throw UsageError(usage);
  std::vector<InitialPairSetting> settings;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) throw UsageError(usage);
    const std::optional<double> forward =
        ParseSingleNumber(item.substr(0, colon));
    const std::optional<double> angle =
        ParseSingleNumber(item.substr(colon + 1));
    if (!forward || !angle) throw UsageError(usage);
    settings.push_back(InitialPairSetting{*forward, *angle});
  }
  if (settings.empty()) throw UsageError(usage);
  options->mapper.init_max_forward_motion = settings.front().max_forward_motion;
  options->mapper.init_min_tri_angle = settings.front().min_tri_angle_deg;
  options->mapper_retries.assign(settings.begin() + 1, settings.end());
}

const BuildResult::MapperAttempt* BuildResult::KeptMapperAttempt() const {
  for (const MapperAttempt& a : mapper_attempts) {
    if (a.kept) return &a;
  }
  return nullptr;
}

std::string MapperInitialPairsText(const BuildOptions& options) {
  std::vector<InitialPairSetting> settings = {
      {options.mapper.init_max_forward_motion,
       options.mapper.init_min_tri_angle}};
  settings.insert(settings.end(), options.mapper_retries.begin(),
                  options.mapper_retries.end());
  std::string text;
  for (const InitialPairSetting& s : settings) {
    char item[64];
    std::snprintf(item, sizeof(item), "%s%g:%g", text.empty() ? "" : ",",
                  s.max_forward_motion, s.min_tri_angle_deg);
    text += item;
  }
  return text;
}

std::string MapperAttemptsSummary(const BuildResult& result) {
  std::string text;
  for (const BuildResult::MapperAttempt& a : result.mapper_attempts) {
    char line[256];
    std::snprintf(
        line, sizeof(line),
        "  mapper (init_max_forward_motion %.2f, init_min_tri_angle "
        "%.1f): %d frames, %s, %.0f s%s\n",
        a.setting.max_forward_motion, a.setting.min_tri_angle_deg,
        a.registered_frames,
        a.registered_frames > 0 ? a.consistency.Summary().c_str() : "no model",
        a.seconds, a.kept ? " [kept]" : "");
    text += line;
  }
  return text;
}

std::vector<NamedLocation> ReadLocations(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), "cannot open locations");
  std::vector<NamedLocation> locations;
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) f.push_back(field);
    const std::string where = "line " + std::to_string(line_no);
    if (!header) {
      if (f != std::vector<std::string>{"id", "name", "x", "y", "z"}) {
        throw FileError(path.string(),
                        where + ": expected header id,name,x,y,z");
      }
      header = true;
      continue;
    }
    if (f.size() != 5)
      throw FileError(path.string(), where + ": expected 5 fields");
    NamedLocation l;
    try {
      std::size_t used = 0;
      l.id = std::stoi(f[0], &used);
      if (used != f[0].size()) throw std::invalid_argument("id");
      l.name = f[1];
      for (int i = 0; i < 3; ++i) {
        l.position[i] = std::stod(f[2 + i], &used);
        if (used != f[2 + i].size() || !std::isfinite(l.position[i])) {
          throw std::invalid_argument("xyz");
        }
      }
    } catch (const std::exception&) {
      throw FileError(path.string(), where + ": bad id or coordinate");
    }
    locations.push_back(l);
  }
  if (!header) throw FileError(path.string(), "empty locations file");
  return locations;
}

std::vector<TimedCentre> CameraCentres(
    const Reconstruction& reconstruction,
    const std::map<int, double>& frame_times) {
  std::vector<TimedCentre> centres;
  for (const auto& [frame, image] : reconstruction.images) {
    const auto t = frame_times.find(frame);
    if (t == frame_times.end()) continue;
    const Rigid3d model_from_cam = image.cam_from_world.Inverse();
    centres.push_back(TimedCentre{frame, t->second, model_from_cam.translation,
                                  model_from_cam.rotation});
  }
  return centres;
}

BuildResult BuildModel(const BuildOptions& options, ThreadPool* pool,
                       const ProgressCallback& progress) {
  options.Check();
  const AlignSpec align = AlignSpec::Parse(options.align);
  const Clock::time_point start = Clock::now();
  BuildResult result;
  auto stage_done = [&](const std::string& name, Clock::time_point since) {
    result.stages_s.emplace_back(name, Seconds(since));
    spdlog::info("build: {} took {:.1f} s", name,
                 result.stages_s.back().second);
  };

  // Manifest and inputs, checked before any long stage.
  Clock::time_point t = Clock::now();
  const DatasetManifest manifest = ReadDatasetManifest(options.dataset);
  result.manifest_name = manifest.name;
  const Camera camera = ReadCameraYaml(manifest.camera);
  Trajectory survey_gt;
  if (align.method == AlignSpec::Method::kSurveyGt) {
    if (manifest.survey.ground_truth.empty()) {
      throw ConfigError("--align survey-gt: " + manifest.file.string() +
                        " has no survey ground_truth");
    }
    survey_gt = ReadTum(manifest.survey.ground_truth);
  }
  if ((align.method == AlignSpec::Method::kControl ||
       align.method == AlignSpec::Method::kGps) &&
      !manifest.geo_origin) {
    throw ConfigError("--align " + align.Name() + ": " +
                      manifest.file.string() +
                      " has no geo_origin to align about");
  }
  std::vector<ControlPoint> control;
  GpxTrack gpx;
  if (align.method == AlignSpec::Method::kControl)
    control = ReadControlPoints(align.file);
  if (align.method == AlignSpec::Method::kGps) gpx = ReadGpx(align.file);
  Trajectory priors;
  if (!options.priors.empty()) priors = ReadTum(options.priors);
  std::vector<NamedLocation> locations;
  if (!options.locations.empty()) locations = ReadLocations(options.locations);

  // Frame selection: every K-th frame, measured as it streams past.
  FrameSourceOptions source_options;
  source_options.fps = manifest.survey.fps;
  source_options.times = manifest.survey.times;
  source_options.grey = true;
  const std::unique_ptr<FrameSource> source =
      OpenFrameSource(manifest.survey.video.string(), source_options);
  std::vector<FrameMeasure> measures;
  std::vector<Frame> candidates;
  {
    ProgressMeter meter("read survey", source->frame_count(), progress);
    while (std::optional<Frame> frame = source->Next()) {
      ++result.frames_read;
      meter.Update(result.frames_read);
      if (!IsCandidate(frame->index, options.selection) || frame->image.empty())
        continue;
      measures.push_back(
          MeasureFrame(frame->image, frame->index, options.selection));
      candidates.push_back(std::move(*frame));
    }
  }
  if (candidates.empty()) {
    throw Error("no readable frames in " + manifest.survey.video.string());
  }
  result.selection = SelectFrames(measures, options.selection);
  if (result.selection.selected.size() < 2) {
    throw Error("frame selection kept " +
                std::to_string(result.selection.selected.size()) + " of " +
                std::to_string(result.selection.candidates) +
                " candidate frames (" + std::to_string(result.selection.black) +
                " black, " + std::to_string(result.selection.blurred) +
                " blurred, " + std::to_string(result.selection.static_frames) +
                " static); at least 2 are needed");
  }
  std::vector<Image> images;
  for (int i : result.selection.selected) {
    result.selected_frames.push_back(candidates[i].index);
    result.frame_times[candidates[i].index] = candidates[i].timestamp;
    images.push_back(candidates[i].image);
    if (options.keep_images)
      result.images[candidates[i].index] = candidates[i].image;
  }
  candidates.clear();
  spdlog::info(
      "build: selected {} of {} candidate frames ({} black, {} blurred, {} "
      "static)",
      result.selected_frames.size(), result.selection.candidates,
      result.selection.black, result.selection.blurred,
      result.selection.static_frames);
  stage_done("select", t);

  // SIFT, one frame per task.
  t = Clock::now();
  std::vector<FrameFeatures> features(images.size());
  {
    ProgressMeter meter("features", static_cast<long>(images.size()), progress);
    std::atomic<long> done{0};
    const auto extract = [&](std::size_t i) {
      features[i] = ExtractSift(images[i], options.sift, nullptr);
      meter.Update(++done);
    };
    if (pool != nullptr) {
      pool->ParallelFor(0, images.size(), extract);
    } else {
      for (std::size_t i = 0; i < images.size(); ++i) extract(i);
    }
  }
  images.clear();
  stage_done("features", t);

  t = Clock::now();
  // Still photos have no video order for a temporal window to follow.
  MatchingOptions matching_options = options.matching;
  if (manifest.survey.kind == "intermittent" && !matching_options.unordered) {
    spdlog::info("build: {} is a set of stills: matching all pairs",
                 manifest.survey.video.string());
    matching_options.unordered = true;
  }
  const MatchingResult matching =
      MatchFrames(result.selected_frames, features, camera, matching_options,
                  pool, progress);
  result.matched_pairs = static_cast<int>(matching.pairs.size());
  result.verified_pairs = matching.pairs_verified;
  stage_done("matching", t);
  if (matching.pairs_verified == 0) {
    throw Error("no frame pair passed geometric verification (" +
                std::to_string(matching.pairs.size()) + " pairs tried)");
  }

  t = Clock::now();
  const ScratchDir scratch(options.work_dir, options.keep_work_dir);
  const std::filesystem::path database = scratch.path() / "database.db";
  std::filesystem::remove(database);
  WriteColmapDatabase(database, camera, result.selected_frames, features,
                      matching.pairs);
  MapperResult mapped = MapWithRetries(options, database, scratch.path(),
                                       matching.pairs, pool, progress, &result);
  stage_done("mapper", t);
  Reconstruction reconstruction = std::move(mapped.reconstruction);
  result.registered_frames = static_cast<int>(reconstruction.images.size());
  result.reconstruction_stats = ComputeStats(reconstruction);

  // Priors: BA in the priors' frame (fitted first by Sim3 of the centres).
  if (!priors.empty()) {
    t = Clock::now();
    Sim3Options sim3 = options.alignment.sim3;
    const AlignmentResult fit =
        AlignCentres(CameraCentres(reconstruction, result.frame_times), priors,
                     sim3, options.alignment.max_time_gap_s, "priors");
    if (!fit.ok) throw Error("--priors: " + fit.message);
    std::vector<PositionPrior> position_priors;
    std::vector<StampedPose> sorted = priors;
    std::sort(
        sorted.begin(), sorted.end(),
        [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
    for (const auto& [frame, time] : result.frame_times) {
      const auto p = PositionAt(sorted, time, options.alignment.max_time_gap_s);
      if (p) position_priors.push_back(PositionPrior{frame, *p});
    }
    result.prior_bundle = BundleAdjustWithPriors(
        reconstruction, position_priors, fit.world_from_model,
        options.prior_bundle, pool);
    reconstruction = std::move(result.prior_bundle.reconstruction);
    result.prior_bundle.reconstruction = {};
    result.priors_used = true;
    stage_done("priors", t);
  }

  t = Clock::now();
  switch (align.method) {
    case AlignSpec::Method::kNone:
      result.alignment.ok = true;
      result.alignment.method = "none";
      break;
    case AlignSpec::Method::kSurveyGt:
      result.alignment =
          AlignCentres(CameraCentres(reconstruction, result.frame_times),
                       survey_gt, options.alignment.sim3,
                       options.alignment.max_time_gap_s, "survey-gt");
      break;
    case AlignSpec::Method::kControl:
      result.alignment = AlignControlPoints(control, *manifest.geo_origin,
                                            options.alignment.sim3);
      break;
    case AlignSpec::Method::kGps: {
      Sim3Options sim3 = options.alignment.sim3;
      sim3.robust = true;
      sim3.huber_m = options.alignment.gps_huber_m;
      result.alignment =
          AlignCentres(CameraCentres(reconstruction, result.frame_times),
                       GpsTrajectory(gpx, *manifest.geo_origin), sim3,
                       options.alignment.max_time_gap_s, "gps");
      break;
    }
  }
  if (!result.alignment.ok) throw Error(result.alignment.message);
  stage_done("align", t);

  t = Clock::now();
  std::map<int, FrameFeatures> by_frame;
  for (std::size_t i = 0; i < features.size(); ++i) {
    by_frame[result.selected_frames[i]] = std::move(features[i]);
  }
  features.clear();
  result.compression =
      CompressReconstruction(reconstruction, by_frame, options.compression);
  stage_done("compress", t);

  Model& model = result.model;
  model.camera =
      reconstruction.camera.width > 0 ? reconstruction.camera : camera;
  model.points = std::move(result.compression.points);
  model.observations = std::move(result.compression.observations);
  model.descriptors = std::move(result.compression.descriptors);
  model.descriptor_point = std::move(result.compression.descriptor_point);
  model.world_from_model = result.alignment.world_from_model;
  model.geo_origin = manifest.geo_origin;
  model.locations = std::move(locations);
  for (const auto& [frame, image] : reconstruction.images) {
    model.frames.push_back(
        ModelFrame{frame, result.frame_times.at(frame), image.cam_from_world});
  }
  model.provenance.tool_version = "vl-build " VL_VERSION;
  model.provenance.dataset = manifest.file.string();
  model.provenance.created_utc = NowUtc();
  nlohmann::json settings = SettingsJson(options);
  const BuildResult::MapperAttempt& kept = *result.KeptMapperAttempt();
  settings["mapper_init_max_forward_motion"] = kept.setting.max_forward_motion;
  settings["mapper_init_min_tri_angle_deg"] = kept.setting.min_tri_angle_deg;
  settings["mapper_runs"] = result.mapper_attempts.size();
  model.provenance.settings_json = settings.dump();
  result.total_s = Seconds(start);
  return result;
}

std::string BuildReportJson(const BuildResult& r, const BuildOptions& options,
                            long model_bytes) {
  nlohmann::json j;
  j["dataset"] = options.dataset.string();
  j["name"] = r.manifest_name;
  j["frames_read"] = r.frames_read;
  j["candidate_frames"] = r.selection.candidates;
  j["skipped_frames"] = {{"black", r.selection.black},
                         {"blurred", r.selection.blurred},
                         {"static", r.selection.static_frames}};
  j["selected_frames"] = static_cast<int>(r.selected_frames.size());
  j["registered_frames"] = r.registered_frames;
  j["registered_ratio"] =
      r.selected_frames.empty()
          ? 0.0
          : static_cast<double>(r.registered_frames) / r.selected_frames.size();
  j["matched_pairs"] = r.matched_pairs;
  j["verified_pairs"] = r.verified_pairs;
  j["reconstructed_points"] = r.reconstruction_stats.points;
  j["mean_track_length"] = r.reconstruction_stats.mean_track_length;
  j["reprojection_error_px"] =
      r.reconstruction_stats.mean_reprojection_error_px;
  j["points"] = static_cast<long>(r.model.points.size());
  j["descriptors"] = static_cast<long>(r.model.descriptors.rows());
  j["model_bytes"] = model_bytes;
  j["alignment"] = {{"method", r.alignment.method},
                    {"rms_m", r.alignment.rms_m},
                    {"median_m", Percentile(r.alignment.residuals_m, 0.5)},
                    {"points_used", r.alignment.points_used},
                    {"scale", r.alignment.world_from_model.scale}};
  j["priors"] = {{"used", r.priors_used},
                 {"file", options.priors.string()},
                 {"sigma_m", options.prior_bundle.prior_sigma_m}};
  if (r.priors_used) {
    j["priors"]["priors_matched"] = r.prior_bundle.priors_used;
    j["priors"]["rms_before_m"] = r.prior_bundle.prior_rms_before_m;
    j["priors"]["rms_after_m"] = r.prior_bundle.prior_rms_after_m;
  }
  const StorageTable& table = r.compression.table;
  j["storage"] = {
      {"min_frames", table.min_frames},
      {"descriptors_mode", DescriptorModeName(options.compression.descriptors)},
      {"rows",
       {RowJson(table.all_all), RowJson(table.min_all),
        RowJson(table.min_mean)}},
      {"compression_ratio", table.CompressionRatio()}};
  auto consistency_json = [](const TwoViewConsistency& c) {
    return nlohmann::json{{"pairs", c.pairs},
                          {"disagreeing_pairs", c.disagreeing_pairs},
                          {"rotation_median_deg", c.rotation_median_deg},
                          {"rotation_p90_deg", c.rotation_p90_deg},
                          {"direction_median_deg", c.direction_median_deg},
                          {"direction_p90_deg", c.direction_p90_deg},
                          {"consistent", c.consistent}};
  };
  const BuildResult::MapperAttempt* kept = r.KeptMapperAttempt();
  j["two_view_consistency"] =
      consistency_json(kept ? kept->consistency : TwoViewConsistency{});
  nlohmann::json attempts = nlohmann::json::array();
  for (const BuildResult::MapperAttempt& a : r.mapper_attempts) {
    attempts.push_back(
        {{"init_max_forward_motion", a.setting.max_forward_motion},
         {"init_min_tri_angle_deg", a.setting.min_tri_angle_deg},
         {"registered_frames", a.registered_frames},
         {"sub_models", a.sub_models},
         {"two_view_consistency", consistency_json(a.consistency)},
         {"seconds", a.seconds},
         {"kept", a.kept}});
  }
  j["mapper_attempts"] = attempts;
  j["observations_histogram"] = r.compression.observation_histogram;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, seconds] : r.stages_s) stages[name] = seconds;
  j["stages_s"] = stages;
  j["total_s"] = r.total_s;
  j["settings"] = SettingsJson(options);
  return j.dump(2) + "\n";
}

}  // namespace vl
