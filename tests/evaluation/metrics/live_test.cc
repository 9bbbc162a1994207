#include "evaluation/metrics/live.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

// Ground truth along x at 1 m/s, sampled every 0.1 s for 2 s.
Trajectory Walk() {
  Trajectory gt;
  for (int i = 0; i <= 20; ++i) {
    StampedPose p;
    p.t = 0.1 * i;
    p.world_from_cam.translation = Eigen::Vector3d(p.t, 0, 0);
    gt.push_back(p);
  }
  return gt;
}

// A pose of the frame at `frame_t`, exact, published at `published_t`.
PublishedPose Exact(double frame_t, double published_t) {
  return {published_t, frame_t, Eigen::Vector3d(frame_t, 0, 0)};
}

TEST(LiveMetricsTest, ScoresTheLatestPublishedPoseAtEachTime) {
  // Frame 0.0 published at 0.25, frame 0.5 at 0.55 (out of order in the
  // list), nothing after: from 0.3 the user sees frame 0.0, from 0.6 frame
  // 0.5, which stays up, ageing, to the end.
  const LiveMetrics live =
      ComputeLiveMetrics(Walk(), {Exact(0.5, 0.55), Exact(0.0, 0.25)}, {});
  EXPECT_EQ(live.gt_frames, 21);
  EXPECT_EQ(live.with_pose, 18);  // 0.3 .. 2.0.
  // Error = distance walked since the frame shown: 0.3..0.5 see frame 0
  // (0.3, 0.4, 0.5 m), 0.6..2.0 see frame 0.5 (0.1 .. 1.5 m).
  EXPECT_NEAR(live.position_m.max, 1.5, 1e-9);
  EXPECT_NEAR(live.age_ms.max, 1500.0, 1e-6);
  // Younger than 0.5 s: 0.3, 0.4 (ages 0.3, 0.4) and 0.6 .. 0.9 (0.1 ..
  // 0.4); 1.0 is exactly 0.5 s old and no longer counts.
  EXPECT_NEAR(live.availability, 6.0 / 21.0, 1e-9);
}

TEST(LiveMetricsTest, NoPublishedPoseIsNoAvailability) {
  const LiveMetrics live = ComputeLiveMetrics(Walk(), {}, {});
  EXPECT_EQ(live.with_pose, 0);
  EXPECT_EQ(live.availability, 0.0);
  EXPECT_EQ(ComputeLiveMetrics({}, {Exact(0, 0)}, {}).availability, 0.0);
  LiveOptions bad;
  bad.max_age_s = 0.0;
  EXPECT_THROW(ComputeLiveMetrics(Walk(), {}, bad), ConfigError);
}

TEST(LiveMetricsTest, APosePublishedLateIsNotSeenBeforeItIsPublished) {
  // Every frame's pose is exact but published 0.3 s late: the live error is
  // the 0.3 m walked meanwhile, although per frame it would be 0.
  std::vector<PublishedPose> published;
  for (int i = 0; i <= 20; ++i) {
    published.push_back(Exact(0.1 * i, 0.1 * i + 0.3 - 1e-6));
  }
  const LiveMetrics live = ComputeLiveMetrics(Walk(), published, {});
  EXPECT_EQ(live.with_pose, 18);
  EXPECT_NEAR(live.position_m.median, 0.3, 1e-9);
  EXPECT_NEAR(live.position_m.max, 0.3, 1e-9);
  EXPECT_NEAR(live.age_ms.median, 300.0, 1e-6);
  EXPECT_NEAR(live.availability, 18.0 / 21.0, 1e-9);
}

}  // namespace
}  // namespace vl
