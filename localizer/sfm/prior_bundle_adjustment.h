#pragma once

#include <vector>

#include <Eigen/Core>

#include "localizer/base/thread_pool.h"
#include "localizer/geometry/rigid3.h"
#include "localizer/sfm/reconstruction.h"

namespace vl {

// Bundle adjustment (Ceres) of a reconstruction with soft priors on the camera
// centres, e.g. GPS or survey positions. The adjustment runs in the prior
// frame: the reconstruction is first mapped by `prior_from_model` (typically
// the Sim3 alignment of its centres to the priors), so the priors' sigma is in
// metres, and the result is returned in the prior frame. Intrinsics are fixed.
struct PositionPrior {
  int frame_index = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // Prior frame, metres.
  // Std. dev. of this prior, metres; <= 0: PriorBundleOptions::prior_sigma_m.
  double sigma_m = 0.0;
};

struct PriorBundleOptions {
  // Std. dev. of each prior without its own (PositionPrior::sigma_m), metres.
  double prior_sigma_m = 1.0;
  double prior_loss_sigmas = 3.0;      // Huber threshold of priors, in sigmas.
  double reprojection_loss_px = 2.0;   // Cauchy scale of image residuals, px.
  double reprojection_sigma_px = 1.0;  // Std. dev. of image residuals, px.
  int max_iterations = 100;  // Levenberg-Marquardt iterations (count).
  int num_threads = 0;       // <= 0: the pool's size.

  void Check() const;
};

struct PriorBundleResult {
  Reconstruction reconstruction;  // In the prior frame.
  bool converged = false;
  int iterations = 0;
  int priors_used = 0;        // Priors whose frame is registered.
  double initial_cost = 0.0;  // Ceres cost (0.5 * sum of squares).
  double final_cost = 0.0;
  double prior_rms_before_m = 0.0;  // Centre-to-prior RMS after the Sim3.
  double prior_rms_after_m = 0.0;
  double seconds = 0.0;
};

PriorBundleResult BundleAdjustWithPriors(
    const Reconstruction& reconstruction,
    const std::vector<PositionPrior>& priors, const Sim3d& prior_from_model,
    const PriorBundleOptions& options, const ThreadPool* pool);

}  // namespace vl
