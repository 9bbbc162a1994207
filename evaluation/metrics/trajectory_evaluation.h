#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/metrics/metrics.h"
#include "localizer/base/stats.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/geometry/tum.h"

namespace vl {

// The evaluator of an estimated trajectory against ground truth, following
// evo's definitions (docs/evaluation.md names the evo command each part
// matches): association, Umeyama alignment, absolute and relative pose error,
// plus frame-to-frame jitter and the long-term localization benchmark's
// recall bins.

// What pairs an estimate's poses with the ground truth's.
enum class PoseKey {
  kTime,   // Nearest time within max_dt_s (evo's associate_trajectories).
  kIndex,  // Line by line; both trajectories have as many poses (KITTI).
  kName,   // Same image name (COLMAP, visuallocalization.net results).
};

enum class TrajectoryAlignment {
  kNone,
  kSe3,   // Umeyama, rotation and translation (evo's -a).
  kSim3,  // Umeyama with scale (evo's -as).
};

// The unit of the RPE's delta.
enum class DeltaUnit {
  kFrames,   // Pairs delta matched poses apart (evo's -u f).
  kMetres,   // Pairs delta metres of travel apart (evo's -u m).
  kSeconds,  // Pairs delta seconds apart (evo's metre rule on time).
};

struct TrajectoryEvaluationOptions {
  PoseKey key = PoseKey::kTime;
  double max_dt_s = 0.01;  // Seconds: largest time difference of a pair.
  // Replace each paired ground-truth pose by the ground truth interpolated at
  // the estimate's time (position linear, rotation slerp).
  bool interpolate = false;
  TrajectoryAlignment align = TrajectoryAlignment::kNone;
  // Pairs the alignment is fitted to, from the first (count); -1 = all.
  int align_first_n = -1;
  double delta = 1.0;  // RPE pair spacing, in delta_unit (frames: whole).
  DeltaUnit delta_unit = DeltaUnit::kFrames;
  // Jitter skips consecutive pairs further apart in time than this many
  // times their median spacing (a gap in tracking, not a frame step).
  double jitter_max_gap = 1.5;
  ErrorMetricsOptions recall;  // Position thresholds and recall bins.

  void Check() const;
};

// One estimated pose paired with the ground truth.
struct PosePair {
  double t = 0.0;     // Seconds: the estimate's time.
  double gt_t = 0.0;  // Seconds: the ground truth's (t when interpolated).
  int gt_index = 0;
  int estimate_index = 0;
  Rigid3d gt;                 // world_from_cam (interpolated if asked).
  Rigid3d estimate;           // world_from_cam after alignment.
  bool has_rotation = false;  // Both poses have a measured rotation.
  double position_m = 0.0;    // |estimate centre - gt centre|, metres.
  // Angle of gt^-1 * estimate, degrees; NaN without rotation.
  double rotation_deg = std::numeric_limits<double>::quiet_NaN();
};

// The relative pose error of one pair of pairs (evo's RPE).
struct RelativeError {
  int from = 0;  // Indices into TrajectoryEvaluation::pairs.
  int to = 0;
  double translation_m = 0.0;
  // Degrees; NaN unless both poses of both pairs have rotations.
  double rotation_deg = std::numeric_limits<double>::quiet_NaN();
  double gt_path_m = 0.0;  // Ground truth travelled from `from` to `to`.
  double dt_s = 0.0;       // Time from `from` to `to`.
};

// RPE over one set of pose pairs.
struct RelativeErrorSummary {
  std::vector<RelativeError> errors;
  SummaryStats translation_m;
  SummaryStats rotation_deg;  // Over errors with rotation.
  // Drift rates: summed errors over summed ground-truth travel and time.
  double translation_per_m = 0.0;   // Metres per metre.
  double rotation_deg_per_m = 0.0;  // Degrees per metre.
  double translation_per_s = 0.0;   // Metres per second.
  double rotation_deg_per_s = 0.0;  // Degrees per second.
};

struct TrajectoryEvaluation {
  enum class Status { kOk, kNoPairs, kAlignmentFailed };
  Status status = Status::kOk;
  std::string message;  // Why not ok.
  bool ok() const { return status == Status::kOk; }

  int gt_poses = 0;
  int estimate_poses = 0;
  std::vector<PosePair> pairs;  // In evo's order (that of the shorter file).
  TrajectoryAlignment align = TrajectoryAlignment::kNone;
  Sim3d gt_from_estimate;  // The alignment applied (identity for none).

  SummaryStats ape_m;             // evo_ape, translation part, metres.
  SummaryStats ape_rotation_deg;  // evo_ape -r angle_deg, over pairs with it.
  RelativeErrorSummary rpe;       // evo_rpe on the unaligned estimate.
  // evo_rpe with the alignment (-as); only for sim3, where it differs.
  std::optional<RelativeErrorSummary> rpe_aligned;
  // Frame-to-frame change of the error between consecutive pairs: |e_k+1 -
  // e_k| with e = estimate - gt centre (metres), and the angle between
  // consecutive rotation errors (degrees).
  SummaryStats jitter_m;
  SummaryStats jitter_deg;
  // Fractions of ground-truth poses with a pair within each threshold / bin
  // (options.recall); coverage = paired ground-truth poses / all.
  double coverage = 0.0;
  std::vector<double> within_m;
  std::vector<double> within_bin;
};

// Index pairs (gt, estimate) per options.key, in evo's order. For kTime, as
// evo's associate_trajectories: each pose of the trajectory with fewer poses
// (the estimate on a tie) takes the first pose of the other nearest in time,
// if within max_dt_s. Throws ConfigError for kIndex with unequal lengths.
std::vector<std::pair<int, int>> MatchPoses(
    const Trajectory& ground_truth, const Trajectory& estimate,
    const TrajectoryEvaluationOptions& options);

// Umeyama's fit of gt centres to the estimate's over the matched pairs (the
// first align_first_n of them), as evo's PosePath3D.align; nullopt with *why
// for too few or degenerate (collinear) centres. kNone gives the identity.
std::optional<Sim3d> FitAlignment(const Trajectory& ground_truth,
                                  const Trajectory& estimate,
                                  const TrajectoryEvaluationOptions& options,
                                  std::string* why);

// Scores `estimate` against `ground_truth`: pairs, alignment (`alignment` if
// given, e.g. fitted on other files by FitAlignment, else fitted here per
// options.align), APE, RPE, jitter and recall. Expected failures (no pairs,
// no alignment) are a status; without pairs, coverage and recall are 0. Pure;
// O(n log n) in the poses.
TrajectoryEvaluation EvaluateTrajectory(
    const Trajectory& ground_truth, const Trajectory& estimate,
    const TrajectoryEvaluationOptions& options,
    const std::optional<Sim3d>& alignment = std::nullopt);

// evo's RPE over `pairs` (gt and estimate poses as paired): pose pairs picked
// on the estimate per delta / delta_unit, consecutive (evo's all_pairs off).
RelativeErrorSummary RelativePoseErrors(const std::vector<PosePair>& pairs,
                                        double delta, DeltaUnit delta_unit);

}  // namespace vl
