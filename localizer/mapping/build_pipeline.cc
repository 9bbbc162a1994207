#include "localizer/mapping/build_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/tum.h"
#include "localizer/mapping/build_stages.h"

namespace vl {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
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

// The window's limits; an unused one is null.
nlohmann::json WindowJson(const WindowSchedule& s,
                          const std::string& travel_source = "") {
  auto limit = [](double window, double full) {
    return window > 0.0 ? nlohmann::json{{"window", window}, {"full_gap", full}}
                        : nlohmann::json(nullptr);
  };
  return {{"frames", limit(s.window, s.full_gap_frames)},
          {"seconds", limit(s.window_s, s.full_gap_s)},
          {"metres", limit(s.window_m, s.full_gap_m)},
          {"start_budget", s.start_budget},
          {"min_budget", s.min_budget},
          {"min_full_neighbours", s.min_full_neighbours},
          {"min_neighbours", s.min_neighbours},
          {"travel_source", travel_source}};
}

nlohmann::json SettingsJson(const BuildOptions& o) {
  return {{"dataset", o.dataset.string()},
          {"align", o.align},
          {"orient", o.orient},
          {"priors", o.priors.string()},
          {"refine_intrinsics", o.mapper.refine_intrinsics},
          {"frame_step", o.selection.frame_step},
          {"black_mean", o.selection.black_mean},
          {"blur_ratio", o.selection.blur_ratio},
          {"static_diff", o.selection.static_diff},
          {"sift_max_features", o.sift.max_features},
          {"sift_tile_size_px", o.sift.tile_size_px},
          {"window", WindowJson(o.matching.schedule)},
          {"ratio", o.matching.descriptor.ratio},
          {"seed", o.mapper.seed},
          {"min_frames", o.compression.min_frames},
          {"descriptors", DescriptorModeName(o.compression.descriptors)}};
}

nlohmann::json RowJson(const StorageRow& row) {
  return {{"name", row.name},
          {"points", row.points},
          {"descriptors", row.descriptors},
          {"bytes", row.bytes}};
}

// The selection's figures (and, with keep_images, its images) in the result.
void RecordSelection(const SurveySelection& selection, bool keep_images,
                     BuildResult* result) {
  result->frames_read = selection.frames_read;
  result->selection = selection.selection;
  result->selected_frames = selection.selected_frames;
  result->frame_times = selection.frame_times;
  if (!keep_images) return;
  for (std::size_t i = 0; i < selection.images.size(); ++i) {
    result->images[selection.selected_frames[i]] = selection.images[i];
  }
}

}  // namespace

BuildOptions BuildOptions::ForColmapComparison() {
  BuildOptions options;
  options.selection.frame_step = 2;
  options.matching.schedule.window = 20;
  options.matching.schedule.UseOnly(true, false, false);
  options.matching.schedule.FitToWindow();
  options.compression.min_frames = 10;
  options.compression.descriptors = DescriptorMode::kMean;
  return options;
}

void BuildOptions::Check() const {
  CheckOption(!dataset.empty(), "build: a dataset manifest is required");
  const AlignSpec spec = AlignSpec::Parse(align);
  if (OrientSpec::Parse(orient).gps &&
      spec.method != AlignSpec::Method::kDistance) {
    throw UsageError("--orient is for --align distance:A,B,METRES");
  }
  selection.Check();
  sift.Check();
  matching.Check();
  travel.Check();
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
  checks.Check();
  repair.Check();
  CheckOption(prior_sigma_m >= 0.0,
              "build: prior_sigma_m must be >= 0 (0: by source)");
  prior_sources.Check();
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
  for (const RepairAttempt& r : repairs) {
    if (r.kept) return &r.mapper;
  }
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
  for (const BuildResult::RepairAttempt& r : result.repairs) {
    text += "  repair (" + r.action + "): " + r.detail + "; " + r.outcome;
    if (r.mapped) {
      char figures[160];
      std::snprintf(figures, sizeof(figures),
                    "; %d frames, alignment rms %.3g m",
                    r.mapper.registered_frames, r.alignment_rms_m);
      text += figures;
    }
    text += r.kept ? " [kept]\n" : "\n";
  }
  return text;
}

std::vector<NamedLocation> ReadLocations(const std::filesystem::path& path) {
  const CsvTable table = ReadCsv(path);
  table.RequireColumns({"id", "name", "x", "y", "z"});
  const int id = table.Column("id"), name = table.Column("name"),
            x = table.Column("x"), y = table.Column("y"), z = table.Column("z");
  std::vector<NamedLocation> locations;
  for (const CsvRow& row : table.rows()) {
    NamedLocation l;
    const double id_value = table.Number(row, id);
    l.id = static_cast<int>(id_value);
    if (l.id != id_value) {
      throw FileError(path.string(), "line " + std::to_string(row.line) +
                                         ": id is not an integer");
    }
    l.name = table.Text(row, name);
    l.position = {table.Number(row, x), table.Number(row, y),
                  table.Number(row, z)};
    locations.push_back(l);
  }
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

std::string BuildSettingsJson(const BuildOptions& options) {
  return SettingsJson(options).dump();
}

namespace {

// The survey's frames matched within the window as it can be used on them
// (result->schedule, ->travel_source).
MatchingResult MatchInWindow(const BuildOptions& options,
                             const BuildInputs& inputs,
                             const std::vector<SurveyPlace>& places,
                             const std::vector<FrameFeatures>& features,
                             ThreadPool* pool, const ProgressCallback& progress,
                             BuildResult* result) {
  MatchingOptions matching_options = options.matching;
  matching_options.schedule =
      ScheduleForPlaces(options.matching.schedule, places);
  result->schedule = matching_options.schedule;
  result->travel_source = inputs.travel.source;
  return MatchSurveyFrames(inputs.manifest, places, features, inputs.camera,
                           matching_options, pool, progress);
}

// The model's checks into result->judgement, logged when one fails.
void JudgeBuiltModel(const BuildOptions& options,
                     const ModelCheck& segment_scale, BuildResult* result) {
  ModelContents contents;
  contents.points = static_cast<long>(result->model.points.size());
  contents.descriptors = static_cast<long>(result->model.descriptors.rows());
  contents.registered_frames = result->registered_frames;
  contents.selected_frames = static_cast<int>(result->selected_frames.size());
  result->judgement =
      JudgeModel(result->KeptMapperAttempt()->consistency, options.consistency,
                 result->alignment, segment_scale, contents, options.checks);
  if (!result->judgement.passed()) {
    spdlog::warn("build: the model fails its checks: {}",
                 result->judgement.Failures());
  }
}

// The survey as matched and written for COLMAP, for a repair to map again
// without some of its pairs.
struct MatchedSurvey {
  const BuildInputs* inputs = nullptr;
  const std::vector<SurveyPlace>* places = nullptr;
  const std::vector<FrameFeatures>* features = nullptr;
  const std::vector<PairResult>* pairs = nullptr;
  const std::vector<int>* selected_frames = nullptr;
  const std::map<int, double>* frame_times = nullptr;
  std::filesystem::path database;
  std::filesystem::path scratch;
  bool ordered = true;  // False: an unordered image set, no window.
};

// Round `round` of a repair: `plan` applied to `pairs` (its kept pairs
// written to the database), the survey mapped with `setting` and placed in
// the world. The repaired placement, if the mapper gave a model that could
// be placed, goes to *repaired.
BuildResult::RepairAttempt TryRepair(const BuildOptions& options,
                                     const MatchedSurvey& survey,
                                     const InitialPairSetting& setting,
                                     const RepairPlan& plan,
                                     const std::vector<PairResult>& pairs,
                                     int round, ThreadPool* pool,
                                     std::optional<PlacedModel>* repaired) {
  BuildResult::RepairAttempt attempt;
  attempt.action = plan.ActionName();
  attempt.detail = plan.detail;
  attempt.disagreeing_pairs = plan.disagreeing_pairs;
  attempt.dropped_pairs = plan.dropped_pairs;
  attempt.pairs_left = static_cast<int>(pairs.size());
  attempt.window_narrowed = plan.action == RepairPlan::Action::kNarrowWindow;
  attempt.window = plan.window;
  WriteSurveyDatabase(survey.database,
                      MapperStartCamera(survey.inputs->camera,
                                        options.mapper.refine_intrinsics),
                      *survey.selected_frames, *survey.features, pairs);
  MapperRun run = RunMapperAttempt(
      options, setting, survey.database,
      survey.scratch / ("mapper-repair" + std::to_string(round)),
      *survey.selected_frames, pairs, pool);
  attempt.mapper = run.attempt;
  if (!run.failure.empty()) {
    attempt.outcome = "discarded: " + run.failure;
    return attempt;
  }
  // A repaired model that cannot be placed is discarded like one that
  // fails its checks; the model it was to replace stands.
  try {
    *repaired = PlaceModel(std::move(run.mapped.reconstruction), *survey.inputs,
                           *survey.frame_times, options, pool);
  } catch (const Error& e) {
    attempt.outcome = std::string("discarded: ") + e.what();
    return attempt;
  }
  attempt.mapped = true;
  const AlignmentResult& alignment = (*repaired)->alignment;
  attempt.alignment_rms_m = alignment.rms_m;
  attempt.alignment_median_m = Percentile(alignment.residuals_m, 0.5);
  attempt.judgement =
      JudgeMappedModel(attempt.mapper.consistency, options.consistency,
                       alignment, (*repaired)->segment_scale, options.checks);
  attempt.kept = attempt.judgement.passed();
  attempt.outcome = attempt.kept ? "kept: the repaired model passes its checks"
                                 : "discarded: " + attempt.judgement.Failures();
  return attempt;
}

// Repairs of a model failing its checks before compression, up to
// options.repair.max_rounds, each from the last repaired model; the first
// that passes replaces *placed (and becomes the kept mapper run). Each is
// recorded in result->repairs.
void RepairModel(const BuildOptions& options, const MatchedSurvey& survey,
                 ThreadPool* pool, const ProgressCallback& progress,
                 PlacedModel* placed, BuildResult* result) {
  const InitialPairSetting setting = result->KeptMapperAttempt()->setting;
  TwoViewConsistency consistency = result->KeptMapperAttempt()->consistency;
  AlignmentResult alignment = placed->alignment;
  ModelCheck segment_scale = placed->segment_scale;
  std::vector<PairResult> pairs = *survey.pairs;
  WindowSchedule schedule = result->schedule;
  for (int round = 1; round <= options.repair.max_rounds; ++round) {
    const ModelJudgement judgement =
        JudgeMappedModel(consistency, options.consistency, alignment,
                         segment_scale, options.checks);
    if (judgement.passed()) return;
    const RepairPlan plan =
        PlanRepair(pairs, consistency.disagreeing, *survey.places, schedule,
                   survey.ordered);
    if (plan.action == RepairPlan::Action::kNone) {
      BuildResult::RepairAttempt none;
      none.action = plan.ActionName();
      none.trigger = judgement.Failures();
      none.detail = plan.detail;
      none.outcome = "not repaired: " + plan.detail;
      result->repairs.push_back(none);
      return;
    }
    spdlog::warn("build: the model fails its checks ({}); repairing it: {}",
                 judgement.Failures(), plan.detail);
    if (progress) progress(Progress{"COLMAP mapper, repair", 0, 0, 0.0, 0.0});
    pairs = KeptPairs(pairs, plan);
    if (plan.action == RepairPlan::Action::kNarrowWindow)
      schedule = plan.window;
    std::optional<PlacedModel> repaired;
    BuildResult::RepairAttempt attempt = TryRepair(
        options, survey, setting, plan, pairs, round, pool, &repaired);
    attempt.trigger = judgement.Failures();
    spdlog::info("build: repair {}: {}", round, attempt.outcome);
    result->repairs.push_back(attempt);
    if (attempt.kept) {
      for (BuildResult::MapperAttempt& a : result->mapper_attempts) {
        a.kept = false;
      }
      result->repairs.back().mapper.kept = true;
      *placed = std::move(*repaired);
      return;
    }
    if (!attempt.mapped) return;
    consistency = attempt.mapper.consistency;
    alignment = repaired->alignment;
    segment_scale = repaired->segment_scale;
  }
}

}  // namespace

namespace {

// Records each stage's wall seconds in result->stages_s, in order.
class StageClock {
 public:
  explicit StageClock(BuildResult* result) : result_(result) {}
  // The stage since the last Done (or Restart) ends now.
  void Done(const std::string& name) {
    Add(name, Seconds(since_));
    since_ = Clock::now();
  }
  void Add(const std::string& name, double seconds) {
    result_->stages_s.emplace_back(name, seconds);
    spdlog::info("build: {} took {:.1f} s", name, seconds);
  }
  void Restart() { since_ = Clock::now(); }

 private:
  BuildResult* result_;
  Clock::time_point since_ = Clock::now();
};

// Database, mapping (with its retries), priors, alignment and repairs: the
// kept model, placed in the world (result: the mapper runs, repairs and the
// figures of the kept model).
PlacedModel MapAndPlace(const BuildOptions& options, const BuildInputs& inputs,
                        const std::vector<SurveyPlace>& places,
                        const std::vector<FrameFeatures>& features,
                        const MatchingResult& matching, ThreadPool* pool,
                        const ProgressCallback& progress, StageClock* clock,
                        BuildResult* result) {
  // Database and mapping are timed as one stage, "mapper".
  const ScratchDir scratch(options.work_dir, options.keep_work_dir);
  const MatchedSurvey survey{&inputs,
                             &places,
                             &features,
                             &matching.pairs,
                             &result->selected_frames,
                             &result->frame_times,
                             scratch.path() / "database.db",
                             scratch.path(),
                             !options.matching.unordered &&
                                 inputs.manifest.survey.kind != "intermittent"};
  result->initial_camera =
      MapperStartCamera(inputs.camera, options.mapper.refine_intrinsics);
  WriteSurveyDatabase(survey.database, result->initial_camera,
                      result->selected_frames, features, matching.pairs);
  MappingResult mapping =
      MapWithRetries(options, survey.database, scratch.path(),
                     result->selected_frames, matching.pairs, pool, progress);
  result->mapper_attempts = std::move(mapping.attempts);
  clock->Done("mapper");

  PlacedModel placed = PlaceModel(std::move(mapping.reconstruction), inputs,
                                  result->frame_times, options, pool);
  if (placed.priors_used) clock->Add("priors", placed.priors_s);
  clock->Add("align", placed.align_s);
  clock->Restart();
  RepairModel(options, survey, pool, progress, &placed, result);
  if (!result->repairs.empty()) clock->Done("repair");
  result->registered_frames =
      static_cast<int>(placed.reconstruction.images.size());
  result->reconstruction_stats = placed.mapped_stats;
  result->priors_used = placed.priors_used;
  if (!inputs.priors.empty()) {
    result->prior_source = inputs.priors.source;
    result->prior_fallback_sigma_m = PriorFallbackSigma(options, inputs.priors);
    result->prior_own_sigmas = inputs.priors.OwnSigmas();
  }
  result->prior_bundle = std::move(placed.prior_bundle);
  result->alignment = placed.alignment;
  return placed;
}

// Every mapper run, the repairs' after the others.
std::vector<BuildResult::MapperAttempt> AllMapperRuns(
    const BuildResult& result) {
  std::vector<BuildResult::MapperAttempt> runs = result.mapper_attempts;
  for (const BuildResult::RepairAttempt& r : result.repairs) {
    if (r.action != "none") runs.push_back(r.mapper);
  }
  return runs;
}

}  // namespace

BuildResult BuildModel(const BuildOptions& options, ThreadPool* pool,
                       const ProgressCallback& progress) {
  options.Check();
  const Clock::time_point start = Clock::now();
  BuildResult result;
  StageClock clock(&result);

  // Inputs are read and checked before any long stage (timed with the
  // selection).
  const BuildInputs inputs = ReadBuildInputs(options);
  result.manifest_name = inputs.manifest.name;
  SurveySelection selection =
      SelectSurveyFrames(inputs.manifest, options.selection, progress);
  RecordSelection(selection, options.keep_images, &result);
  clock.Done("select");

  std::vector<FrameFeatures> features =
      ExtractSurveyFeatures(selection.images, options.sift, pool, progress);
  selection.images.clear();
  clock.Done("features");

  const std::vector<SurveyPlace> places =
      SurveyPlaces(result.selected_frames, result.frame_times, inputs.travel,
                   options.travel);
  const MatchingResult matching =
      MatchInWindow(options, inputs, places, features, pool, progress, &result);
  result.matched_pairs = static_cast<int>(matching.pairs.size());
  result.verified_pairs = matching.pairs_verified;
  clock.Done("matching");

  const PlacedModel placed =
      MapAndPlace(options, inputs, places, features, matching, pool, progress,
                  &clock, &result);
  result.compression =
      CompressSurvey(placed.reconstruction, result.selected_frames,
                     std::move(features), options.compression);
  clock.Done("compress");

  result.model = AssembleModel(
      placed.reconstruction, inputs, result.frame_times, result.alignment,
      &result.compression, options.mapper.refine_intrinsics);
  result.model.provenance =
      BuildProvenance(options, inputs.manifest, AllMapperRuns(result));
  JudgeBuiltModel(options, placed.segment_scale, &result);
  result.total_s = Seconds(start);
  return result;
}

std::string BuildRefusal(const BuildResult& result,
                         const BuildOptions& options) {
  const ModelJudgement& judgement = result.judgement;
  if (judgement.passed()) return "";
  if (!judgement.forceable()) {
    return "the model fails its checks, so it is not written (not even with "
           "--force): " +
           judgement.Failures();
  }
  if (options.force) return "";
  std::string repaired;
  if (!result.repairs.empty()) {
    const BuildResult::RepairAttempt& last = result.repairs.back();
    repaired = last.action == "none"
                   ? " (no repair: " + last.detail + ")"
                   : " (repair " + last.action + ": " + last.outcome + ")";
  }
  return "the model fails its checks, so it is not written: " +
         judgement.Failures() + repaired + " (--force writes it anyway)";
}

namespace {

nlohmann::json CheckListJson(const ModelJudgement& judgement) {
  nlohmann::json checks = nlohmann::json::array();
  for (const ModelCheck& c : judgement.checks) {
    checks.push_back({{"name", c.name},
                      {"passed", c.passed},
                      {"value", c.value},
                      {"limit", c.limit},
                      {"detail", c.detail}});
  }
  return checks;
}

// The report's "checks": each check, whether all passed, whether a repair
// was kept, whether the model was written.
nlohmann::json ChecksJson(const BuildResult& r, bool force, bool written) {
  const ModelJudgement& judgement = r.judgement;
  const bool repaired =
      std::any_of(r.repairs.begin(), r.repairs.end(),
                  [](const BuildResult::RepairAttempt& a) { return a.kept; });
  return {{"passed", judgement.passed()},
          {"repaired", repaired},
          {"forced", force && written && !judgement.passed()},
          {"model_written", written},
          {"checks", CheckListJson(judgement)}};
}

nlohmann::json ConsistencyJson(const TwoViewConsistency& c) {
  return {{"pairs", c.pairs},
          {"disagreeing_pairs", c.disagreeing_pairs},
          {"rotation_median_deg", c.rotation_median_deg},
          {"rotation_p90_deg", c.rotation_p90_deg},
          {"direction_median_deg", c.direction_median_deg},
          {"direction_p90_deg", c.direction_p90_deg},
          {"consistent", c.consistent}};
}

nlohmann::json MapperAttemptJson(const BuildResult::MapperAttempt& a) {
  return {{"init_max_forward_motion", a.setting.max_forward_motion},
          {"init_min_tri_angle_deg", a.setting.min_tri_angle_deg},
          {"registered_frames", a.registered_frames},
          {"sub_models", a.sub_models},
          {"two_view_consistency", ConsistencyJson(a.consistency)},
          {"seconds", a.seconds},
          {"kept", a.kept}};
}

// The report's "repairs": each repair tried, what it dropped, its mapper
// run, alignment and checks, and whether it was kept.
nlohmann::json RepairsJson(const BuildResult& r) {
  nlohmann::json repairs = nlohmann::json::array();
  for (const BuildResult::RepairAttempt& a : r.repairs) {
    nlohmann::json j = {{"action", a.action},
                        {"trigger", a.trigger},
                        {"detail", a.detail},
                        {"disagreeing_pairs", a.disagreeing_pairs},
                        {"dropped_pairs", a.dropped_pairs},
                        {"pairs_left", a.pairs_left},
                        {"window", a.window_narrowed ? WindowJson(a.window)
                                                     : nlohmann::json(nullptr)},
                        {"mapped", a.mapped},
                        {"kept", a.kept},
                        {"outcome", a.outcome}};
    if (a.action != "none") j["mapper"] = MapperAttemptJson(a.mapper);
    if (a.mapped) {
      j["alignment"] = {{"rms_m", a.alignment_rms_m},
                        {"median_m", a.alignment_median_m}};
      j["checks"] = CheckListJson(a.judgement);
    }
    repairs.push_back(j);
  }
  return repairs;
}

}  // namespace

namespace {

// The report's "intrinsics": the camera the mapper started from and, with
// refine_intrinsics, the one it refined (null otherwise).
nlohmann::json IntrinsicsJson(const BuildResult& r,
                              const BuildOptions& options) {
  const bool refined = options.mapper.refine_intrinsics;
  nlohmann::json j = {
      {"refined_by_mapper", refined},
      {"initial", nlohmann::json::parse(CameraJson(r.initial_camera))},
      {"refined", nullptr}};
  if (refined) {
    j["refined"] = nlohmann::json::parse(CameraJson(r.model.camera));
    j["focal_change"] = r.initial_camera.fx > 0.0
                            ? r.model.camera.fx / r.initial_camera.fx - 1.0
                            : 0.0;
  }
  return j;
}

}  // namespace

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
  j["matching_window"] = WindowJson(r.schedule, r.travel_source);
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
  if (!r.alignment.gps_offset_from.empty()) {
    j["alignment"]["gps_offset_s"] = r.alignment.gps_offset_s;
    j["alignment"]["gps_offset_from"] = r.alignment.gps_offset_from;
    j["alignment"]["levelled_deg"] = r.alignment.levelled_deg;
    if (r.alignment.gps_offset_from == "estimated") {
      j["alignment"]["gps_offset_sigma_s"] = r.alignment.gps_offset_sigma_s;
      j["alignment"]["gps_fix_correlation"] = r.alignment.gps_fix_correlation;
    }
  }
  if (r.alignment.method == "distance") {
    j["alignment"]["model_distance"] = r.alignment.model_distance;
    j["alignment"]["taped_distance_m"] = r.alignment.taped_distance_m;
    j["alignment"]["orientation"] = r.alignment.orientation;
  }
  j["intrinsics"] = IntrinsicsJson(r, options);
  j["priors"] = {{"used", r.priors_used},
                 {"file", options.priors.string()},
                 {"source", r.prior_source},
                 {"sigma_m", r.prior_fallback_sigma_m},
                 {"own_sigmas", r.prior_own_sigmas}};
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
  const BuildResult::MapperAttempt* kept = r.KeptMapperAttempt();
  j["two_view_consistency"] =
      ConsistencyJson(kept ? kept->consistency : TwoViewConsistency{});
  nlohmann::json attempts = nlohmann::json::array();
  for (const BuildResult::MapperAttempt& a : r.mapper_attempts) {
    attempts.push_back(MapperAttemptJson(a));
  }
  j["mapper_attempts"] = attempts;
  j["observations_histogram"] = r.compression.observation_histogram;
  j["repairs"] = RepairsJson(r);
  j["checks"] = ChecksJson(r, options.force, model_bytes > 0);
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, seconds] : r.stages_s) stages[name] = seconds;
  j["stages_s"] = stages;
  j["total_s"] = r.total_s;
  j["settings"] = SettingsJson(options);
  return j.dump(2) + "\n";
}

}  // namespace vl
