#pragma once

// The stages of BuildModel, in order: selection, features, matching,
// database, mapping, priors, alignment, compression, model and provenance.
// Each is a function of its part of BuildOptions and the earlier stages'
// results, so that a stage can be run, tested or checked on its own. A stage
// that cannot go on throws vl::Error with a one-line reason (bad files throw
// FileError, bad options ConfigError). The localizer builds its FLANN index
// from the model's descriptor table when it loads the model, so building has
// no index stage of its own.

#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "localizer/base/image.h"
#include "localizer/base/progress.h"
#include "localizer/base/thread_pool.h"
#include "localizer/dataset/manifest.h"
#include "localizer/features/sift.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/tum.h"
#include "localizer/mapping/alignment.h"
#include "localizer/mapping/build_pipeline.h"
#include "localizer/mapping/frame_selection.h"
#include "localizer/mapping/priors.h"
#include "localizer/mapping/travel.h"
#include "localizer/matching/matching.h"
#include "localizer/model/compression.h"
#include "localizer/model/model.h"
#include "localizer/sfm/prior_bundle_adjustment.h"
#include "localizer/sfm/reconstruction.h"

namespace vl {

// Everything the build reads besides the survey video, read (and checked
// against the alignment method) before any long stage.
struct BuildInputs {
  DatasetManifest manifest;
  Camera camera;                      // The survey camera.
  AlignSpec align;                    // Parsed BuildOptions::align.
  Trajectory survey_gt;               // With survey-gt alignment.
  std::vector<ControlPoint> control;  // With control: alignment.
  OrientSpec orient;                  // Parsed BuildOptions::orient.
  std::vector<LandmarkPass> passes;   // With distance: alignment.
  std::filesystem::path gps_file;     // The GPX of gps: or --orient gps:.
  GpxTrack gpx;                       // Read from gps_file.
  GpsOffsetSpec gps_offset;           // Parsed BuildOptions::gps_offset.
  // gps: the offset to start from (seconds the video started after the
  // track's first fix) and where it came from (AlignmentResult).
  double gps_start_offset_s = 0.0;
  std::string gps_start_offset_from;
  PriorTrack priors;                     // BuildOptions::priors; empty: none.
  std::vector<NamedLocation> locations;  // BuildOptions::locations.
  // What the matching window's metres are measured on: the survey's ground
  // truth, else the priors, else its GPS (the alignment's or the manifest's).
  TravelTrack travel;
};
BuildInputs ReadBuildInputs(const BuildOptions& options);

// Selection: the frames kept for mapping.
struct SurveySelection {
  int frames_read = 0;
  FrameSelection selection;           // Counts and indices into candidates.
  std::vector<int> selected_frames;   // Frame indices, ascending.
  std::map<int, double> frame_times;  // Selected frame -> seconds.
  std::vector<Image> images;          // Grey, one per selected frame.
};
// Every K-th frame of the survey, measured as it streams past; fewer than two
// kept frames is an error.
SurveySelection SelectSurveyFrames(const DatasetManifest& manifest,
                                   const FrameSelectionOptions& options,
                                   const ProgressCallback& progress);

// Features: SIFT on each image, one image per pool task.
std::vector<FrameFeatures> ExtractSurveyFeatures(
    const std::vector<Image>& images, const SiftOptions& options,
    ThreadPool* pool, const ProgressCallback& progress);

// The schedule as it can be used on `places`: its metres limit is left out,
// with a warning, when no frame's travel is known; when that is its only
// limit, that is an error.
WindowSchedule ScheduleForPlaces(const WindowSchedule& schedule,
                                 const std::vector<SurveyPlace>& places);

// Matching: frame pairs matched and verified (all pairs for a survey of
// stills, which has no video order for a window to follow); no verified pair
// is an error.
MatchingResult MatchSurveyFrames(const DatasetManifest& manifest,
                                 const std::vector<SurveyPlace>& places,
                                 const std::vector<FrameFeatures>& features,
                                 const Camera& camera,
                                 const MatchingOptions& options,
                                 ThreadPool* pool,
                                 const ProgressCallback& progress);

// Database: COLMAP's database of the frames, their features and verified
// pairs, written afresh at `path`.
void WriteSurveyDatabase(const std::filesystem::path& path,
                         const Camera& camera,
                         const std::vector<int>& selected_frames,
                         const std::vector<FrameFeatures>& features,
                         const std::vector<PairResult>& pairs);

// One mapper run with `setting` (options.mapper's other settings) in
// `work_dir`, and its model's consistency with the pairs; no model is a
// status (`failure`).
struct MapperRun {
  MapperResult mapped;
  BuildResult::MapperAttempt attempt;
  std::string failure;  // Why there is no model; empty if there is one.
};
MapperRun RunMapperAttempt(const BuildOptions& options,
                           const InitialPairSetting& setting,
                           const std::filesystem::path& database,
                           const std::filesystem::path& work_dir,
                           const std::vector<int>& selected_frames,
                           const std::vector<PairResult>& pairs,
                           ThreadPool* pool);

// The camera the mapper starts from: the survey's, and with
// `refine_intrinsics` a PINHOLE one as OPENCV with zero distortion, so that
// the mapper has distortion terms to refine (COLMAP's RADIAL when fx == fy:
// one focal length, k1 and k2).
Camera MapperStartCamera(const Camera& survey, bool refine_intrinsics);

// Mapping: COLMAP's mapper with options.mapper's initial-pair settings, then
// with each of options.mapper_retries while the model fails the two-view
// check or misses frames (BuildOptions). Every run is recorded; exactly one
// is kept. No run producing a model is an error.
struct MappingResult {
  Reconstruction reconstruction;                     // The kept run's model.
  std::vector<BuildResult::MapperAttempt> attempts;  // Every run, in order.
};
MappingResult MapWithRetries(const BuildOptions& options,
                             const std::filesystem::path& database,
                             const std::filesystem::path& scratch,
                             const std::vector<int>& selected_frames,
                             const std::vector<PairResult>& pairs,
                             ThreadPool* pool,
                             const ProgressCallback& progress);
// The initial-pair settings MapWithRetries tries, in order: options.mapper's,
// then the retries unless options.mapper forces an initial pair.
std::vector<InitialPairSetting> MapperSettingsToTry(
    const BuildOptions& options);
// The run to keep: by (consistent, frames, fewest disagreeing pairs), the
// earlier on ties.
std::size_t BestMapperAttempt(
    const std::vector<BuildResult::MapperAttempt>& attempts);

// Priors: bundle adjustment in the priors' frame (fitted first by a Sim3 of
// the camera centres: robust, and matching fixes 1.5 s away, for a GPX
// track); each prior weighed by its sigma (PriorSigmaAt, else
// fallback_sigma_m). The result holds the adjusted reconstruction. A fit
// that fails is an error.
PriorBundleResult AdjustWithPriors(const Reconstruction& reconstruction,
                                   const PriorTrack& priors,
                                   double fallback_sigma_m,
                                   const std::map<int, double>& frame_times,
                                   const AlignmentOptions& alignment,
                                   const PriorBundleOptions& options,
                                   ThreadPool* pool);
// The sigma of priors without their own: --prior-sigma-m, else the
// source's default (metres).
double PriorFallbackSigma(const BuildOptions& options,
                          const PriorTrack& priors);

// Alignment: the reconstruction into the world by inputs.align; a failed
// alignment is an error.
AlignmentResult AlignToWorld(const BuildInputs& inputs,
                             const Reconstruction& reconstruction,
                             const std::map<int, double>& frame_times,
                             const AlignmentOptions& options);

// Priors and alignment as one step: a mapped model bundle-adjusted to the
// priors (when inputs has any), then aligned to the world; failures throw
// as AdjustWithPriors and AlignToWorld do.
struct PlacedModel {
  Reconstruction reconstruction;     // In the priors' frame when priors_used.
  ReconstructionStats mapped_stats;  // As mapped, before the priors.
  bool priors_used = false;
  PriorBundleResult prior_bundle;  // Its reconstruction is cleared.
  AlignmentResult alignment;
  // The aligned centres' scale along the route against the survey ground
  // truth (survey-gt) or GPS (gps) alignment's reference; unchecked with
  // other alignments.
  ModelCheck segment_scale;
  double priors_s = 0.0;  // Wall seconds of the priors' adjustment.
  double align_s = 0.0;   // Wall seconds of the alignment.
};
// The segment-scale check of an aligned reconstruction (PlacedModel).
ModelCheck CheckPlacedScale(const Reconstruction& reconstruction,
                            const AlignmentResult& alignment,
                            const BuildInputs& inputs,
                            const std::map<int, double>& frame_times,
                            const BuildOptions& options);
PlacedModel PlaceModel(Reconstruction mapped, const BuildInputs& inputs,
                       const std::map<int, double>& frame_times,
                       const BuildOptions& options, ThreadPool* pool);

// Compression: points seen in few frames dropped, descriptors per point
// reduced (features[i] belongs to selected_frames[i]).
CompressionResult CompressSurvey(const Reconstruction& reconstruction,
                                 const std::vector<int>& selected_frames,
                                 std::vector<FrameFeatures> features,
                                 const CompressionOptions& options);

// Model: the compressed points and descriptor table (moved out of
// `compression`), the world alignment, the mapped frames and the named
// locations; the camera is the reconstruction's (the survey's if it has
// none), with the survey camera's source and RMS, or source
// "self-calibration" when the mapper refined it (`refined_intrinsics`).
// Provenance is left to BuildProvenance.
Model AssembleModel(const Reconstruction& reconstruction,
                    const BuildInputs& inputs,
                    const std::map<int, double>& frame_times,
                    const AlignmentResult& alignment,
                    CompressionResult* compression, bool refined_intrinsics);

// Provenance: tool version, dataset, creation time and the settings,
// including the kept mapper run's initial pair.
ModelProvenance BuildProvenance(
    const BuildOptions& options, const DatasetManifest& manifest,
    const std::vector<BuildResult::MapperAttempt>& attempts);

}  // namespace vl
