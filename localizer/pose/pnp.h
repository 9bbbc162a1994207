#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/pose/correspondences.h"

namespace vl {

struct PnpOptions {
  double ransac_threshold_px = 4.0;  // Inlier reprojection threshold, pixels.
  int ransac_iterations = 500;       // RANSAC hypotheses at most.
  double confidence = 0.999;         // RANSAC stopping confidence, in (0, 1).
  int min_correspondences = 6;       // Fewer gives kTooFewCorrespondences.
  int min_inliers = 12;              // Fewer inliers gives kNoConsensus.
  double min_inlier_ratio = 0.25;  // Lower inlier fraction gives kNoConsensus.
  // Inliers' image spread: the smaller standard deviation of their pixel
  // positions below this is kDegenerate (all on a line or in a clump), pixels.
  double min_spread_px = 5.0;
  bool refine = true;  // Levenberg-Marquardt on the inliers after RANSAC.
  uint64_t seed = 0;   // RANSAC seed; same seed and input, same result.

  void Check() const;
};

enum class PnpStatus { kOk, kTooFewCorrespondences, kNoConsensus, kDegenerate };
std::string ToString(PnpStatus status);

struct PnpResult {
  PnpStatus status = PnpStatus::kTooFewCorrespondences;
  Rigid3d cam_from_world;    // Valid when status == kOk.
  std::vector<int> inliers;  // Indices into the correspondences.
  double rms_error_px =
      0.0;  // RMS reprojection error over the inliers, pixels.
  double median_error_px = 0.0;

  bool ok() const { return status == PnpStatus::kOk; }
};

// RANSAC over the P3P-family minimal solver (OpenCV's AP3P) and refinement on
// the inliers. Expected failures are statuses; only bad options throw.
PnpResult EstimatePose(const std::vector<Correspondence>& correspondences,
                       const Camera& camera, const PnpOptions& options);

}  // namespace vl
