#include "evaluation/metrics/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include "localizer/base/error.h"
#include "localizer/geometry/similarity.h"

namespace vl {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The first index of `stamps` nearest to t, as numpy's argmin(|stamps - t|).
// `sorted`: stamps are non-decreasing, so a binary search finds it.
int NearestStamp(const std::vector<double>& stamps, bool sorted, double t) {
  if (!sorted) {
    int best = 0;
    for (int i = 1; i < static_cast<int>(stamps.size()); ++i) {
      if (std::abs(stamps[i] - t) < std::abs(stamps[best] - t)) best = i;
    }
    return best;
  }
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  int best = static_cast<int>(std::min<std::ptrdiff_t>(
      it - stamps.begin(), static_cast<std::ptrdiff_t>(stamps.size()) - 1));
  if (best > 0 &&
      std::abs(stamps[best - 1] - t) <= std::abs(stamps[best] - t)) {
    --best;
  }
  // Equal stamps: argmin keeps the first.
  while (best > 0 && stamps[best - 1] == stamps[best]) --best;
  return best;
}

std::vector<std::pair<int, int>> MatchByTime(const Trajectory& gt,
                                             const Trajectory& est,
                                             double max_dt_s) {
  // evo starts from the trajectory with fewer poses (the second on a tie).
  const bool gt_short = est.size() > gt.size();
  const Trajectory& shorter = gt_short ? gt : est;
  const Trajectory& longer = gt_short ? est : gt;
  std::vector<double> stamps(longer.size());
  for (std::size_t i = 0; i < longer.size(); ++i) stamps[i] = longer[i].t;
  const bool sorted = std::is_sorted(stamps.begin(), stamps.end());
  std::vector<std::pair<int, int>> pairs;
  if (stamps.empty()) return pairs;
  for (int i = 0; i < static_cast<int>(shorter.size()); ++i) {
    const int j = NearestStamp(stamps, sorted, shorter[i].t);
    if (std::abs(stamps[j] - shorter[i].t) > max_dt_s) continue;
    pairs.emplace_back(gt_short ? i : j, gt_short ? j : i);
  }
  return pairs;
}

std::vector<std::pair<int, int>> MatchByName(const Trajectory& gt,
                                             const Trajectory& est) {
  std::unordered_map<std::string, int> gt_by_name;
  for (int i = 0; i < static_cast<int>(gt.size()); ++i) {
    gt_by_name.emplace(gt[i].name, i);
  }
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(est.size()); ++i) {
    const auto it = gt_by_name.find(est[i].name);
    if (it != gt_by_name.end()) pairs.emplace_back(it->second, i);
  }
  return pairs;
}

// The ground truth at time t: linear in position, slerp in rotation between
// the samples around t (the end samples outside the span). `order` sorts the
// ground truth by time.
Rigid3d InterpolateAt(const Trajectory& gt, const std::vector<int>& order,
                      double t) {
  const auto it = std::lower_bound(
      order.begin(), order.end(), t,
      [&](int index, double value) { return gt[index].t < value; });
  if (it == order.begin()) return gt[order.front()].world_from_cam;
  if (it == order.end()) return gt[order.back()].world_from_cam;
  const StampedPose& a = gt[*(it - 1)];
  const StampedPose& b = gt[*it];
  const double span = b.t - a.t;
  const double f = span > 0.0 ? (t - a.t) / span : 0.0;
  return Interpolate(a.world_from_cam, b.world_from_cam, f);
}

std::vector<PosePair> MakePairs(const Trajectory& gt, const Trajectory& est,
                                const std::vector<std::pair<int, int>>& index,
                                bool interpolate) {
  std::vector<int> order(gt.size());
  std::iota(order.begin(), order.end(), 0);
  if (interpolate) {
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return gt[a].t < gt[b].t; });
  }
  std::vector<PosePair> pairs;
  pairs.reserve(index.size());
  for (const auto& [g, e] : index) {
    PosePair p;
    p.t = est[e].t;
    p.gt_t = interpolate ? est[e].t : gt[g].t;
    p.gt_index = g;
    p.estimate_index = e;
    p.gt =
        interpolate ? InterpolateAt(gt, order, est[e].t) : gt[g].world_from_cam;
    p.estimate = est[e].world_from_cam;
    p.has_rotation = gt[g].has_rotation && est[e].has_rotation;
    pairs.push_back(p);
  }
  return pairs;
}

// Umeyama's fit of the gt centres to the estimate's (the first
// align_first_n pairs), as evo's PosePath3D.align.
std::optional<Sim3d> FitOnPairs(const std::vector<PosePair>& pairs,
                                const TrajectoryEvaluationOptions& options,
                                std::string* why) {
  if (options.align == TrajectoryAlignment::kNone) return Sim3d::Identity();
  const std::size_t n =
      options.align_first_n < 0
          ? pairs.size()
          : std::min<std::size_t>(pairs.size(), options.align_first_n);
  std::vector<Eigen::Vector3d> src, dst;
  for (std::size_t i = 0; i < n; ++i) {
    src.push_back(pairs[i].estimate.translation);
    dst.push_back(pairs[i].gt.translation);
  }
  Sim3Options fit;
  fit.robust = false;  // Umeyama's closed form, as evo.
  fit.estimate_scale = options.align == TrajectoryAlignment::kSim3;
  fit.duplicate_m = 0.0;        // evo allows repeated centres.
  fit.collinear_ratio = 1e-12;  // evo refuses only a rank-deficient fit.
  const Sim3Result result = EstimateSim3(src, dst, fit);
  if (!result.ok()) {
    if (why != nullptr) *why = "cannot align: " + result.message;
    return std::nullopt;
  }
  return result.dst_from_src;
}

// Errors of each pair, after `gt_from_estimate` is applied to the estimate.
void ScorePairs(const Sim3d& gt_from_estimate, std::vector<PosePair>* pairs) {
  // Without an alignment the poses stay as read, bit for bit (TransformPose
  // would renormalise the rotation).
  const bool identity = gt_from_estimate.scale == 1.0 &&
                        gt_from_estimate.rotation.coeffs() ==
                            Eigen::Quaterniond::Identity().coeffs() &&
                        gt_from_estimate.translation == Eigen::Vector3d::Zero();
  for (PosePair& p : *pairs) {
    if (!identity) p.estimate = gt_from_estimate.TransformPose(p.estimate);
    p.position_m = (p.estimate.translation - p.gt.translation).norm();
    p.rotation_deg =
        p.has_rotation
            ? kRadToDeg * RotationAngle(p.gt.rotation, p.estimate.rotation)
            : std::numeric_limits<double>::quiet_NaN();
  }
}

// evo's filters: consecutive index pairs of pose pairs `delta` apart.
std::vector<std::pair<int, int>> DeltaPairs(const std::vector<PosePair>& pairs,
                                            double delta, DeltaUnit unit) {
  std::vector<int> ids;
  const int n = static_cast<int>(pairs.size());
  if (unit == DeltaUnit::kFrames) {
    const int step = static_cast<int>(delta);
    for (int i = 0; i < n; i += step) ids.push_back(i);
  } else {
    // evo's filter_pairs_by_path: travel (or time) accumulated from the last
    // id; an id wherever it reaches delta, starting the count afresh.
    double accumulated = 0.0;
    for (int i = 0; i < n; ++i) {
      const int previous = std::max(0, i - 1);
      accumulated += unit == DeltaUnit::kMetres
                         ? (pairs[i].estimate.translation -
                            pairs[previous].estimate.translation)
                               .norm()
                         : pairs[i].t - pairs[previous].t;
      if (accumulated >= delta) {
        ids.push_back(i);
        accumulated = 0.0;
      }
    }
  }
  std::vector<std::pair<int, int>> result;
  for (std::size_t k = 1; k < ids.size(); ++k) {
    result.emplace_back(ids[k - 1], ids[k]);
  }
  return result;
}

RelativeError OneRelativeError(const std::vector<PosePair>& pairs, int i,
                               int j) {
  RelativeError r;
  r.from = i;
  r.to = j;
  const PosePair& a = pairs[i];
  const PosePair& b = pairs[j];
  if (a.has_rotation && b.has_rotation) {
    // evo's rpe_base: E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j).
    const Rigid3d q_rel = a.gt.Inverse() * b.gt;
    const Rigid3d p_rel = a.estimate.Inverse() * b.estimate;
    const Rigid3d e = q_rel.Inverse() * p_rel;
    r.translation_m = e.translation.norm();
    r.rotation_deg =
        kRadToDeg * RotationAngle(Eigen::Quaterniond::Identity(), e.rotation);
  } else {
    // Without rotations the displacements compare in the world frame.
    r.translation_m = ((b.estimate.translation - a.estimate.translation) -
                       (b.gt.translation - a.gt.translation))
                          .norm();
  }
  for (int k = i + 1; k <= j; ++k) {
    r.gt_path_m +=
        (pairs[k].gt.translation - pairs[k - 1].gt.translation).norm();
  }
  r.dt_s = b.t - a.t;
  return r;
}

// Frame-to-frame change of the error between consecutive pairs no further
// apart than max_gap times their median spacing.
void ComputeJitter(const std::vector<PosePair>& pairs, double max_gap,
                   TrajectoryEvaluation* result) {
  std::vector<double> gaps;
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    gaps.push_back(std::abs(pairs[k].t - pairs[k - 1].t));
  }
  if (gaps.empty()) return;
  const double limit = max_gap * Percentile(gaps, 0.5);
  std::vector<double> metres, degrees;
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    if (gaps[k - 1] > limit) continue;
    const PosePair& a = pairs[k - 1];
    const PosePair& b = pairs[k];
    metres.push_back(((b.estimate.translation - b.gt.translation) -
                      (a.estimate.translation - a.gt.translation))
                         .norm());
    if (a.has_rotation && b.has_rotation) {
      const Eigen::Quaterniond error_a =
          a.gt.rotation.conjugate() * a.estimate.rotation;
      const Eigen::Quaterniond error_b =
          b.gt.rotation.conjugate() * b.estimate.rotation;
      degrees.push_back(kRadToDeg * RotationAngle(error_a, error_b));
    }
  }
  result->jitter_m = Summarize(metres);
  result->jitter_deg = Summarize(degrees);
}

// Coverage and recall over distinct ground-truth poses (a pose paired twice
// counts once, with its best pair).
void ComputeRecall(const ErrorMetricsOptions& options,
                   TrajectoryEvaluation* result) {
  const double n = std::max(1, result->gt_poses);
  std::set<int> paired;
  for (const PosePair& p : result->pairs) paired.insert(p.gt_index);
  result->coverage = result->gt_poses > 0 ? paired.size() / n : 0.0;
  auto fraction = [&](auto within) {
    std::set<int> hits;
    for (const PosePair& p : result->pairs) {
      if (within(p)) hits.insert(p.gt_index);
    }
    return result->gt_poses > 0 ? hits.size() / n : 0.0;
  };
  for (double m : options.position_thresholds_m) {
    result->within_m.push_back(
        fraction([&](const PosePair& p) { return p.position_m <= m; }));
  }
  for (const AccuracyBin& bin : options.bins) {
    result->within_bin.push_back(fraction([&](const PosePair& p) {
      return p.position_m <= bin.position_m &&
             (std::isnan(p.rotation_deg) || p.rotation_deg <= bin.rotation_deg);
    }));
  }
}

}  // namespace

void TrajectoryEvaluationOptions::Check() const {
  CheckOption(std::isfinite(max_dt_s) && max_dt_s >= 0.0,
              "max_dt_s must be a finite number >= 0");
  CheckOption(align_first_n == -1 || align_first_n >= 3,
              "align_first_n must be -1 (all pairs) or at least 3");
  CheckOption(std::isfinite(delta) && delta > 0.0, "delta must be positive");
  CheckOption(delta_unit != DeltaUnit::kFrames || delta == std::floor(delta),
              "delta must be a whole number of frames");
  CheckOption(std::isfinite(jitter_max_gap) && jitter_max_gap >= 1.0,
              "jitter_max_gap must be at least 1");
  recall.Check();
}

std::vector<std::pair<int, int>> MatchPoses(
    const Trajectory& ground_truth, const Trajectory& estimate,
    const TrajectoryEvaluationOptions& options) {
  options.Check();
  switch (options.key) {
    case PoseKey::kTime:
      return MatchByTime(ground_truth, estimate, options.max_dt_s);
    case PoseKey::kName:
      return MatchByName(ground_truth, estimate);
    case PoseKey::kIndex:
      break;
  }
  if (ground_truth.size() != estimate.size()) {
    throw ConfigError(
        "pairing by line needs as many poses in the estimate (" +
        std::to_string(estimate.size()) + ") as in the ground truth (" +
        std::to_string(ground_truth.size()) + "); give times to pair by time");
  }
  std::vector<std::pair<int, int>> pairs(ground_truth.size());
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) pairs[i] = {i, i};
  return pairs;
}

std::optional<Sim3d> FitAlignment(const Trajectory& ground_truth,
                                  const Trajectory& estimate,
                                  const TrajectoryEvaluationOptions& options,
                                  std::string* why) {
  return FitOnPairs(MakePairs(ground_truth, estimate,
                              MatchPoses(ground_truth, estimate, options),
                              options.interpolate),
                    options, why);
}

RelativeErrorSummary RelativePoseErrors(const std::vector<PosePair>& pairs,
                                        double delta, DeltaUnit delta_unit) {
  RelativeErrorSummary summary;
  std::vector<double> translation, rotation;
  // Sums of errors and of the travel and time they span, for drift rates.
  double t_sum = 0.0, t_path = 0.0, t_time = 0.0;
  double r_sum = 0.0, r_path = 0.0, r_time = 0.0;
  for (const auto& [i, j] : DeltaPairs(pairs, delta, delta_unit)) {
    const RelativeError r = OneRelativeError(pairs, i, j);
    translation.push_back(r.translation_m);
    t_sum += r.translation_m;
    t_path += r.gt_path_m;
    t_time += std::abs(r.dt_s);
    if (!std::isnan(r.rotation_deg)) {
      rotation.push_back(r.rotation_deg);
      r_sum += r.rotation_deg;
      r_path += r.gt_path_m;
      r_time += std::abs(r.dt_s);
    }
    summary.errors.push_back(r);
  }
  summary.translation_m = Summarize(translation);
  summary.rotation_deg = Summarize(rotation);
  summary.translation_per_m = t_path > 0.0 ? t_sum / t_path : 0.0;
  summary.translation_per_s = t_time > 0.0 ? t_sum / t_time : 0.0;
  summary.rotation_deg_per_m = r_path > 0.0 ? r_sum / r_path : 0.0;
  summary.rotation_deg_per_s = r_time > 0.0 ? r_sum / r_time : 0.0;
  return summary;
}

TrajectoryEvaluation EvaluateTrajectory(
    const Trajectory& ground_truth, const Trajectory& estimate,
    const TrajectoryEvaluationOptions& options,
    const std::optional<Sim3d>& alignment) {
  options.Check();
  TrajectoryEvaluation result;
  result.gt_poses = static_cast<int>(ground_truth.size());
  result.estimate_poses = static_cast<int>(estimate.size());
  result.align = options.align;
  result.pairs = MakePairs(ground_truth, estimate,
                           MatchPoses(ground_truth, estimate, options),
                           options.interpolate);
  if (result.pairs.empty()) {
    result.status = TrajectoryEvaluation::Status::kNoPairs;
    result.message = "no estimated pose pairs with the ground truth";
    ComputeRecall(options.recall, &result);
    return result;
  }
  std::string why;
  const std::optional<Sim3d> fitted =
      alignment ? alignment : FitOnPairs(result.pairs, options, &why);
  if (!fitted) {
    result.status = TrajectoryEvaluation::Status::kAlignmentFailed;
    result.message = why;
    return result;
  }
  result.gt_from_estimate = *fitted;
  result.rpe =
      RelativePoseErrors(result.pairs, options.delta, options.delta_unit);
  ScorePairs(result.gt_from_estimate, &result.pairs);
  if (result.align == TrajectoryAlignment::kSim3) {
    result.rpe_aligned =
        RelativePoseErrors(result.pairs, options.delta, options.delta_unit);
  }
  std::vector<double> position, rotation;
  for (const PosePair& p : result.pairs) {
    position.push_back(p.position_m);
    if (!std::isnan(p.rotation_deg)) rotation.push_back(p.rotation_deg);
  }
  result.ape_m = Summarize(position);
  result.ape_rotation_deg = Summarize(rotation);
  ComputeJitter(result.pairs, options.jitter_max_gap, &result);
  ComputeRecall(options.recall, &result);
  return result;
}

}  // namespace vl
