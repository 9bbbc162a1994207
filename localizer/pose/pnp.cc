#include "localizer/pose/pnp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "localizer/base/error.h"
#include "localizer/pose/ransac.h"

namespace vl {

void PnpOptions::Check() const {
  CheckOption(ransac_threshold_px > 0.0,
              "pnp ransac_threshold_px must be positive");
  CheckOption(ransac_iterations > 0, "pnp ransac_iterations must be positive");
  CheckOption(confidence > 0.0 && confidence < 1.0,
              "pnp confidence must be in (0, 1)");
  CheckOption(min_correspondences >= 4, "pnp min_correspondences must be >= 4");
  CheckOption(min_inliers >= 4, "pnp min_inliers must be >= 4");
  CheckOption(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0,
              "pnp min_inlier_ratio must be in [0, 1]");
  CheckOption(min_spread_px >= 0.0, "pnp min_spread_px must be >= 0");
}

std::string ToString(PnpStatus status) {
  switch (status) {
    case PnpStatus::kOk:
      return "ok";
    case PnpStatus::kTooFewCorrespondences:
      return "too_few";
    case PnpStatus::kNoConsensus:
      return "no_consensus";
    case PnpStatus::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

namespace {

struct Hypothesis {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
};

Hypothesis FromCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat rmat;
  cv::Rodrigues(rvec, rmat);
  Hypothesis h;
  cv::cv2eigen(rmat, h.r);
  cv::cv2eigen(tvec, h.t);
  return h;
}

bool Finite(const Hypothesis& h) { return h.r.allFinite() && h.t.allFinite(); }

// Undistorted normalised image coordinates of the correspondences, so that
// hypotheses are scored with a pinhole projection.
std::vector<Eigen::Vector2d> NormalizedPoints(
    const std::vector<Correspondence>& correspondences, const Camera& camera) {
  std::vector<cv::Point2d> pixels;
  for (const Correspondence& c : correspondences) {
    pixels.emplace_back(c.xy.x(), c.xy.y());
  }
  cv::Mat k;
  cv::eigen2cv(camera.K(), k);
  const std::vector<double> dist = camera.DistortionCoefficients();
  std::vector<cv::Point2d> undistorted;
  if (camera.model == Camera::Model::kFisheye) {
    cv::fisheye::undistortPoints(pixels, undistorted, k, dist);
  } else {
    cv::undistortPoints(pixels, undistorted, k, dist);
  }
  std::vector<Eigen::Vector2d> norm;
  for (const cv::Point2d& p : undistorted) norm.emplace_back(p.x, p.y);
  return norm;
}

// Camera pose from 2D-3D correspondences, for Ransac: P3P (OpenCV's AP3P) on
// three points, the fourth choosing among its solutions; residuals are
// squared pixel errors; refinement is Levenberg-Marquardt.
class AbsolutePoseEstimator {
 public:
  using Model = Hypothesis;
  static constexpr int kSampleSize = 4;

  // `xyz` (world) and `norm` (normalised image coordinates) must outlive
  // the estimator; `fx`, `fy` scale residuals to pixels.
  AbsolutePoseEstimator(const std::vector<Eigen::Vector3d>& xyz,
                        const std::vector<Eigen::Vector2d>& norm, double fx,
                        double fy)
      : xyz_(xyz), norm_(norm), fx_(fx), fy_(fy) {}

  int num_data() const { return static_cast<int>(xyz_.size()); }

  std::optional<Model> MinimalSolve(
      const std::array<int, kSampleSize>& sample) const {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (int j = 0; j < 3; ++j) {
      const int i = sample[j];
      object.emplace_back(xyz_[i].x(), xyz_[i].y(), xyz_[i].z());
      image.emplace_back(norm_[i].x(), norm_[i].y());
    }
    std::vector<cv::Mat> rvecs, tvecs;
    int solutions = 0;
    try {
      solutions = cv::solveP3P(object, image, identity_, cv::noArray(), rvecs,
                               tvecs, cv::SOLVEPNP_AP3P);
    } catch (const cv::Exception&) {
      return std::nullopt;  // A degenerate minimal sample (collinear points).
    }
    // The fourth point picks among P3P's up to four solutions.
    double best_fourth = std::numeric_limits<double>::infinity();
    Hypothesis chosen;
    for (int s = 0; s < solutions; ++s) {
      const Hypothesis h = FromCv(rvecs[s], tvecs[s]);
      if (!Finite(h)) continue;
      const Eigen::Vector3d p = h.r * xyz_[sample[3]] + h.t;
      if (!(p.z() > 1e-9)) continue;
      const double e = (p.head<2>() / p.z() - norm_[sample[3]]).squaredNorm();
      if (e < best_fourth) {
        best_fourth = e;
        chosen = h;
      }
    }
    if (!std::isfinite(best_fourth)) return std::nullopt;
    return chosen;
  }

  // Squared pixel errors; points behind the camera get infinity.
  void SquaredResiduals(const Model& h, std::vector<double>* errors) const {
    errors->resize(xyz_.size());
    for (std::size_t i = 0; i < xyz_.size(); ++i) {
      const Eigen::Vector3d p = h.r * xyz_[i] + h.t;
      if (!(p.z() > 1e-9)) {
        (*errors)[i] = std::numeric_limits<double>::infinity();
        continue;
      }
      const double ex = (p.x() / p.z() - norm_[i].x()) * fx_;
      const double ey = (p.y() / p.z() - norm_[i].y()) * fy_;
      (*errors)[i] = ex * ex + ey * ey;
    }
  }

  // Levenberg-Marquardt on the subset, in normalised coordinates; the start
  // is kept if the refit is not finite.
  Model Refine(const Model& start, const std::vector<int>& subset) const {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (int i : subset) {
      object.emplace_back(xyz_[i].x(), xyz_[i].y(), xyz_[i].z());
      image.emplace_back(norm_[i].x(), norm_[i].y());
    }
    cv::Mat rmat, rvec, tvec;
    cv::eigen2cv(start.r, rmat);
    cv::Rodrigues(rmat, rvec);
    cv::eigen2cv(start.t, tvec);
    cv::solvePnPRefineLM(object, image, identity_, cv::noArray(), rvec, tvec);
    const Hypothesis refined = FromCv(rvec, tvec);
    return Finite(refined) ? refined : start;
  }

 private:
  const std::vector<Eigen::Vector3d>& xyz_;
  const std::vector<Eigen::Vector2d>& norm_;
  double fx_ = 0.0;
  double fy_ = 0.0;
  // The camera matrix of normalised coordinates.
  const cv::Mat identity_ = cv::Mat::eye(3, 3, CV_64F);
};

// The smaller standard deviation of the inliers' pixel positions: inliers
// bunched in a clump or along a line constrain the pose poorly.
double InlierSpreadPx(const std::vector<Correspondence>& correspondences,
                      const std::vector<int>& inliers) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i : inliers) mean += correspondences[i].xy;
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i : inliers) {
    const Eigen::Vector2d d = correspondences[i].xy - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(inliers.size());
  return std::sqrt(
      std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov)
                        .eigenvalues()
                        .minCoeff()));
}

// Fills the result's median and RMS reprojection error over the inliers.
void SetInlierErrors(const std::vector<double>& squared, PnpResult* result) {
  std::vector<double> inlier_errors;
  double sum2 = 0.0;
  for (int i : result->inliers) {
    inlier_errors.push_back(std::sqrt(squared[i]));
    sum2 += squared[i];
  }
  std::nth_element(inlier_errors.begin(),
                   inlier_errors.begin() + inlier_errors.size() / 2,
                   inlier_errors.end());
  result->median_error_px = inlier_errors[inlier_errors.size() / 2];
  result->rms_error_px = std::sqrt(sum2 / result->inliers.size());
}

}  // namespace

PnpResult EstimatePose(const std::vector<Correspondence>& correspondences,
                       const Camera& camera, const PnpOptions& options) {
  options.Check();
  PnpResult result;
  const int n = static_cast<int>(correspondences.size());
  if (n < options.min_correspondences) {
    result.status = PnpStatus::kTooFewCorrespondences;
    return result;
  }
  std::vector<Eigen::Vector3d> xyz;
  for (const Correspondence& c : correspondences) xyz.push_back(c.xyz);
  const std::vector<Eigen::Vector2d> norm =
      NormalizedPoints(correspondences, camera);
  const AbsolutePoseEstimator estimator(xyz, norm, camera.fx, camera.fy);
  RansacOptions ransac;
  ransac.max_squared_residual =
      options.ransac_threshold_px * options.ransac_threshold_px;
  ransac.max_iterations = options.ransac_iterations;
  ransac.confidence = options.confidence;
  ransac.seed = options.seed;
  RansacResult<Hypothesis> consensus = Ransac(estimator, ransac);

  const int min_inliers =
      std::max(options.min_inliers,
               static_cast<int>(std::ceil(options.min_inlier_ratio * n)));
  result.inliers = consensus.inliers;
  if (static_cast<int>(consensus.inliers.size()) < min_inliers) {
    result.status = PnpStatus::kNoConsensus;
    return result;
  }
  Hypothesis best = *consensus.model;
  if (options.refine) {
    RefineConsensus(estimator, ransac, 2, min_inliers, &best,
                    &consensus.inliers);
  }
  std::vector<double> squared;
  estimator.SquaredResiduals(best, &squared);
  result.inliers = InliersOf(squared, ransac.max_squared_residual);
  if (static_cast<int>(result.inliers.size()) < min_inliers) {
    result.status = PnpStatus::kNoConsensus;
    return result;
  }
  if (!Finite(best) ||
      InlierSpreadPx(correspondences, result.inliers) < options.min_spread_px) {
    result.status = PnpStatus::kDegenerate;
    return result;
  }
  SetInlierErrors(squared, &result);
  result.cam_from_world = Rigid3d(best.r, best.t);
  result.status = PnpStatus::kOk;
  return result;
}

}  // namespace vl
