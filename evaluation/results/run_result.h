#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluation/metrics/metrics.h"
#include "evaluation/metrics/timing.h"
#include "evaluation/metrics/trajectory_evaluation.h"
#include "localizer/base/stats.h"

namespace vl {

// The typed results of a vl-bench sweep: one RunResult per localization run,
// gathered in a ScenarioResult. results.json is their JSON form, read and
// written only by result_json.h.

// vl-build settings shared by every model of a sweep.
struct BuildSettings {
  int frame_step = 10;  // Survey frames between selected frames.
  // vl-build --window, video frames; 0 leaves vl-build's default window
  // (10 s of video and 14 m of travel).
  int window = 300;
  std::string align = "survey-gt";  // vl-build --align value.
  bool force = false;  // vl-build --force: keep a model failing its checks.
  // vl-build --priors: empty (none) or "survey-gt" (the survey's ground
  // truth as priors for the bundle adjustment).
  std::string priors;
  // vl-build --prior-sigma-m, metres; 0 leaves vl-build's default (a TUM
  // track's 0.05 m).
  double prior_sigma_m = 0.0;
  // vl-build --orient: empty (vl-build's default, none) or "gps" (the
  // dataset's survey track orients a distance-scaled model).
  std::string orient;
  // vl-build --gps-offset: empty (the video's creation time, else the first
  // fix), "auto" or seconds.
  std::string gps_offset;
  // vl-build --sift-contrast, the survey's SIFT contrast threshold (OpenCV's,
  // unitless); 0 leaves vl-build's default.
  double sift_contrast = 0.0;
  // vl-build --ratio, Lowe's ratio test of the survey's frame pairs
  // (unitless); 0 leaves vl-build's default (0.7).
  double ratio = 0.0;
  // vl-build --refine-intrinsics (self-calibration: the mapper refines the
  // focal length and distortion) and vl-localize --model-camera; the COLMAP
  // peer's mapper refines them too.
  bool refine_intrinsics = false;
};

// One model-compression setting (vl-build --min-frames, --descriptors).
struct Compression {
  int min_frames = 0;               // Keep points seen in >= this many frames.
  std::string descriptors = "all";  // "all" or "mean".
};

// "mf<min_frames>-<descriptors>": names a compression in run ids, cache
// folders and reports.
std::string CompressionName(const Compression& compression);

// What a run was made with (results.json "settings"). A sweep axis is a field
// here, a list in the scenario's Sweep and a flag of the command it changes.
struct RunSettings {
  Compression compression;
  int cores = 2;                 // CPU cores of the run (affinity, threads).
  std::string mode = "offline";  // "offline" or "realtime".
  std::string gate;              // vl-localize --gate; "" = the tool's default.
  // Emulated device slowdown (real time; 1 offline): vl-localize --slowdown.
  double slowdown = 1.0;
  // vl-localize --publish (real time): "estimate" or "predicted"; "" = the
  // tool's default.
  std::string publish;
  int repeat = 0;  // Which repeat of a real-time setting (0-based; seeds it).
  BuildSettings build;
  bool leave_one_out = false;  // One model per survey image (image sets).
};

// "mf0-all c2 offline", "mf0-all c1 realtime x10": the settings that tell a
// dataset and query's runs apart, for tables and plot legends (repeats
// share a label).
std::string SettingLabel(const RunSettings& settings);
// Whether `a` and `b` are repeats of one setting (equal but for `repeat`).
bool SameSetting(const RunSettings& a, const RunSettings& b);

// A number as thresholds are named in results.json and metric keys: the
// shortest form ("0.25", "1", "5").
std::string FormatThreshold(double value);

// The fraction of ground-truth frames within one position threshold.
struct ThresholdFraction {
  double threshold_m = 0.0;  // Metres.
  double fraction = 0.0;     // Of all ground-truth frames.
};

// The fraction of ground-truth frames within one (metres, degrees) bin.
struct BinFraction {
  AccuracyBin bin;
  double fraction = 0.0;  // Of all ground-truth frames.
};

// How a trajectory moves against the ground truth's motion (results.json
// "rpe" and "jitter"; docs/evaluation.md): the relative pose error of
// consecutive poses and the frame-to-frame jitter of the error.
struct MotionErrors {
  SummaryStats rpe_m;          // Metres, per consecutive pair.
  SummaryStats rpe_deg;        // Degrees, per consecutive pair with rotation.
  double rpe_m_per_m = 0.0;    // Summed error over ground-truth travel.
  double rpe_deg_per_m = 0.0;  // Degrees per metre travelled.
  double rpe_m_per_s = 0.0;    // Metres per second.
  double rpe_deg_per_s = 0.0;  // Degrees per second.
  SummaryStats jitter_m;       // Metres: change of the error per frame.
  SummaryStats jitter_deg;     // Degrees.
};

// Accuracy of one trajectory against ground truth (results.json
// position_error_m, rotation_error_deg, coverage, gt_frames, matched_frames,
// within_m, bins, rpe, jitter).
struct ErrorSummary {
  SummaryStats position_m;    // Metres, over the associated pairs.
  SummaryStats rotation_deg;  // Degrees, over pairs with rotation.
  double coverage = 0.0;      // Matched / ground-truth frames.
  int gt_frames = 0;
  int matched_frames = 0;
  std::vector<ThresholdFraction> within;  // One per position threshold.
  std::vector<BinFraction> bins;          // One per (metres, degrees) bin.
  // Absent in results written before vl-bench measured it.
  std::optional<MotionErrors> motion;

  // The fraction within `threshold_m`, if it was one of the thresholds.
  std::optional<double> Within(double threshold_m) const;
  // The fraction within `bin`, if it was one of the bins.
  std::optional<double> InBin(const AccuracyBin& bin) const;
};

// The summary of an evaluation made with `options` (whose thresholds and
// bins name the fractions).
ErrorSummary SummarizeEvaluation(const TrajectoryEvaluation& evaluation,
                                 const ErrorMetricsOptions& options);

// Files of a run. Relative paths are relative to the results' folder (the
// folder holding results.json); others are absolute. Empty = none.
struct RunFiles {
  std::filesystem::path manifest;        // The dataset's dataset.yaml.
  std::filesystem::path ground_truth;    // TUM ground truth scored against.
  std::filesystem::path trajectory;      // TUM estimate.
  std::filesystem::path errors_csv;      // Per-frame errors, filtered.
  std::filesystem::path raw_errors_csv;  // Per-frame errors, unfiltered.
  std::filesystem::path diagnostics;     // vl-localize --diagnostics.
  std::filesystem::path timing_file;     // vl-localize --timing.
  std::filesystem::path log;             // The localizer's output.
  std::filesystem::path build_report;    // vl-build --report of the model.
};

// The model's build report (results.json "build": vl-build's --report as it
// wrote it), with the figures reports use read out of it.
struct BuildSummary {
  nlohmann::json report;  // BUILD.json, kept whole.
  std::optional<double> points, descriptors, model_bytes;
  std::optional<double> registered_frames, selected_frames;
  std::optional<double> alignment_rms_m;  // Metres.
  // Entry k: points seen in k frames, before filtering (may be empty).
  std::vector<double> observations_histogram;
};

// Live scoring of a real-time run (results.json "live", docs/realtime.md):
// at every ground-truth time, the pose the device had published by then.
struct LiveSummary {
  SummaryStats position_m;    // Metres, over ground-truth times with a pose.
  SummaryStats age_ms;        // Device milliseconds since the pose's frame.
  double availability = 0.0;  // Fraction with a pose younger than 0.5 s.
};

// Reads the figures of a BUILD.json document.
BuildSummary SummarizeBuild(const nlohmann::json& report);

enum class RunStatus { kOk, kFailed };

// One of the peer's repeated runs (scenario peer_repeat), in brief.
struct PeerRepeat {
  int seed = 0;
  RunStatus status = RunStatus::kFailed;
  std::string error;
  double alignment_rms_m = 0.0;
  std::optional<double> median_m, p95_m, coverage;  // Position error, metres.
};

// The peer's localization of a run's query (results.json "peer"): another
// system's tools on the same survey frames, scored the same way.
struct PeerResult {
  std::string peer = "colmap";
  RunStatus status = RunStatus::kFailed;
  std::string error;
  int survey_images = 0;      // Survey images given to the peer.
  int survey_registered = 0;  // Of them in its map.
  double map_s = 0.0;         // Wall seconds of mapping.
  double alignment_rms_m = 0.0;
  int frames = 0;            // Query images.
  int frames_with_pose = 0;  // Of them registered.
  double extract_s = 0.0, match_s = 0.0, register_s = 0.0;  // Wall seconds.
  double time_per_frame_ms = 0.0;  // Query wall clock per query frame.
  // Where the query registration ran (as RunResult's); empty when unknown.
  std::string node;
  std::string cpu_model;
  std::optional<ErrorSummary> errors;
  RunFiles files;  // trajectory, ground_truth, errors_csv.
  // With repeats: every run in brief, by seed, and the seed of this one.
  std::vector<PeerRepeat> repeats;
  int seed = 0;
};

// The peer's repeated runs (by seed) as one: the run whose median position
// error is the median of the runs' (the lower middle of an even count), a
// failed run counting as the worst, with every run's brief in `repeats`
// (left empty for a single run).
PeerResult MedianPeerRun(const std::vector<PeerResult>& runs);

// vl / peer ratios (results.json "peer_ratio"); each needs both figures.
struct PeerRatio {
  std::optional<double> median;          // Of the median position error.
  std::optional<double> time_per_frame;  // Of the time per query frame.
  std::optional<double> coverage;
};

// Another system's trajectory of a run's query, made elsewhere (a scenario's
// `methods:` entry with `file:`), scored the same way (results.json
// "methods").
struct MethodResult {
  std::string name;
  RunStatus status = RunStatus::kFailed;
  std::string error;  // Why it was not scored (no file, no pairs, ...).
  std::optional<ErrorSummary> errors;
  RunFiles files;  // trajectory, ground_truth, errors_csv.
  // vl / method, when both have the figure.
  std::optional<double> median_ratio;    // Of the median position error.
  std::optional<double> coverage_ratio;  // Of the coverage.
};

enum class FoldStatus { kOk, kNoPose, kFailed };

// One image of a leave-one-out run (results.json "folds").
struct FoldResult {
  std::string image;          // The left-out image's file name.
  double t = 0.0;             // Its survey time, seconds.
  std::filesystem::path dir;  // The fold's run folder.
  std::string model_hash;     // The fold model's cache key.
  // kNoPose: the localizer gave the image no pose (a miss, not a failure).
  FoldStatus status = FoldStatus::kFailed;
  std::string error;
  std::optional<double> wall_s;  // Seconds of its localization.
  std::filesystem::path log;
  // From the fold model's build report.
  std::optional<int> registered_frames;
  std::optional<std::int64_t> model_bytes;
  std::optional<double> alignment_rms_m;  // Metres.
};

// One localization run of a sweep. A run that could not be made has status
// kFailed and the reason in `error`; its figures are absent.
struct RunResult {
  std::string id;  // Unique, file-name safe; names DIR/runs/<id>/.
  std::string dataset;
  std::string query;
  RunSettings settings;
  RunStatus status = RunStatus::kFailed;
  std::string error;
  std::string key;               // Cache key of its localization job(s).
  std::string model_hash;        // Cache key of its model.
  std::string localizer_hash;    // Content hash of the localizer executable.
  std::optional<double> wall_s;  // Seconds of localization (wall clock).
  // Where the localization ran (host name, /proc/cpuinfo model name):
  // timings are comparable only between runs on the same processor model.
  // Leave-one-out: each of the folds' distinct values, joined by ", ". Empty
  // when unknown.
  std::string node;
  std::string cpu_model;
  RunFiles files;
  std::optional<ErrorSummary> errors;  // Filtered trajectory.
  std::optional<ErrorSummary> raw;     // Unfiltered poses (raw_* columns).
  std::optional<TimingSummary> timing;
  std::optional<LiveSummary> live;  // Real-time runs.
  std::optional<BuildSummary> build;
  std::optional<std::int64_t> model_bytes;  // Bytes of the model file.
  // Localizer wall clock per query frame, ms (set with a peer).
  std::optional<double> time_per_frame_ms;
  std::optional<PeerResult> peer;
  std::optional<PeerRatio> peer_ratio;  // Set when the peer succeeded.
  std::vector<MethodResult> methods;    // The scenario's file methods.
  std::vector<FoldResult> folds;        // Leave-one-out runs only.

  bool ok() const { return status == RunStatus::kOk; }
};

// Where and when results were made (results.json "provenance"), so that
// results of other machines and days can be merged and their trend shown.
struct Provenance {
  std::string commit;   // The source's git commit; empty if unknown.
  std::string date;     // UTC, ISO 8601 (YYYY-MM-DDThh:mm:ssZ).
  std::string machine;  // Host name and CPU count, e.g. "ci-1 (2 cpus)".
};

// A sweep's results (results.json).
struct ScenarioResult {
  std::string scenario;                 // The scenario's name.
  std::filesystem::path scenario_file;  // Absolute.
  std::optional<Provenance> provenance;
  std::vector<RunResult> runs;  // In plan order.
};

// The thresholds and bins the runs were scored with (those of the first run
// with an error summary; the defaults when none has one).
ErrorMetricsOptions ScoringOptions(const ScenarioResult& results);

// `runs` grouped by dataset, query and setting (SameSetting), groups and
// their members in run order: the repeats of a real-time setting are one
// group, any other run a group of its own.
std::vector<std::vector<const RunResult*>> RepeatGroups(
    const std::vector<const RunResult*>& runs);

}  // namespace vl
