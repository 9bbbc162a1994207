#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "localizer/base/stats.h"
#include "localizer/geometry/tum.h"

namespace vl {

// How an estimated trajectory is paired with ground truth.
struct AssociationOptions {
  double max_dt_s = 0.02;  // Seconds: largest |t_estimate - t_gt| of a pair.

  void Check() const;
};

// One ground-truth frame paired with an estimate.
struct PoseError {
  double t = 0.0;  // Seconds, the ground-truth time.
  int gt_index = 0;
  int estimate_index = 0;
  Eigen::Vector3d gt_position = Eigen::Vector3d::Zero();        // Metres.
  Eigen::Vector3d estimate_position = Eigen::Vector3d::Zero();  // Metres.
  double position_m = 0.0;  // Distance between the camera centres, metres.
  // Angle of the relative rotation, degrees; NaN when either pose has no
  // rotation (position-only ground truth).
  double rotation_deg = std::numeric_limits<double>::quiet_NaN();
};

struct Association {
  std::vector<PoseError> pairs;  // In ground-truth time order.
  int gt_frames = 0;             // Poses in the ground truth.
  int estimate_frames = 0;       // Poses in the estimate.
};

// Pairs each ground-truth pose with the estimate nearest in time when they are
// mutual nearest neighbours within max_dt_s, so no pose is used twice. The
// inputs need not be sorted.
Association Associate(const Trajectory& ground_truth,
                      const Trajectory& estimate,
                      const AssociationOptions& options);

// A joint accuracy bin of the long-term visual localization benchmark.
struct AccuracyBin {
  double position_m = 0.0;    // Metres.
  double rotation_deg = 0.0;  // Degrees.
};

struct ErrorMetricsOptions {
  // Metres: report the fraction of ground-truth frames within each.
  std::vector<double> position_thresholds_m = {0.25, 0.5, 1.0, 5.0};
  // (metres, degrees) bins; a pair without rotation is judged on position.
  std::vector<AccuracyBin> bins = {{0.25, 2.0}, {0.5, 5.0}, {5.0, 10.0}};

  void Check() const;
};

struct ErrorMetrics {
  SummaryStats position_m;    // Over the associated pairs, metres.
  SummaryStats rotation_deg;  // Over pairs with rotation, degrees.
  int gt_frames = 0;
  int matched_frames = 0;
  double coverage = 0.0;  // matched_frames / gt_frames; 0 without ground truth.
  // Fractions of all ground-truth frames (a frame without a pose counts as a
  // miss, as in the long-term localization benchmark), one per threshold/bin.
  std::vector<double> within_m;
  std::vector<double> within_bin;
};

ErrorMetrics ComputeErrorMetrics(const Association& association,
                                 const ErrorMetricsOptions& options);

// Empirical CDF of `errors` over `total` frames (total >= errors.size(); the
// frames without an error never reach the curve's top): sorted (error,
// fraction) points.
std::vector<std::pair<double, double>> ErrorCdf(std::vector<double> errors,
                                                int total);

}  // namespace vl
