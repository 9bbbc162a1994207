#include "evaluation/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "localizer/base/error.h"

namespace vl {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Indices of `trajectory` sorted by time.
std::vector<int> TimeOrder(const Trajectory& trajectory) {
  std::vector<int> order(trajectory.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return trajectory[a].t < trajectory[b].t;
  });
  return order;
}

// Position in `order` (sorted by time) of the pose nearest to t; -1 if empty.
int Nearest(const Trajectory& trajectory, const std::vector<int>& order,
            double t) {
  if (order.empty()) return -1;
  auto it = std::lower_bound(
      order.begin(), order.end(), t,
      [&](int index, double value) { return trajectory[index].t < value; });
  int best = static_cast<int>(std::min<std::ptrdiff_t>(
      it - order.begin(), static_cast<std::ptrdiff_t>(order.size()) - 1));
  if (best > 0 && std::abs(trajectory[order[best - 1]].t - t) <=
                      std::abs(trajectory[order[best]].t - t)) {
    --best;
  }
  return best;
}

}  // namespace

void AssociationOptions::Check() const {
  CheckOption(std::isfinite(max_dt_s) && max_dt_s >= 0.0,
              "association max_dt_s must be a finite number >= 0");
}

void ErrorMetricsOptions::Check() const {
  for (double m : position_thresholds_m) {
    CheckOption(std::isfinite(m) && m > 0.0,
                "position thresholds must be positive metres");
  }
  for (const AccuracyBin& bin : bins) {
    CheckOption(bin.position_m > 0.0 && bin.rotation_deg > 0.0,
                "accuracy bins need positive metres and degrees");
  }
}

Association Associate(const Trajectory& ground_truth,
                      const Trajectory& estimate,
                      const AssociationOptions& options) {
  options.Check();
  Association result;
  result.gt_frames = static_cast<int>(ground_truth.size());
  result.estimate_frames = static_cast<int>(estimate.size());
  const std::vector<int> gt_order = TimeOrder(ground_truth);
  const std::vector<int> est_order = TimeOrder(estimate);
  for (int gi : gt_order) {
    const StampedPose& gt = ground_truth[gi];
    const int e = Nearest(estimate, est_order, gt.t);
    if (e < 0) break;
    const int ei = est_order[e];
    const StampedPose& est = estimate[ei];
    if (std::abs(est.t - gt.t) > options.max_dt_s) continue;
    // Mutual nearest: the estimate's nearest ground truth must be this one.
    if (gt_order[Nearest(ground_truth, gt_order, est.t)] != gi) continue;
    PoseError pair;
    pair.t = gt.t;
    pair.gt_index = gi;
    pair.estimate_index = ei;
    pair.gt_position = gt.world_from_cam.translation;
    pair.estimate_position = est.world_from_cam.translation;
    pair.position_m = (pair.gt_position - pair.estimate_position).norm();
    if (gt.has_rotation && est.has_rotation) {
      pair.rotation_deg =
          kRadToDeg * RotationAngle(gt.world_from_cam.rotation,
                                    est.world_from_cam.rotation);
    }
    result.pairs.push_back(pair);
  }
  return result;
}

ErrorMetrics ComputeErrorMetrics(const Association& association,
                                 const ErrorMetricsOptions& options) {
  options.Check();
  ErrorMetrics m;
  m.gt_frames = association.gt_frames;
  m.matched_frames = static_cast<int>(association.pairs.size());
  m.coverage = m.gt_frames > 0
                   ? static_cast<double>(m.matched_frames) / m.gt_frames
                   : 0.0;
  std::vector<double> position, rotation;
  for (const PoseError& p : association.pairs) {
    position.push_back(p.position_m);
    if (!std::isnan(p.rotation_deg)) rotation.push_back(p.rotation_deg);
  }
  m.position_m = Summarize(position);
  m.rotation_deg = Summarize(rotation);
  const double denominator = std::max(1, m.gt_frames);
  for (double threshold : options.position_thresholds_m) {
    const auto n = std::count_if(position.begin(), position.end(),
                                 [&](double e) { return e <= threshold; });
    m.within_m.push_back(m.gt_frames > 0 ? n / denominator : 0.0);
  }
  for (const AccuracyBin& bin : options.bins) {
    const auto n =
        std::count_if(association.pairs.begin(), association.pairs.end(),
                      [&](const PoseError& p) {
                        return p.position_m <= bin.position_m &&
                               (std::isnan(p.rotation_deg) ||
                                p.rotation_deg <= bin.rotation_deg);
                      });
    m.within_bin.push_back(m.gt_frames > 0 ? n / denominator : 0.0);
  }
  return m;
}

std::vector<std::pair<double, double>> ErrorCdf(std::vector<double> errors,
                                                int total) {
  std::sort(errors.begin(), errors.end());
  const double n = std::max<double>(total, errors.size());
  std::vector<std::pair<double, double>> cdf;
  cdf.reserve(errors.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    cdf.emplace_back(errors[i], (i + 1) / n);
  }
  return cdf;
}

}  // namespace vl
