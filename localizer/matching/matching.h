#pragma once

#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "localizer/base/progress.h"
#include "localizer/base/thread_pool.h"
#include "localizer/features/keypoints.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl {

// A correspondence between keypoint index1 of one frame and index2 of another.
struct FeatureMatch {
  int index1 = 0;
  int index2 = 0;
  float distance = 0.0f;  // L2 between descriptors (uint8 units).
};

struct DescriptorMatchOptions {
  double ratio = 0.7;   // Lowe's ratio test: best < ratio * second best.
  int flann_trees = 4;  // Randomised kd-trees in each frame's index (count).
  // Leaves visited per query (count): 32 recalls ~99.5% of the exact
  // ratio-test matches of SIFT (features_matching_benchmark).
  int flann_checks = 32;
  // Seeds the kd-trees' shuffles: the same descriptors and seed give the
  // same index, hence the same matches.
  uint64_t seed = 0;

  void Check() const;
};

// A FLANN kd-tree index over one frame's descriptors, built once and queried
// by many frames (concurrent queries are safe). The descriptors are copied.
class DescriptorIndex {
 public:
  DescriptorIndex(const DescriptorMatrix& descriptors,
                  const DescriptorMatchOptions& options);
  ~DescriptorIndex();
  DescriptorIndex(DescriptorIndex&&) noexcept;
  DescriptorIndex& operator=(DescriptorIndex&&) noexcept;

  int size() const;
  // For each query row, the two nearest rows (index, L2 distance); index -1
  // when the index holds fewer rows.
  void Knn2(const DescriptorMatrix& queries,
            std::vector<Eigen::Vector2i>* indices,
            std::vector<Eigen::Vector2f>* distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Ratio-test matches of `query` (index1) against `train` (index2), sorted by
// ascending distance. A train row matched by several queries keeps only its
// best query, so the matches are one-to-one.
std::vector<FeatureMatch> MatchDescriptors(
    const DescriptorMatrix& query, const DescriptorIndex& train,
    const DescriptorMatchOptions& options);

// The same with exhaustive search (reference for tests and benchmarks).
std::vector<FeatureMatch> MatchDescriptorsBruteForce(
    const DescriptorMatrix& query, const DescriptorMatrix& train, double ratio);

// Where a selected frame lies along the survey: how far apart two frames are
// is measured in video frames, seconds of video or metres of travel.
struct SurveyPlace {
  int frame = 0;     // Video frame index.
  double t_s = 0.0;  // Seconds from the video start.
  // Metres travelled along the route from the survey's start; NaN: unknown.
  double travelled_m = std::numeric_limits<double>::quiet_NaN();
  // Position among the selected frames (0-based, ascending); -1: unknown,
  // and the schedule's neighbour floor does not apply.
  int rank = -1;
};

// Frames `frame_indices` of a video at `fps`, travel unknown (tests, tools
// without the survey's times).
std::vector<SurveyPlace> PlacesAtFrameRate(
    const std::vector<int>& frame_indices, double fps);

// Which frame pairs of a video are matched, and how many matches each keeps.
// The window has up to three limits (a limit <= 0 is not used), each with its
// full-match gap: video frames, seconds, metres of travel. For two selected
// frames:
//   within every used full gap:        all ratio-test matches are kept;
//   within every used window:          the best `budget` by L2 distance, the
//       budget falling linearly from start_budget (just beyond the full gap)
//       to min_budget (at the window's edge), by the limit nearest its edge;
//   beyond some used window:           not matched.
// Nearer frames are thus prioritised; distant pairs keep the model connected
// where near pairs fail, without steering it. Their matches are the least
// accurate: with every match kept up to 30 frames and 1000 falling to 100
// beyond, the default cafe's mapped centres were 4.8 mm off (median), and
// 2.5 mm with every pair beyond 90 frames left out. The reference work's
// window is 300 frames of a walk at 30 fps, so the defaults are its 10 s and
// the 14 m a walker covers in them (90 frames: 3 s, 4.2 m): on a walk both
// agree with 300 frames, and on a drive the metres keep the window to frames
// that still see the same street, where the seconds alone would match frames
// 100 m apart (localizer/tools/builder/README.md, "Distant pairs").
struct WindowSchedule {
  int window = 0;            // Largest gap matched, video frames; 0: unused.
  int full_gap_frames = 90;  // Gaps up to this keep every match, video frames.
  double window_s = 10.0;    // Largest gap matched, seconds; 0: unused.
  double full_gap_s = 3.0;   // Gaps up to this keep every match, seconds.
  // Largest gap matched, metres of travel; 0: unused. Pairs whose travel is
  // unknown are judged by the other limits.
  double window_m = 14.0;
  double full_gap_m = 4.2;  // Gaps up to this keep every match, metres.
  int start_budget = 100;   // Matches kept just beyond the full gap (count).
  int min_budget = 20;      // Matches kept at the window edge (count).
  // A floor under the limits, in selected frames: however far apart the
  // frames lie (a fast drive, a sparse frame step), the full gap reaches each
  // frame's `min_full_neighbours` nearest on each side, and the window (at
  // its edge's min_budget) its `min_neighbours` nearest. Without it, frames
  // more than full_gap_m apart keep start_budget matches at most and frames
  // more than window_m apart none, and such a survey (KITTI 07 at
  // --frame-step 3 or 5) maps in pieces or not at all. Where the limits
  // reach further (a walk: 4.2 m is 9 frames at 30 fps and frame step 10),
  // the floor changes nothing.
  // Counts, 0 <= min_full_neighbours <= min_neighbours.
  int min_full_neighbours = 2;
  int min_neighbours = 5;

  // Keeps only the given limits' windows (the others set to 0), for tools
  // where giving any window flag replaces the default window.
  void UseOnly(bool frames, bool seconds, bool metres);
  // A window shorter than its full gap keeps every match it reaches: clamps
  // each full gap to its window. For tools, once the flags are applied.
  void FitToWindow();
  void Check() const;  // At least one limit must be used.
};

// Matches to keep for a pair of frames: -1 = all, 0 = pair not matched, else
// the count. The neighbour floor applies when both ranks are known.
int MatchBudget(const WindowSchedule& schedule, const SurveyPlace& a,
                const SurveyPlace& b);

// How far into the window a pair lies: its largest gap / window over the
// used limits (1 at the window's edge, above 1 beyond it); 0 when no limit
// can judge the pair.
double WindowReach(const WindowSchedule& schedule, const SurveyPlace& a,
                   const SurveyPlace& b);

struct FramePair {
  int image1 = 0;  // Positions in the frame list, image1 < image2.
  int image2 = 0;
  int budget = -1;  // As MatchBudget.
};

// Pairs of a video-ordered list of frames (ascending) under the schedule,
// nearest first (by the limit nearest its edge).
std::vector<FramePair> SchedulePairs(const std::vector<SurveyPlace>& places,
                                     const WindowSchedule& schedule);
// All pairs, unlimited budget (unordered image sets).
std::vector<FramePair> AllPairs(int num_images);

struct VerifyOptions {
  double inlier_threshold_px = 1.5;  // Sampson distance for RANSAC, pixels.
  double confidence = 0.999;         // RANSAC confidence, in (0, 1).
  // RANSAC iterations (count); 1000 finds pairs with >= 33% inliers at
  // the default confidence, and bounds the cost of pairs that fail.
  int max_iterations = 1000;
  int min_inliers = 15;  // Fewer and the pair is rejected (count).
  int min_matches = 15;  // Fewer and the pair is not tried (count).
  // Under forward motion every epipolar line runs through the focus of
  // expansion, so a wrong match that slides along its line passes the
  // epipolar test. Such a match often triangulates behind a camera: on the
  // default cafe, 9-14% of the inliers of pairs 15-30 selected frames apart
  // did, against 0-1% of pairs up to 9 apart. Inliers whose rays meet at
  // least at this angle must triangulate in front of both cameras; nearly
  // parallel rays (distant points) say nothing about depth and are kept.
  bool check_cheirality = true;
  double cheirality_min_angle_deg = 1.0;  // Ray angle, degrees, >= 0.

  void Check() const;
};

struct TwoViewGeometry {
  bool verified = false;
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();  // x2^T E x1 = 0, normalised.
  Rigid3d cam2_from_cam1;  // Relative pose (unit translation), if verified.
  std::vector<FeatureMatch> inliers;
  int behind_cameras = 0;  // RANSAC inliers dropped by the cheirality test.
};

// Essential-matrix RANSAC (cv::findEssentialMat) with the known intrinsics;
// distortion is removed first; then the cheirality test of VerifyOptions.
// Pure, reentrant and deterministic (OpenCV's RANSAC seeds its generator
// with a constant).
TwoViewGeometry VerifyTwoView(const FrameFeatures& features1,
                              const FrameFeatures& features2,
                              const std::vector<FeatureMatch>& matches,
                              const Camera& camera,
                              const VerifyOptions& options);

struct MatchingOptions {
  DescriptorMatchOptions descriptor;
  WindowSchedule schedule;
  VerifyOptions verify;
  bool unordered = false;  // All pairs (image sets without video order).

  void Check() const;
};

struct PairResult {
  int image1 = 0;  // Positions in the frame list, image1 < image2.
  int image2 = 0;
  std::vector<FeatureMatch> matches;  // After ratio test and budget.
  TwoViewGeometry geometry;           // Inliers of `matches`.
};

struct MatchingResult {
  std::vector<PairResult> pairs;  // Every pair tried, in schedule order.
  int pairs_verified = 0;
  long behind_cameras = 0;  // Inliers dropped by the cheirality test (count).
  double index_s = 0.0;     // Building FLANN indices, wall seconds.
  double match_s = 0.0;   // Descriptor matching, summed over threads, seconds.
  double verify_s = 0.0;  // Geometric verification, summed over threads, s.
  double total_s = 0.0;   // Wall seconds.
};

// Matches the frames (features[i] belongs to places[i], ascending video order
// unless options.unordered) on `pool`: one FLANN index per frame, pairs from
// the schedule, ratio test, budget, essential-matrix verification.
MatchingResult MatchFrames(const std::vector<SurveyPlace>& places,
                           const std::vector<FrameFeatures>& features,
                           const Camera& camera, const MatchingOptions& options,
                           ThreadPool* pool,
                           const ProgressCallback& progress = {});

}  // namespace vl
