#include "localizer/pose/pnp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "localizer/base/error.h"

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

// Squared pixel error of every point under (r, t); points behind the camera get
// infinity. `norm` holds undistorted normalised coordinates.
void SquaredErrors(const Hypothesis& h, const std::vector<Eigen::Vector3d>& xyz,
                   const std::vector<Eigen::Vector2d>& norm, double fx,
                   double fy, std::vector<double>* errors) {
  errors->resize(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const Eigen::Vector3d p = h.r * xyz[i] + h.t;
    if (!(p.z() > 1e-9)) {
      (*errors)[i] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double ex = (p.x() / p.z() - norm[i].x()) * fx;
    const double ey = (p.y() / p.z() - norm[i].y()) * fy;
    (*errors)[i] = ex * ex + ey * ey;
  }
}

std::vector<int> Inliers(const std::vector<double>& errors, double threshold2) {
  std::vector<int> inliers;
  for (int i = 0; i < static_cast<int>(errors.size()); ++i) {
    if (errors[i] <= threshold2) inliers.push_back(i);
  }
  return inliers;
}

Hypothesis FromCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat rmat;
  cv::Rodrigues(rvec, rmat);
  Hypothesis h;
  cv::cv2eigen(rmat, h.r);
  cv::cv2eigen(tvec, h.t);
  return h;
}

bool Finite(const Hypothesis& h) { return h.r.allFinite() && h.t.allFinite(); }

// Levenberg-Marquardt on the given points, in normalised coordinates.
Hypothesis Refine(const Hypothesis& start, const std::vector<int>& subset,
                  const std::vector<Eigen::Vector3d>& xyz,
                  const std::vector<Eigen::Vector2d>& norm) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (int i : subset) {
    object.emplace_back(xyz[i].x(), xyz[i].y(), xyz[i].z());
    image.emplace_back(norm[i].x(), norm[i].y());
  }
  cv::Mat rmat, rvec, tvec;
  cv::eigen2cv(start.r, rmat);
  cv::Rodrigues(rmat, rvec);
  cv::eigen2cv(start.t, tvec);
  cv::solvePnPRefineLM(object, image, cv::Mat::eye(3, 3, CV_64F), cv::noArray(),
                       rvec, tvec);
  const Hypothesis refined = FromCv(rvec, tvec);
  return Finite(refined) ? refined : start;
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

  // Undistort once; hypotheses are then scored with a pinhole projection.
  std::vector<cv::Point2d> pixels;
  std::vector<Eigen::Vector3d> xyz;
  for (const Correspondence& c : correspondences) {
    pixels.emplace_back(c.xy.x(), c.xy.y());
    xyz.push_back(c.xyz);
  }
  cv::Mat k;
  cv::eigen2cv(camera.K(), k);
  cv::Mat dist;
  if (camera.model == Camera::Model::kOpenCV) {
    dist = (cv::Mat_<double>(1, 5) << camera.k1, camera.k2, camera.p1,
            camera.p2, camera.k3);
  }
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(pixels, undistorted, k, dist);
  std::vector<Eigen::Vector2d> norm;
  for (const cv::Point2d& p : undistorted) norm.emplace_back(p.x, p.y);

  const double threshold2 =
      options.ransac_threshold_px * options.ransac_threshold_px;
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);

  Hypothesis best;
  std::vector<int> best_inliers;
  std::vector<double> errors;
  int needed = options.ransac_iterations;
  for (int iteration = 0; iteration < needed; ++iteration) {
    int sample[4];
    for (int j = 0; j < 4; ++j) {
      bool repeated;
      do {
        sample[j] = pick(rng);
        repeated = std::find(sample, sample + j, sample[j]) != sample + j;
      } while (repeated);
    }
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (int j = 0; j < 3; ++j) {
      const int i = sample[j];
      object.emplace_back(xyz[i].x(), xyz[i].y(), xyz[i].z());
      image.emplace_back(norm[i].x(), norm[i].y());
    }
    std::vector<cv::Mat> rvecs, tvecs;
    int solutions = 0;
    try {
      solutions = cv::solveP3P(object, image, identity, cv::noArray(), rvecs,
                               tvecs, cv::SOLVEPNP_AP3P);
    } catch (const cv::Exception&) {
      continue;  // A degenerate minimal sample (collinear points).
    }
    // The fourth point picks among P3P's up to four solutions.
    double best_fourth = std::numeric_limits<double>::infinity();
    Hypothesis chosen;
    for (int s = 0; s < solutions; ++s) {
      const Hypothesis h = FromCv(rvecs[s], tvecs[s]);
      if (!Finite(h)) continue;
      const Eigen::Vector3d p = h.r * xyz[sample[3]] + h.t;
      if (!(p.z() > 1e-9)) continue;
      const double e = (p.head<2>() / p.z() - norm[sample[3]]).squaredNorm();
      if (e < best_fourth) {
        best_fourth = e;
        chosen = h;
      }
    }
    if (!std::isfinite(best_fourth)) continue;
    SquaredErrors(chosen, xyz, norm, camera.fx, camera.fy, &errors);
    std::vector<int> inliers = Inliers(errors, threshold2);
    if (inliers.size() > best_inliers.size()) {
      best_inliers = std::move(inliers);
      best = chosen;
      const double ratio = static_cast<double>(best_inliers.size()) / n;
      const double miss = 1.0 - std::pow(ratio, 4);
      if (miss <= 1e-12) {
        needed = iteration + 1;
      } else {
        const double k_needed =
            std::log(1.0 - options.confidence) / std::log(miss);
        // Clamp in double: k_needed can exceed int's range.
        needed = static_cast<int>(std::ceil(std::clamp(
            k_needed, 1.0, static_cast<double>(options.ransac_iterations))));
      }
    }
  }

  const int min_inliers =
      std::max(options.min_inliers,
               static_cast<int>(std::ceil(options.min_inlier_ratio * n)));
  if (static_cast<int>(best_inliers.size()) < min_inliers) {
    result.status = PnpStatus::kNoConsensus;
    result.inliers = best_inliers;
    return result;
  }

  if (options.refine) {
    // Refine, re-collect the inliers under the better pose, refine again.
    for (int round = 0; round < 2; ++round) {
      best = Refine(best, best_inliers, xyz, norm);
      SquaredErrors(best, xyz, norm, camera.fx, camera.fy, &errors);
      std::vector<int> inliers = Inliers(errors, threshold2);
      if (static_cast<int>(inliers.size()) < min_inliers) break;
      best_inliers = std::move(inliers);
    }
  }
  SquaredErrors(best, xyz, norm, camera.fx, camera.fy, &errors);
  best_inliers = Inliers(errors, threshold2);
  result.inliers = best_inliers;
  if (static_cast<int>(best_inliers.size()) < min_inliers) {
    result.status = PnpStatus::kNoConsensus;
    return result;
  }

  // Inliers bunched in a clump or along a line constrain the pose poorly.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i : best_inliers) mean += correspondences[i].xy;
  mean /= static_cast<double>(best_inliers.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  std::vector<double> inlier_errors;
  double sum2 = 0.0;
  for (int i : best_inliers) {
    const Eigen::Vector2d d = correspondences[i].xy - mean;
    cov += d * d.transpose();
    inlier_errors.push_back(std::sqrt(errors[i]));
    sum2 += errors[i];
  }
  cov /= static_cast<double>(best_inliers.size());
  const double min_sd = std::sqrt(
      std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov)
                        .eigenvalues()
                        .minCoeff()));
  if (!Finite(best) || min_sd < options.min_spread_px) {
    result.status = PnpStatus::kDegenerate;
    return result;
  }
  std::nth_element(inlier_errors.begin(),
                   inlier_errors.begin() + inlier_errors.size() / 2,
                   inlier_errors.end());
  result.median_error_px = inlier_errors[inlier_errors.size() / 2];
  result.rms_error_px = std::sqrt(sum2 / best_inliers.size());
  result.cam_from_world = Rigid3d(best.r, best.t);
  result.status = PnpStatus::kOk;
  return result;
}

}  // namespace vl
