#pragma once

#include <vector>

#include <Eigen/Core>

#include "localizer/base/stats.h"
#include "localizer/geometry/tum.h"

namespace vl {

// A pose as a real-time run published it (vl-localize --diagnostics:
// published_t, t, pub_tx..pub_tz; docs/realtime.md).
struct PublishedPose {
  double published_t = 0.0;  // Device-clock seconds from the video start.
  double frame_t = 0.0;      // Seconds: the frame it is the pose of.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // World, metres.
};

struct LiveOptions {
  // Seconds (device time): a published pose older than this does not count
  // as available.
  double max_age_s = 0.5;

  void Check() const;
};

// Real-time accuracy as a user sees it: at every ground-truth time t, the
// latest pose published by t, against the ground truth at t.
struct LiveMetrics {
  // Metres, over the ground-truth times with a published pose.
  SummaryStats position_m;
  // Milliseconds: t minus the published pose's frame time, same times.
  SummaryStats age_ms;
  int gt_frames = 0;  // Ground-truth times scored.
  int with_pose = 0;  // Of them with a published pose (any age).
  // Fraction of the ground-truth times with a published pose younger than
  // max_age_s; 0 without ground truth.
  double availability = 0.0;
};

// Scores `published` (in any order) at the times of `ground_truth`.
LiveMetrics ComputeLiveMetrics(const Trajectory& ground_truth,
                               std::vector<PublishedPose> published,
                               const LiveOptions& options);

}  // namespace vl
