#include "localizer/tracking/klt_tracker.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"
#include "tests/localizer/tracking/synthetic_texture.h"

namespace vl {
namespace {

std::vector<TrackedPoint> Grid(int width, int height, int step) {
  std::vector<TrackedPoint> points;
  for (int y = step; y < height - step / 2; y += step) {
    for (int x = step; x < width - step / 2; x += step) {
      TrackedPoint p;
      p.xy = Eigen::Vector2d(x, y);
      p.point_id = static_cast<int64_t>(points.size());
      p.xyz = Eigen::Vector3d(x, y, 1.0);
      p.matched_frame = 7;
      points.push_back(p);
    }
  }
  return points;
}

TEST(TrackerOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(TrackerOptions().Check());
}

TEST(TrackerOptions, RejectsEvenWindow) {
  TrackerOptions options;
  options.window_px = 20;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(TrackPoints, FollowsSubPixelShift) {
  const cv::Mat a = testing::TexturedImage(320, 240, 1);
  const double dx = 3.3, dy = -1.7;
  const cv::Mat b = testing::Shifted(a, dx, dy);
  const std::vector<TrackedPoint> points = Grid(320, 240, 20);
  const TrackResult result = TrackPoints(ToImage(a), ToImage(b), points, {});
  ASSERT_GT(result.points.size(), points.size() * 9 / 10);
  for (const TrackedPoint& p : result.points) {
    const TrackedPoint& start = points[p.point_id];
    EXPECT_NEAR(p.xy.x(), start.xy.x() + dx, 0.2);
    EXPECT_NEAR(p.xy.y(), start.xy.y() + dy, 0.2);
    // The model association travels with the point.
    EXPECT_EQ(p.xyz, start.xyz);
    EXPECT_EQ(p.matched_frame, 7);
  }
}

// A frame's pyramid serves as next frame, then as previous frame, and
// outlives the image it was built from.
TEST(TrackingFrame, ReusedPyramidTracksLikeImages) {
  const cv::Mat a = testing::TexturedImage(320, 240, 3);
  const cv::Mat b = testing::Shifted(a, 2.0, 1.0);
  const cv::Mat c = testing::Shifted(a, 4.0, 2.0);
  const std::vector<TrackedPoint> points = Grid(320, 240, 20);
  TrackingFrame fa, fb, fc;
  {
    Image ia = ToImage(a).Clone(), ib = ToImage(b).Clone();
    fa = TrackingFrame(ia, {});
    fb = TrackingFrame(ib, {});
    fc = TrackingFrame(ToImage(c), {});
  }  // The images are gone; the pyramids own their pixels.
  EXPECT_EQ(fb.width(), 320);
  EXPECT_EQ(fb.height(), 240);
  const TrackResult ab = TrackPoints(fa, fb, points, {});
  const TrackResult bc = TrackPoints(fb, fc, ab.points, {});
  const TrackResult by_images =
      TrackPoints(ToImage(b), ToImage(c), ab.points, {});
  ASSERT_GT(bc.points.size(), points.size() * 8 / 10);
  ASSERT_EQ(bc.points.size(), by_images.points.size());
  for (std::size_t i = 0; i < bc.points.size(); ++i) {
    EXPECT_EQ(bc.points[i].xy, by_images.points[i].xy);
    const TrackedPoint& start = points[bc.points[i].point_id];
    EXPECT_NEAR(bc.points[i].xy.x(), start.xy.x() + 4.0, 0.2);
    EXPECT_NEAR(bc.points[i].xy.y(), start.xy.y() + 2.0, 0.2);
  }
  EXPECT_THROW(TrackPoints(TrackingFrame(), fb, points, {}), ConfigError);
}

TEST(TrackPoints, FollowsRotationAndScale) {
  const cv::Mat a = testing::TexturedImage(320, 240, 2);
  const cv::Point2f centre(160, 120);
  const cv::Mat m = cv::getRotationMatrix2D(centre, 1.0, 1.01);
  cv::Mat b;
  cv::warpAffine(a, b, m, a.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const std::vector<TrackedPoint> points = Grid(320, 240, 20);
  const TrackResult result = TrackPoints(ToImage(a), ToImage(b), points, {});
  int inside = 0;
  for (const TrackedPoint& p : result.points) {
    const TrackedPoint& start = points[p.point_id];
    const double ex = m.at<double>(0, 0) * start.xy.x() +
                      m.at<double>(0, 1) * start.xy.y() + m.at<double>(0, 2);
    const double ey = m.at<double>(1, 0) * start.xy.x() +
                      m.at<double>(1, 1) * start.xy.y() + m.at<double>(1, 2);
    EXPECT_NEAR(p.xy.x(), ex, 0.2);
    EXPECT_NEAR(p.xy.y(), ey, 0.2);
    ++inside;
  }
  EXPECT_GT(inside, static_cast<int>(points.size()) * 3 / 4);
}

TEST(TrackPoints, DropsPointsLeavingTheImage) {
  const cv::Mat a = testing::TexturedImage(320, 240, 3);
  const double dx = 18.0;
  const cv::Mat b = testing::Shifted(a, dx, 0.0);
  const std::vector<TrackedPoint> points = Grid(320, 240, 20);
  const TrackResult result = TrackPoints(ToImage(a), ToImage(b), points, {});
  int leaving = 0;
  for (const TrackedPoint& p : points) {
    if (p.xy.x() + dx > 320 - 1 - TrackerOptions().border_px) ++leaving;
  }
  ASSERT_GT(leaving, 0);
  EXPECT_LE(result.points.size() + leaving, points.size());
  EXPECT_EQ(result.lost + static_cast<int>(result.points.size()),
            static_cast<int>(points.size()));
  for (const TrackedPoint& p : result.points) {
    EXPECT_LT(p.xy.x(), 320 - 1);
    EXPECT_NEAR(p.xy.x(), points[p.point_id].xy.x() + dx, 0.2);
  }
}

TEST(TrackPoints, DropsPointsOnUnrelatedImage) {
  const cv::Mat a = testing::TexturedImage(320, 240, 4);
  const cv::Mat b = testing::TexturedImage(320, 240, 5);
  const std::vector<TrackedPoint> points = Grid(320, 240, 20);
  const TrackResult result = TrackPoints(ToImage(a), ToImage(b), points, {});
  // The forward-backward check rejects nearly all tracks between unrelated
  // images.
  EXPECT_LT(result.points.size(), points.size() / 10);
}

TEST(TrackPoints, EmptySetIsFine) {
  const cv::Mat a = testing::TexturedImage(64, 48, 6);
  const TrackResult result = TrackPoints(ToImage(a), ToImage(a), {}, {});
  EXPECT_TRUE(result.points.empty());
  EXPECT_EQ(result.lost, 0);
}

}  // namespace
}  // namespace vl
