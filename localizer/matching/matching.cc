#include "localizer/matching/matching.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>

#include <spdlog/spdlog.h>
#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/flann.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {
namespace {

using Clock = std::chrono::steady_clock;

// Whether the match (undistorted pixels) triangulates in front of both
// cameras; true when its rays meet at less than acos(min_cos_angle), where
// depth is undetermined. Midpoint of the closest points of the two rays.
bool InFrontOfBoth(const cv::Point2d& x1, const cv::Point2d& x2,
                   const Camera& camera, const Rigid3d& cam2_from_cam1,
                   double min_cos_angle) {
  const Eigen::Vector3d d1((x1.x - camera.cx) / camera.fx,
                           (x1.y - camera.cy) / camera.fy, 1.0);
  const Eigen::Vector3d d2_cam2((x2.x - camera.cx) / camera.fx,
                                (x2.y - camera.cy) / camera.fy, 1.0);
  const Eigen::Quaterniond cam1_from_cam2 = cam2_from_cam1.rotation.conjugate();
  const Eigen::Vector3d d2 = cam1_from_cam2 * d2_cam2;
  if (d1.normalized().dot(d2.normalized()) > min_cos_angle) return true;
  // Camera 2's centre in camera 1; solve s * d1 - r * d2 = c2 for the depths.
  const Eigen::Vector3d c2 = -(cam1_from_cam2 * cam2_from_cam1.translation);
  Eigen::Matrix<double, 3, 2> A;
  A << d1, -d2;
  const Eigen::Vector2d depths = A.colPivHouseholderQr().solve(c2);
  // d1 and d2_cam2 have unit z, so s and r are the depths along each axis.
  return depths(0) > 0.0 && depths(1) > 0.0;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Keeps, for every train row matched several times, only its best query, then
// sorts by distance.
std::vector<FeatureMatch> OneToOne(std::vector<FeatureMatch> matches,
                                   int train_size) {
  std::vector<int> best(train_size, -1);
  for (int m = 0; m < static_cast<int>(matches.size()); ++m) {
    int& b = best[matches[m].index2];
    if (b < 0 || matches[m].distance < matches[b].distance) b = m;
  }
  std::vector<FeatureMatch> kept;
  kept.reserve(matches.size());
  for (int m = 0; m < static_cast<int>(matches.size()); ++m) {
    if (best[matches[m].index2] == m) kept.push_back(matches[m]);
  }
  std::sort(kept.begin(), kept.end(),
            [](const FeatureMatch& a, const FeatureMatch& b) {
              return a.distance < b.distance ||
                     (a.distance == b.distance && a.index1 < b.index1);
            });
  return kept;
}

}  // namespace

void DescriptorMatchOptions::Check() const {
  CheckOption(ratio > 0.0 && ratio <= 1.0, "matching.ratio must be in (0, 1]");
  CheckOption(flann_trees >= 1, "matching.flann_trees must be >= 1");
  CheckOption(flann_checks >= 1, "matching.flann_checks must be >= 1");
}

struct DescriptorIndex::Impl {
  DescriptorMatrix descriptors;  // FLANN keeps a pointer into this copy.
  std::unique_ptr<cvflann::KDTreeIndex<cvflann::L2<unsigned char>>> index;
  int checks = 64;
};

DescriptorIndex::DescriptorIndex(const DescriptorMatrix& descriptors,
                                 const DescriptorMatchOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Check();
  impl_->descriptors = descriptors;
  impl_->checks = options.flann_checks;
  // FLANN's kd-tree needs at least two points to split.
  if (descriptors.rows() >= 2) {
    // OpenCV's copy of FLANN, seeded: libflann 1.9 seeds its shuffles from
    // std::random_device, so two builds of one survey matched differently.
    ScopedOpenCvRng rng(options.seed);
    cvflann::Matrix<unsigned char> data(impl_->descriptors.data(),
                                        static_cast<size_t>(descriptors.rows()),
                                        kDescriptorDim);
    impl_->index =
        std::make_unique<cvflann::KDTreeIndex<cvflann::L2<unsigned char>>>(
            data, cvflann::KDTreeIndexParams(options.flann_trees));
    impl_->index->buildIndex();
  }
}

DescriptorIndex::~DescriptorIndex() = default;
DescriptorIndex::DescriptorIndex(DescriptorIndex&&) noexcept = default;
DescriptorIndex& DescriptorIndex::operator=(DescriptorIndex&&) noexcept =
    default;

int DescriptorIndex::size() const {
  return static_cast<int>(impl_->descriptors.rows());
}

void DescriptorIndex::Knn2(const DescriptorMatrix& queries,
                           std::vector<Eigen::Vector2i>* indices,
                           std::vector<Eigen::Vector2f>* distances) const {
  const size_t n = static_cast<size_t>(queries.rows());
  indices->assign(n, Eigen::Vector2i(-1, -1));
  distances->assign(
      n, Eigen::Vector2f::Constant(std::numeric_limits<float>::infinity()));
  if (n == 0 || size() == 0) return;
  if (!impl_->index) {
    // One row: it is every query's nearest neighbour.
    for (size_t q = 0; q < n; ++q) {
      const Eigen::VectorXf d = queries.row(q).cast<float>() -
                                impl_->descriptors.row(0).cast<float>();
      (*indices)[q] = Eigen::Vector2i(0, -1);
      (*distances)[q].x() = d.norm();
    }
    return;
  }
  std::vector<int> idx(n * 2);
  std::vector<float> dist(n * 2);
  const cvflann::Matrix<unsigned char> query_matrix(
      const_cast<unsigned char*>(queries.data()), n, kDescriptorDim);
  cvflann::Matrix<int> idx_matrix(idx.data(), n, 2);
  cvflann::Matrix<float> dist_matrix(dist.data(), n, 2);
  // Parallelism comes from vl's pool, across frames.
  impl_->index->knnSearch(query_matrix, idx_matrix, dist_matrix, 2,
                          cvflann::SearchParams(impl_->checks));
  for (size_t q = 0; q < n; ++q) {
    for (int k = 0; k < 2; ++k) {
      // FLANN's L2 is the squared distance.
      (*indices)[q][k] = idx[q * 2 + k];
      (*distances)[q][k] = std::sqrt(dist[q * 2 + k]);
    }
  }
}

std::vector<FeatureMatch> MatchDescriptors(
    const DescriptorMatrix& query, const DescriptorIndex& train,
    const DescriptorMatchOptions& options) {
  std::vector<Eigen::Vector2i> indices;
  std::vector<Eigen::Vector2f> distances;
  train.Knn2(query, &indices, &distances);
  std::vector<FeatureMatch> matches;
  for (size_t q = 0; q < indices.size(); ++q) {
    if (indices[q][0] < 0) continue;
    // A lone train row has no second neighbour: there is no ratio to test.
    if (indices[q][1] < 0) continue;
    if (distances[q][0] < options.ratio * distances[q][1]) {
      matches.push_back({static_cast<int>(q), indices[q][0], distances[q][0]});
    }
  }
  return OneToOne(std::move(matches), train.size());
}

std::vector<FeatureMatch> MatchDescriptorsBruteForce(
    const DescriptorMatrix& query, const DescriptorMatrix& train,
    double ratio) {
  const Eigen::MatrixXf q = query.cast<float>();
  const Eigen::MatrixXf t = train.cast<float>();
  std::vector<FeatureMatch> matches;
  if (t.rows() < 2) return matches;
  const Eigen::VectorXf q2 = q.rowwise().squaredNorm();
  const Eigen::VectorXf t2 = t.rowwise().squaredNorm();
  const Eigen::MatrixXf cross = q * t.transpose();
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    float best = std::numeric_limits<float>::infinity(), second = best;
    int best_j = -1;
    for (Eigen::Index j = 0; j < t.rows(); ++j) {
      const float d2 = std::max(0.0f, q2[i] + t2[j] - 2.0f * cross(i, j));
      if (d2 < best) {
        second = best;
        best = d2;
        best_j = static_cast<int>(j);
      } else if (d2 < second) {
        second = d2;
      }
    }
    if (std::sqrt(best) < ratio * std::sqrt(second)) {
      matches.push_back({static_cast<int>(i), best_j, std::sqrt(best)});
    }
  }
  return OneToOne(std::move(matches), static_cast<int>(t.rows()));
}

std::vector<SurveyPlace> PlacesAtFrameRate(
    const std::vector<int>& frame_indices, double fps) {
  CheckOption(fps > 0.0, "matching: the frame rate must be > 0");
  std::vector<SurveyPlace> places;
  places.reserve(frame_indices.size());
  for (int frame : frame_indices) {
    SurveyPlace place{frame, frame / fps};
    place.rank = static_cast<int>(places.size());
    places.push_back(place);
  }
  return places;
}

void WindowSchedule::UseOnly(bool frames, bool seconds, bool metres) {
  if (!frames) window = 0;
  if (!seconds) window_s = 0.0;
  if (!metres) window_m = 0.0;
}

void WindowSchedule::FitToWindow() {
  if (window > 0) full_gap_frames = std::min(full_gap_frames, window);
  if (window_s > 0.0) full_gap_s = std::min(full_gap_s, window_s);
  if (window_m > 0.0) full_gap_m = std::min(full_gap_m, window_m);
}

void WindowSchedule::Check() const {
  CheckOption(window >= 0 && window_s >= 0.0 && window_m >= 0.0,
              "matching: window limits must be >= 0 (0: unused)");
  CheckOption(window > 0 || window_s > 0.0 || window_m > 0.0,
              "matching: the window needs a limit in video frames, seconds "
              "or metres");
  CheckOption(
      window == 0 || (full_gap_frames >= 0 && full_gap_frames <= window),
      "matching.full_gap_frames must be in [0, window]");
  CheckOption(window_s == 0.0 || (full_gap_s >= 0.0 && full_gap_s <= window_s),
              "matching.full_gap_s must be in [0, window_s]");
  CheckOption(window_m == 0.0 || (full_gap_m >= 0.0 && full_gap_m <= window_m),
              "matching.full_gap_m must be in [0, window_m]");
  CheckOption(min_budget >= 1, "matching.min_budget must be >= 1");
  CheckOption(start_budget >= min_budget,
              "matching.start_budget must be >= min_budget");
  CheckOption(min_full_neighbours >= 0 && min_neighbours >= min_full_neighbours,
              "matching: need 0 <= min_full_neighbours <= min_neighbours");
}

namespace {

// One limit's verdict on a gap: unused (no window, or the gap unknown),
// beyond its window, within its full gap, or `fraction` of the way from the
// full gap to the window's edge.
struct GapVerdict {
  bool used = false;
  bool beyond = false;
  bool full = false;
  double fraction = 0.0;  // 0 just beyond the full gap, 1 at the edge.
  double reach = 0.0;     // gap / window, for ordering pairs.
};

GapVerdict JudgeGap(double gap, double window, double full, bool whole_frames) {
  GapVerdict v;
  if (window <= 0.0 || !std::isfinite(gap)) return v;
  v.used = true;
  v.reach = gap / window;
  if (gap > window) {
    v.beyond = true;
  } else if (gap <= full) {
    v.full = true;
  } else if (whole_frames) {
    // The first whole frame past the full gap gets start_budget.
    const double span = window - full;
    v.fraction = span <= 1.0 ? 1.0 : (gap - full - 1.0) / (span - 1.0);
  } else {
    v.fraction = (gap - full) / (window - full);
  }
  return v;
}

// The verdicts of the frames, seconds and metres limits on a pair.
std::array<GapVerdict, 3> JudgeGaps(const WindowSchedule& schedule,
                                    const SurveyPlace& a,
                                    const SurveyPlace& b) {
  return {JudgeGap(std::abs(b.frame - a.frame), schedule.window,
                   schedule.full_gap_frames, true),
          JudgeGap(std::abs(b.t_s - a.t_s), schedule.window_s,
                   schedule.full_gap_s, false),
          JudgeGap(std::abs(b.travelled_m - a.travelled_m), schedule.window_m,
                   schedule.full_gap_m, false)};
}

// The pair's verdict under every limit, and the budget they give.
struct PairVerdict {
  int budget = 0;
  double reach = 0.0;  // The largest gap / window of the used limits.
};

// The verdict of the window's limits alone.
PairVerdict JudgeLimits(const WindowSchedule& schedule, const SurveyPlace& a,
                        const SurveyPlace& b) {
  const std::array<GapVerdict, 3> verdicts = JudgeGaps(schedule, a, b);
  PairVerdict pair;
  bool used = false, full = true;
  double fraction = 0.0;
  for (const GapVerdict& v : verdicts) {
    if (!v.used) continue;
    if (v.beyond) return pair;
    used = true;
    full = full && v.full;
    if (!v.full) fraction = std::max(fraction, v.fraction);
    pair.reach = std::max(pair.reach, v.reach);
  }
  // No limit that can judge the pair (travel unknown, metres only): not
  // matched, rather than matched without limit.
  if (!used) return pair;
  pair.budget =
      full ? -1
           : static_cast<int>(std::lround(
                 schedule.start_budget +
                 fraction * (schedule.min_budget - schedule.start_budget)));
  return pair;
}

// The pair's budget raised to the neighbour floor (WindowSchedule).
int ApplyNeighbourFloor(const WindowSchedule& schedule, const SurveyPlace& a,
                        const SurveyPlace& b, int budget) {
  if (a.rank < 0 || b.rank < 0 || budget < 0) return budget;
  const int neighbours = std::abs(b.rank - a.rank);
  if (neighbours <= schedule.min_full_neighbours) return -1;
  if (neighbours <= schedule.min_neighbours && budget == 0) {
    return schedule.min_budget;
  }
  return budget;
}

PairVerdict JudgePair(const WindowSchedule& schedule, const SurveyPlace& a,
                      const SurveyPlace& b) {
  PairVerdict pair = JudgeLimits(schedule, a, b);
  const int limits_budget = pair.budget;
  pair.budget = ApplyNeighbourFloor(schedule, a, b, limits_budget);
  // A pair the floor brings back from beyond the window sorts by its reach.
  if (limits_budget == 0 && pair.budget != 0) {
    pair.reach = WindowReach(schedule, a, b);
  }
  return pair;
}

}  // namespace

int MatchBudget(const WindowSchedule& schedule, const SurveyPlace& a,
                const SurveyPlace& b) {
  return JudgePair(schedule, a, b).budget;
}

double WindowReach(const WindowSchedule& schedule, const SurveyPlace& a,
                   const SurveyPlace& b) {
  const std::array<GapVerdict, 3> verdicts = JudgeGaps(schedule, a, b);
  double reach = 0.0;
  for (const GapVerdict& v : verdicts) {
    if (v.used) reach = std::max(reach, v.reach);
  }
  return reach;
}

std::vector<FramePair> SchedulePairs(const std::vector<SurveyPlace>& places,
                                     const WindowSchedule& schedule) {
  schedule.Check();
  for (size_t i = 1; i < places.size(); ++i) {
    CheckOption(
        places[i].frame > places[i - 1].frame,
        "matching: frame indices must be strictly ascending in video mode");
  }
  std::vector<std::pair<double, FramePair>> by_reach;
  const int n = static_cast<int>(places.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const PairVerdict verdict = JudgePair(schedule, places[i], places[j]);
      if (verdict.budget == 0) continue;
      by_reach.push_back({verdict.reach, FramePair{i, j, verdict.budget}});
    }
  }
  std::stable_sort(
      by_reach.begin(), by_reach.end(),
      [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<FramePair> pairs;
  pairs.reserve(by_reach.size());
  for (const auto& [reach, pair] : by_reach) pairs.push_back(pair);
  return pairs;
}

std::vector<FramePair> AllPairs(int num_images) {
  std::vector<FramePair> pairs;
  for (int i = 0; i < num_images; ++i) {
    for (int j = i + 1; j < num_images; ++j) pairs.push_back({i, j, -1});
  }
  return pairs;
}

void VerifyOptions::Check() const {
  CheckOption(inlier_threshold_px > 0.0,
              "verify.inlier_threshold_px must be > 0");
  CheckOption(confidence > 0.0 && confidence < 1.0,
              "verify.confidence must be in (0, 1)");
  CheckOption(max_iterations >= 1, "verify.max_iterations must be >= 1");
  CheckOption(min_inliers >= 5,
              "verify.min_inliers must be >= 5 (five-point solver)");
  CheckOption(min_matches >= min_inliers,
              "verify.min_matches must be >= min_inliers");
  CheckOption(cheirality_min_angle_deg >= 0.0 && cheirality_min_angle_deg < 90,
              "verify.cheirality_min_angle_deg must be in [0, 90)");
}

TwoViewGeometry VerifyTwoView(const FrameFeatures& features1,
                              const FrameFeatures& features2,
                              const std::vector<FeatureMatch>& matches,
                              const Camera& camera,
                              const VerifyOptions& options) {
  options.Check();
  TwoViewGeometry result;
  if (static_cast<int>(matches.size()) < options.min_matches) return result;
  std::vector<cv::Point2d> p1, p2;
  p1.reserve(matches.size());
  p2.reserve(matches.size());
  for (const FeatureMatch& m : matches) {
    const Eigen::Vector2f& a = features1.keypoints.at(m.index1).xy;
    const Eigen::Vector2f& b = features2.keypoints.at(m.index2).xy;
    p1.emplace_back(a.x(), a.y());
    p2.emplace_back(b.x(), b.y());
  }
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0,
                      1);
  const std::vector<double> dist = camera.DistortionCoefficients();
  // Back to pixels of the same K without distortion, so the threshold stays
  // in pixels.
  for (std::vector<cv::Point2d>* p : {&p1, &p2}) {
    if (camera.model == Camera::Model::kFisheye) {
      cv::fisheye::undistortPoints(std::vector<cv::Point2d>(*p), *p, K, dist,
                                   cv::noArray(), K);
    } else if (camera.model == Camera::Model::kOpenCV) {
      cv::undistortPoints(std::vector<cv::Point2d>(*p), *p, K, dist,
                          cv::noArray(), K);
    }
  }
  // OpenCV's RANSAC seeds its own generator with a constant, so this is
  // deterministic.
  cv::Mat mask;
  const cv::Mat E = cv::findEssentialMat(
      p1, p2, K, cv::RANSAC, options.confidence, options.inlier_threshold_px,
      options.max_iterations, mask);
  if (E.rows < 3 || E.cols != 3 || mask.empty()) return result;
  const cv::Mat E1 = E.rowRange(0, 3).clone();
  cv::Mat R, t;
  cv::Mat pose_mask = mask.clone();
  const int in_front = cv::recoverPose(E1, p1, p2, K, R, t, pose_mask);
  Eigen::Matrix3d R_eigen;
  Eigen::Vector3d t_eigen;
  cv::cv2eigen(R, R_eigen);
  cv::cv2eigen(t, t_eigen);
  const Rigid3d cam2_from_cam1(R_eigen, t_eigen);
  const double min_cos_angle =
      std::cos(options.cheirality_min_angle_deg * std::numbers::pi / 180.0);
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!mask.at<uint8_t>(static_cast<int>(i))) continue;
    if (options.check_cheirality &&
        !InFrontOfBoth(p1[i], p2[i], camera, cam2_from_cam1, min_cos_angle)) {
      ++result.behind_cameras;
      continue;
    }
    result.inliers.push_back(matches[i]);
  }
  if (static_cast<int>(result.inliers.size()) < options.min_inliers ||
      in_front < options.min_inliers) {
    result.inliers.clear();
    return result;
  }
  cv::cv2eigen(E1, result.E);
  result.cam2_from_cam1 = cam2_from_cam1;
  result.verified = true;
  return result;
}

void MatchingOptions::Check() const {
  descriptor.Check();
  schedule.Check();
  verify.Check();
}

MatchingResult MatchFrames(const std::vector<SurveyPlace>& places,
                           const std::vector<FrameFeatures>& features,
                           const Camera& camera, const MatchingOptions& options,
                           ThreadPool* pool, const ProgressCallback& progress) {
  options.Check();
  CheckOption(places.size() == features.size(),
              "matching: one FrameFeatures per frame is required");
  const Clock::time_point start = Clock::now();
  MatchingResult result;
  const std::vector<FramePair> pairs =
      options.unordered ? AllPairs(static_cast<int>(features.size()))
                        : SchedulePairs(places, options.schedule);
  auto parallel_for = [pool](size_t n,
                             const std::function<void(size_t)>& body) {
    if (pool != nullptr) {
      pool->ParallelFor(0, n, body);
    } else {
      for (size_t i = 0; i < n; ++i) body(i);
    }
  };

  // Only frames that are the train side of some pair need an index.
  std::vector<char> needs_index(features.size(), 0);
  for (const FramePair& p : pairs) needs_index[p.image2] = 1;
  std::vector<std::unique_ptr<DescriptorIndex>> indices(features.size());
  parallel_for(features.size(), [&](size_t i) {
    if (needs_index[i]) {
      indices[i] = std::make_unique<DescriptorIndex>(features[i].descriptors,
                                                     options.descriptor);
    }
  });
  result.index_s = SecondsSince(start);

  result.pairs.resize(pairs.size());
  std::atomic<long long> match_ns{0}, verify_ns{0};
  std::atomic<long> done{0};
  ProgressMeter meter("match pairs", static_cast<long>(pairs.size()), progress);
  std::mutex meter_mutex;
  parallel_for(pairs.size(), [&](size_t k) {
    const FramePair& pair = pairs[k];
    PairResult& out = result.pairs[k];
    out.image1 = pair.image1;
    out.image2 = pair.image2;
    const Clock::time_point t0 = Clock::now();
    out.matches = MatchDescriptors(features[pair.image1].descriptors,
                                   *indices[pair.image2], options.descriptor);
    if (pair.budget >= 0 &&
        static_cast<int>(out.matches.size()) > pair.budget) {
      out.matches.resize(pair.budget);  // Sorted by distance: the best stay.
    }
    const Clock::time_point t1 = Clock::now();
    out.geometry = VerifyTwoView(features[pair.image1], features[pair.image2],
                                 out.matches, camera, options.verify);
    const Clock::time_point t2 = Clock::now();
    match_ns +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
    verify_ns +=
        std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t1).count();
    const long n = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(meter_mutex);
      meter.Update(n);
    }
  });
  for (const PairResult& p : result.pairs) {
    result.pairs_verified += p.geometry.verified;
    result.behind_cameras += p.geometry.behind_cameras;
  }
  result.match_s = match_ns.load() * 1e-9;
  result.verify_s = verify_ns.load() * 1e-9;
  result.total_s = SecondsSince(start);
  spdlog::info(
      "matching: {} frames, {} pairs tried, {} verified ({} inliers behind a "
      "camera dropped) in {:.1f} s",
      features.size(), pairs.size(), result.pairs_verified,
      result.behind_cameras, result.total_s);
  return result;
}

}  // namespace vl
