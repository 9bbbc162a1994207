#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "localizer/base/progress.h"
#include "localizer/base/thread_pool.h"
#include "localizer/features/sift.h"
#include "localizer/mapping/alignment.h"
#include "localizer/mapping/frame_selection.h"
#include "localizer/mapping/model_checks.h"
#include "localizer/mapping/model_repair.h"
#include "localizer/mapping/priors.h"
#include "localizer/mapping/travel.h"
#include "localizer/matching/matching.h"
#include "localizer/model/compression.h"
#include "localizer/model/model.h"
#include "localizer/sfm/colmap_model.h"
#include "localizer/sfm/prior_bundle_adjustment.h"
#include "localizer/sfm/reconstruction.h"
#include "localizer/sfm/two_view_consistency.h"

namespace vl {

// COLMAP's initial-pair settings (as MapperOptions::init_*), for retries.
struct InitialPairSetting {
  double max_forward_motion =
      0.95;                         // Normalised |t_z| of the baseline, (0, 1].
  double min_tri_angle_deg = 16.0;  // Degrees, in (0, 90).
};

// BuildOptions::priors naming the survey's own ground truth.
inline const char kSurveyGtPriors[] = "survey-gt";

// Everything vl-build does, as options. The tool maps its flags onto this.
struct BuildOptions {
  std::filesystem::path dataset;  // dataset.yaml.
  // survey-gt | none | control:FILE | gps:FILE | distance:A,B,METRES.
  std::string align = "survey-gt";
  // distance: alignment's orientation (OrientSpec::Parse): none | gps:FILE.
  std::string orient;
  // gps: alignment's clock offset (GpsOffsetSpec::Parse): empty (the survey
  // video's creation time, else its first fix), "auto" or seconds.
  std::string gps_offset;
  // Positions for prior BA, a TUM file (with an optional sigma column), a
  // GPX track (localizer/mapping/priors.h) or kSurveyGtPriors (the dataset's
  // survey ground truth, a TUM file); empty: none.
  std::filesystem::path priors;
  // Sigma of the priors without their own, metres; 0: their source's
  // default (prior_sources).
  double prior_sigma_m = 0.0;
  PriorOptions prior_sources;
  std::filesystem::path locations;  // CSV id,name,x,y,z (world); empty: none.
  // Scratch folder for COLMAP (database, mapper output and log); empty: a
  // fresh folder under the system temp dir, removed afterwards.
  std::filesystem::path work_dir;
  bool keep_work_dir = false;  // Keep the scratch folder (debugging).
  // Keep each selected grey frame in BuildResult::images (for benchmarks).
  bool keep_images = false;

  FrameSelectionOptions selection;
  SiftOptions sift;
  MatchingOptions matching;
  TravelOptions travel;  // How the window's metres of travel are measured.
  MapperOptions mapper;
  // Which initial pair makes a sound model of a forward walk differs from
  // survey to survey (localizer/tools/builder/README.md). So a model that
  // fails the two-view consistency check, or registers fewer than
  // min_registered_fraction of the selected frames, is mapped again with each
  // of these settings in turn; the first that passes is kept, else the most
  // consistent one (then the one with most frames), with a warning. No retries
  // when `mapper` forces an initial pair.
  std::vector<InitialPairSetting> mapper_retries = {{0.95, 8.0}, {1.0, 2.0}};
  double min_registered_fraction = 0.9;  // Of the selected frames, [0, 1].
  TwoViewConsistencyOptions consistency;
  PriorBundleOptions prior_bundle;
  AlignmentOptions alignment;
  CompressionOptions compression;
  // The built model is judged (two-view consistency, alignment residuals,
  // what compression left) before it is written; one that fails is not
  // written unless `force`, and an empty one never (BuildRefusal).
  ModelCheckOptions checks;
  // A model failing its checks before compression is repaired first
  // (localizer/mapping/model_repair.h); refused only if the repair fails.
  RepairOptions repair;
  bool force = false;  // Write a model that fails its checks anyway.

  // vl-build-bench's settings, for comparing vl's build with COLMAP's own
  // pipeline: every 2nd frame matched like COLMAP's sequential_matcher (10
  // neighbours each side: a window of 20 video frames), and the >=10 / mean
  // compression row.
  static BuildOptions ForColmapComparison();
  void Check() const;
};

// Per-stage wall seconds, in pipeline order.
using BuildStageSeconds = std::vector<std::pair<std::string, double>>;

struct BuildResult {
  Model model;
  std::string manifest_name;
  FrameSelection selection;
  std::vector<int> selected_frames;   // Frame indices, ascending.
  std::map<int, double> frame_times;  // Selected frame -> seconds.
  std::map<int, Image> images;        // Only with keep_images.
  int frames_read = 0;
  int registered_frames = 0;
  // The camera the mapper started from (MapperStartCamera); the model's
  // camera is the one it ended with.
  Camera initial_camera;
  // The matching window as used (its metres left out without a travel
  // track), and what its metres were measured on ("" if nothing).
  WindowSchedule schedule;
  std::string travel_source;
  int matched_pairs = 0;
  int verified_pairs = 0;
  ReconstructionStats reconstruction_stats;  // As mapped (before compression).
  // Every mapper run, in order; exactly one is `kept`.
  struct MapperAttempt {
    InitialPairSetting setting;
    int registered_frames = 0;
    int sub_models = 0;
    TwoViewConsistency consistency;
    double seconds = 0.0;  // Wall clock.
    bool kept = false;
  };
  std::vector<MapperAttempt> mapper_attempts;
  // Each repair of a model failing its checks (BuildOptions::repair), in
  // order: what was dropped, the survey mapped again without it, and the
  // repaired model's checks; at most one is kept (its mapper run then is
  // the kept one, and no run of mapper_attempts is).
  struct RepairAttempt {
    std::string action;   // RepairPlan::ActionName().
    std::string trigger;  // The failing checks (ModelJudgement::Failures).
    std::string detail;   // RepairPlan::detail.
    int disagreeing_pairs = 0;
    int dropped_pairs = 0;
    int pairs_left = 0;
    bool window_narrowed = false;
    WindowSchedule window;  // The narrowed window, if window_narrowed.
    bool mapped = false;    // The mapper gave a model (and it was aligned).
    MapperAttempt mapper;
    double alignment_rms_m = 0.0;     // Metres.
    double alignment_median_m = 0.0;  // Metres.
    ModelJudgement judgement;         // The repaired model's checks.
    bool kept = false;                // It passed and replaced the model.
    std::string outcome;              // One line: what became of it.
  };
  std::vector<RepairAttempt> repairs;
  // The run whose model was kept (a kept repair's); nullptr before mapping.
  const MapperAttempt* KeptMapperAttempt() const;
  bool priors_used = false;
  std::string prior_source;             // PriorTrack::source.
  double prior_fallback_sigma_m = 0.0;  // For priors without their own, m.
  int prior_own_sigmas = 0;        // Priors in the file with their own (count).
  PriorBundleResult prior_bundle;  // Its reconstruction is cleared.
  AlignmentResult alignment;
  CompressionResult compression;  // Its point/descriptor arrays are moved out.
  ModelJudgement judgement;       // The model's checks.
  BuildStageSeconds stages_s;
  double total_s = 0.0;
};

// Manifest -> frame selection -> SIFT (on the pool) -> matching -> COLMAP
// mapper -> priors BA (optional) -> alignment -> compression -> Model, each
// stage a function of localizer/mapping/build_stages.h. Bad
// input (no readable frames, every frame rejected, COLMAP missing or failing,
// no reconstruction, an alignment that fails) throws vl::Error with a one-line
// reason; bad files throw FileError, bad options ConfigError.
BuildResult BuildModel(const BuildOptions& options, ThreadPool* pool,
                       const ProgressCallback& progress = {});

// The report of docs/outputs.md (selected_frames, registered_frames, points,
// descriptors, model_bytes, alignment {method, rms_m}, stages_s) plus the
// storage table, skipped-frame counts, registered ratio, mean track length,
// reprojection error, observation histogram and priors. JSON text.
std::string BuildReportJson(const BuildResult& result,
                            const BuildOptions& options, long model_bytes);

// Why the built model must not be written ("the model fails its checks, so
// it is not written: alignment_residuals: ... (--force writes it anyway)"),
// or "" when it passed its checks or options.force and every failing check
// is forceable (an empty model never is).
std::string BuildRefusal(const BuildResult& result,
                         const BuildOptions& options);

// The build's settings (dataset, alignment, selection, features, matching
// and compression options) as JSON text: the report's "settings", and the
// model's provenance with the kept mapper run added.
std::string BuildSettingsJson(const BuildOptions& options);

// "F:A[,F:A...]" (init_max_forward_motion:init_min_tri_angle, degrees) as
// the settings to try in order: the first goes into `mapper`, the rest into
// `mapper_retries`. Throws UsageError on anything else.
void SetMapperInitialPairs(const std::string& text, BuildOptions* options);
// The reverse: options' settings in that form ("0.95:16,0.95:8,1:2").
std::string MapperInitialPairsText(const BuildOptions& options);

// One line per mapper run ("  mapper (init_max_forward_motion 0.95,
// init_min_tri_angle 16): 121 frames, 3/3165 pairs disagree (...), 95 s
// [kept]"), for the tools to print.
std::string MapperAttemptsSummary(const BuildResult& result);

// Named locations: CSV with header `id,name,x,y,z` (world metres). Throws
// FileError naming the file and line.
std::vector<NamedLocation> ReadLocations(const std::filesystem::path& path);

// Camera centres of a reconstruction's images, with the frames' times.
std::vector<TimedCentre> CameraCentres(
    const Reconstruction& reconstruction,
    const std::map<int, double>& frame_times);

}  // namespace vl
