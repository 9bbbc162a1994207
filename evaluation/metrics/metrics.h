#pragma once

#include <utility>
#include <vector>

namespace vl {

// A joint accuracy bin of the long-term visual localization benchmark.
struct AccuracyBin {
  double position_m = 0.0;    // Metres.
  double rotation_deg = 0.0;  // Degrees.
};

// The recall figures of a trajectory's evaluation (trajectory_evaluation.h):
// the fractions of ground-truth poses within each position threshold and
// each (metres, degrees) bin.
struct ErrorMetricsOptions {
  // Metres: report the fraction of ground-truth frames within each.
  std::vector<double> position_thresholds_m = {0.25, 0.5, 1.0, 5.0};
  // (metres, degrees) bins; a pair without rotation is judged on position.
  std::vector<AccuracyBin> bins = {{0.25, 2.0}, {0.5, 5.0}, {5.0, 10.0}};

  void Check() const;
};

// Empirical CDF of `errors` over `total` frames (total >= errors.size(); the
// frames without an error never reach the curve's top): sorted (error,
// fraction) points.
std::vector<std::pair<double, double>> ErrorCdf(std::vector<double> errors,
                                                int total);

}  // namespace vl
