#include "localizer/geometry/similarity.h"

#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <spdlog/spdlog.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "localizer/base/error.h"

namespace vl {
namespace {

// Residual dst - (exp(log_s) R src + t); the scale is kept positive through its
// log.
struct PointResidual {
  PointResidual(const Eigen::Vector3d& src, const Eigen::Vector3d& dst)
      : src(src), dst(dst) {}

  template <typename T>
  bool operator()(const T* q, const T* t, const T* log_s, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rotation(q);
    const Eigen::Matrix<T, 3, 1> mapped =
        exp(log_s[0]) * (rotation * src.cast<T>()) +
        Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    for (int i = 0; i < 3; ++i) residual[i] = T(dst[i]) - mapped[i];
    return true;
  }

  Eigen::Vector3d src, dst;
};

std::string IndexPair(int i, int j) {
  return std::to_string(i) + " and " + std::to_string(j);
}

// kOk if the set can fix a similarity; otherwise the status and *message.
Sim3Result::Status CheckPointSet(const std::vector<Eigen::Vector3d>& points,
                                 const std::string& which,
                                 const Sim3Options& options,
                                 std::string* message) {
  const int n = static_cast<int>(points.size());
  // Quadratic in the points: skipped (duplicate_m = 0) for long trajectories.
  for (int i = 0; i < n && options.duplicate_m > 0.0; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((points[i] - points[j]).norm() < options.duplicate_m) {
        *message = which + " points " + IndexPair(i, j) + " are duplicates";
        return Sim3Result::Status::kDuplicatePoints;
      }
    }
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  Eigen::MatrixXd centred(3, n);
  for (int i = 0; i < n; ++i) centred.col(i) = points[i] - mean;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv(0) <= 0.0 || sv(1) / sv(0) < options.collinear_ratio) {
    *message = which + " points are (nearly) collinear (singular value ratio " +
               std::to_string(sv(0) > 0.0 ? sv(1) / sv(0) : 0.0) +
               "); they do not fix the rotation about their line";
    return Sim3Result::Status::kCollinear;
  }
  return Sim3Result::Status::kOk;
}

}  // namespace

void Sim3Options::Check() const {
  CheckOption(
      huber_m > 0.0 && std::isfinite(huber_m),
      "Sim3Options.huber_m must be positive, got " + std::to_string(huber_m));
  CheckOption(collinear_ratio >= 0.0 && collinear_ratio < 1.0,
              "Sim3Options.collinear_ratio must be in [0, 1), got " +
                  std::to_string(collinear_ratio));
  CheckOption(duplicate_m >= 0.0,
              "Sim3Options.duplicate_m must not be negative");
  CheckOption(max_iterations > 0,
              "Sim3Options.max_iterations must be positive");
}

Sim3Result EstimateSim3(const std::vector<Eigen::Vector3d>& src,
                        const std::vector<Eigen::Vector3d>& dst,
                        const Sim3Options& options) {
  options.Check();
  Sim3Result result;
  if (src.size() != dst.size()) {
    result.status = Sim3Result::Status::kSizeMismatch;
    result.message = std::to_string(src.size()) + " source points but " +
                     std::to_string(dst.size()) + " target points";
    return result;
  }
  if (src.size() < 3) {
    result.status = Sim3Result::Status::kTooFewPoints;
    result.message =
        "need at least 3 point pairs, got " + std::to_string(src.size());
    return result;
  }
  for (const auto& [points, which] :
       {std::pair{&src, "source"}, std::pair{&dst, "target"}}) {
    std::string message;
    const Sim3Result::Status status =
        CheckPointSet(*points, which, options, &message);
    if (status != Sim3Result::Status::kOk) {
      result.status = status;
      result.message = message;
      return result;
    }
  }

  const int n = static_cast<int>(src.size());
  Eigen::Matrix3Xd a(3, n), b(3, n);
  for (int i = 0; i < n; ++i) {
    a.col(i) = src[i];
    b.col(i) = dst[i];
  }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, options.estimate_scale);
  const double scale =
      options.estimate_scale ? m.topLeftCorner<3, 3>().col(0).norm() : 1.0;
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>() / scale;
  Eigen::Quaterniond q(rotation);
  q.normalize();
  Eigen::Vector3d t = m.topRightCorner<3, 1>();
  double log_s = std::log(scale);

  if (options.robust) {
    ceres::Problem problem;
    for (int i = 0; i < n; ++i) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PointResidual, 3, 4, 3, 1>(
              new PointResidual(src[i], dst[i])),
          new ceres::HuberLoss(options.huber_m), q.coeffs().data(), t.data(),
          &log_s);
    }
    problem.SetManifold(q.coeffs().data(), new ceres::EigenQuaternionManifold);
    if (!options.estimate_scale) problem.SetParameterBlockConstant(&log_s);
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = 1e-14;
    solver.gradient_tolerance = 1e-16;
    solver.parameter_tolerance = 1e-14;
    solver.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    spdlog::debug("EstimateSim3 refinement: {}", summary.BriefReport());
    q.normalize();
  }

  result.status = Sim3Result::Status::kOk;
  result.dst_from_src = Sim3d(std::exp(log_s), q, t);
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (dst[i] - result.dst_from_src * src[i]).norm();
    result.residuals_m.push_back(r);
    sum_sq += r * r;
    result.max_residual_m = std::max(result.max_residual_m, r);
  }
  result.rms_m = std::sqrt(sum_sq / n);
  return result;
}

}  // namespace vl
