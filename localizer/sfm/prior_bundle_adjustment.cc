#include "localizer/sfm/prior_bundle_adjustment.h"

#include <chrono>
#include <cmath>
#include <map>
#include <unordered_map>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <spdlog/spdlog.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

// Reprojection residual of a world point in a camera (quaternion w,x,y,z and
// translation of cam_from_world), OpenCV distortion, divided by sigma.
struct ReprojectionCost {
  ReprojectionCost(const Camera& camera, const Eigen::Vector2d& observed,
                   double sigma)
      : camera(camera), observed(observed), sigma(sigma) {}

  template <typename T>
  bool operator()(const T* q, const T* t, const T* point, T* residual) const {
    T p[3];
    ceres::QuaternionRotatePoint(q, point, p);
    p[0] += t[0];
    p[1] += t[1];
    p[2] += t[2];
    if (p[2] < T(1e-9)) {
      // Behind the camera: a large but finite residual keeps the solver sane.
      residual[0] = residual[1] = T(1e3);
      return true;
    }
    const T x = p[0] / p[2];
    const T y = p[1] / p[2];
    T xd = x, yd = y;
    DistortNormalized(camera, x, y, &xd, &yd);
    residual[0] = (camera.fx * xd + camera.cx - observed.x()) / sigma;
    residual[1] = (camera.fy * yd + camera.cy - observed.y()) / sigma;
    return true;
  }

  Camera camera;
  Eigen::Vector2d observed;
  double sigma;
};

// Camera centre C = -R^T t against its prior, divided by sigma.
struct CentrePriorCost {
  CentrePriorCost(const Eigen::Vector3d& prior, double sigma)
      : prior(prior), sigma(sigma) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const T q_inv[4] = {q[0], -q[1], -q[2], -q[3]};
    T c[3];
    ceres::QuaternionRotatePoint(q_inv, t, c);
    for (int k = 0; k < 3; ++k) residual[k] = (-c[k] - T(prior[k])) / sigma;
    return true;
  }

  Eigen::Vector3d prior;
  double sigma;
};

double PriorRms(const Reconstruction& rec,
                const std::vector<PositionPrior>& priors, int* used) {
  double sum = 0.0;
  int n = 0;
  for (const PositionPrior& prior : priors) {
    const auto it = rec.images.find(prior.frame_index);
    if (it == rec.images.end()) continue;
    const Eigen::Vector3d centre =
        it->second.cam_from_world.Inverse().translation;
    sum += (centre - prior.position).squaredNorm();
    ++n;
  }
  if (used) *used = n;
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

// Into the prior frame: a point maps by the Sim3; a camera's centre maps by
// the Sim3 and its axes rotate (TransformPose).
void TransformToPriorFrame(const Sim3d& prior_from_model, Reconstruction* rec) {
  for (auto& [frame, image] : rec->images) {
    image.cam_from_world =
        prior_from_model.TransformPose(image.cam_from_world.Inverse())
            .Inverse();
  }
  for (ReconstructedPoint& p : rec->points) p.xyz = prior_from_model * p.xyz;
}

// Ceres parameter blocks of one image: quaternion (w, x, y, z) and
// translation of cam_from_world.
struct PoseBlock {
  double q[4];
  double t[3];
};
using PoseBlocks = std::map<int, PoseBlock>;

PoseBlocks PoseBlocksOf(const Reconstruction& rec) {
  PoseBlocks poses;
  for (const auto& [frame, image] : rec.images) {
    const Eigen::Quaterniond& r = image.cam_from_world.rotation;
    const Eigen::Vector3d& t = image.cam_from_world.translation;
    poses[frame] =
        PoseBlock{{r.w(), r.x(), r.y(), r.z()}, {t.x(), t.y(), t.z()}};
  }
  return poses;
}

void SetPoses(const PoseBlocks& poses, Reconstruction* rec) {
  for (auto& [frame, image] : rec->images) {
    const PoseBlock& pose = poses.at(frame);
    image.cam_from_world =
        Rigid3d(Eigen::Quaterniond(pose.q[0], pose.q[1], pose.q[2], pose.q[3]),
                Eigen::Vector3d(pose.t[0], pose.t[1], pose.t[2]));
  }
}

// The problem's residuals: the reprojection of every track element in a posed
// image (intrinsics fixed), and each registered prior pulling its camera's
// centre. The losses are the caller's, so that one instance serves every
// block.
void AddResiduals(const std::vector<PositionPrior>& priors,
                  const PriorBundleOptions& options,
                  ceres::LossFunction* image_loss,
                  ceres::LossFunction* prior_loss, Reconstruction* rec,
                  PoseBlocks* poses, ceres::Problem* problem) {
  for (ReconstructedPoint& point : rec->points) {
    for (const TrackElement& element : point.track) {
      auto it = poses->find(element.frame_index);
      if (it == poses->end()) continue;
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4, 3, 3>(
              new ReprojectionCost(rec->camera, element.xy.cast<double>(),
                                   options.reprojection_sigma_px)),
          image_loss, it->second.q, it->second.t, point.xyz.data());
    }
  }
  for (const PositionPrior& prior : priors) {
    auto it = poses->find(prior.frame_index);
    if (it == poses->end()) continue;
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<CentrePriorCost, 3, 4, 3>(
            new CentrePriorCost(prior.position, prior.sigma_m > 0.0
                                                    ? prior.sigma_m
                                                    : options.prior_sigma_m)),
        prior_loss, it->second.q, it->second.t);
  }
  for (auto& [frame, pose] : *poses) {
    if (problem->HasParameterBlock(pose.q)) {
      problem->SetManifold(pose.q, new ceres::QuaternionManifold());
    }
  }
}

// Solves the prior problem over `rec`'s points and `poses` in place.
ceres::Solver::Summary Solve(const std::vector<PositionPrior>& priors,
                             const PriorBundleOptions& options, int threads,
                             Reconstruction* rec, PoseBlocks* poses) {
  ceres::Problem::Options problem_options;
  // One loss shared by all image residuals; the problem must not delete it
  // once per block.
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::CauchyLoss image_loss(options.reprojection_loss_px /
                               options.reprojection_sigma_px);
  ceres::HuberLoss prior_loss(options.prior_loss_sigmas);
  AddResiduals(priors, options, &image_loss, &prior_loss, rec, poses, &problem);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = threads;
  solver.minimizer_progress_to_stdout = false;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return summary;
}

// Each point's mean reprojection error under the current poses.
void RefreshPointErrors(Reconstruction* rec) {
  for (ReconstructedPoint& point : rec->points) {
    double sum = 0.0;
    int n = 0;
    for (const TrackElement& element : point.track) {
      auto it = rec->images.find(element.frame_index);
      if (it == rec->images.end()) continue;
      ReprojectionCost cost(rec->camera, element.xy.cast<double>(), 1.0);
      const Eigen::Quaterniond& r = it->second.cam_from_world.rotation;
      const double q[4] = {r.w(), r.x(), r.y(), r.z()};
      double residual[2];
      cost(q, it->second.cam_from_world.translation.data(), point.xyz.data(),
           residual);
      sum += std::hypot(residual[0], residual[1]);
      ++n;
    }
    if (n > 0) point.error_px = sum / n;
  }
}

}  // namespace

void PriorBundleOptions::Check() const {
  CheckOption(prior_sigma_m > 0.0, "prior_ba.prior_sigma_m must be > 0");
  CheckOption(prior_loss_sigmas > 0.0,
              "prior_ba.prior_loss_sigmas must be > 0");
  CheckOption(reprojection_loss_px > 0.0,
              "prior_ba.reprojection_loss_px must be > 0");
  CheckOption(reprojection_sigma_px > 0.0,
              "prior_ba.reprojection_sigma_px must be > 0");
  CheckOption(max_iterations >= 1, "prior_ba.max_iterations must be >= 1");
}

PriorBundleResult BundleAdjustWithPriors(
    const Reconstruction& reconstruction,
    const std::vector<PositionPrior>& priors, const Sim3d& prior_from_model,
    const PriorBundleOptions& options, const ThreadPool* pool) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  PriorBundleResult result;
  Reconstruction& rec = result.reconstruction;
  rec = reconstruction;
  TransformToPriorFrame(prior_from_model, &rec);
  result.prior_rms_before_m = PriorRms(rec, priors, &result.priors_used);

  PoseBlocks poses = PoseBlocksOf(rec);
  const int threads = options.num_threads > 0 ? options.num_threads
                      : pool != nullptr       ? pool->num_threads()
                                              : 1;
  const ceres::Solver::Summary summary =
      Solve(priors, options, threads, &rec, &poses);
  SetPoses(poses, &rec);
  RefreshPointErrors(&rec);

  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.iterations = static_cast<int>(summary.iterations.size());
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.prior_rms_after_m = PriorRms(rec, priors, nullptr);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  spdlog::info(
      "prior BA: {} priors, centre RMS {:.3f} -> {:.3f} m, cost {:.4g} -> "
      "{:.4g} ({})",
      result.priors_used, result.prior_rms_before_m, result.prior_rms_after_m,
      result.initial_cost, result.final_cost, summary.BriefReport());
  return result;
}

}  // namespace vl
