#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/geometry/rigid3.h"

namespace vl {

// How EstimateSim3 fits dst = s R src + t.
struct Sim3Options {
  bool robust = true;  // Refine the closed form with a Huber loss (Ceres).
  double huber_m =
      0.1;  // Huber scale, metres: residuals beyond it count linearly.
  bool estimate_scale = true;  // False: a rigid fit (s = 1).
  // Smallest ratio of the second to the largest singular value of the centred
  // points (unitless); below it the set counts as collinear.
  double collinear_ratio = 1e-3;
  // Points closer than this count as one, metres; 0 skips the (quadratic)
  // check.
  double duplicate_m = 1e-9;
  int max_iterations = 100;  // Ceres iterations of the robust refinement.

  void Check() const;
};

struct Sim3Result {
  enum class Status {
    kOk,
    kSizeMismatch,
    kTooFewPoints,
    kDuplicatePoints,
    kCollinear
  };

  Status status = Status::kTooFewPoints;
  std::string message;              // Why it failed; empty when ok.
  Sim3d dst_from_src;               // dst = dst_from_src * src.
  std::vector<double> residuals_m;  // |dst_i - dst_from_src * src_i|, metres.
  double rms_m = 0.0;               // Root mean square of residuals_m, metres.
  double max_residual_m = 0.0;      // Largest residual, metres.

  bool ok() const { return status == Status::kOk; }
};

// Similarity mapping src onto dst (point i to point i): Umeyama's closed form,
// then, if options.robust, a Huber-robust least-squares refinement. Fails with
// a status (never throws) for mismatched sizes, fewer than 3 points, duplicate
// points or (near-)collinear sets, which do not fix the rotation.
Sim3Result EstimateSim3(const std::vector<Eigen::Vector3d>& src,
                        const std::vector<Eigen::Vector3d>& dst,
                        const Sim3Options& options = {});

}  // namespace vl
