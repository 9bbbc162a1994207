#include "localizer/features/sift.h"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"
#include "tests/localizer/features/textured_image.h"

namespace vl {
namespace {

// Nearest keypoint distance from `p` among `set`, pixels (brute force).
double NearestDistance(const Keypoint& p, const FrameFeatures& set) {
  double best = 1e9;
  for (const Keypoint& q : set.keypoints)
    best = std::min(best, double((p.xy - q.xy).norm()));
  return best;
}

// Fraction of `a`'s keypoints that have a keypoint of `b` within `radius`.
double Agreement(const FrameFeatures& a, const FrameFeatures& b,
                 double radius) {
  if (a.keypoints.empty()) return 0.0;
  int close = 0;
  for (const Keypoint& p : a.keypoints)
    close += NearestDistance(p, b) <= radius;
  return static_cast<double>(close) / a.keypoints.size();
}

// Pairs of keypoints that are the same detection twice: same place, size and
// orientation.
int Duplicates(const FrameFeatures& f) {
  int count = 0;
  for (size_t i = 0; i < f.keypoints.size(); ++i) {
    for (size_t j = i + 1; j < f.keypoints.size(); ++j) {
      const Keypoint& a = f.keypoints[i];
      const Keypoint& b = f.keypoints[j];
      if ((a.xy - b.xy).norm() < 0.05f &&
          std::abs(a.scale - b.scale) < 0.05f * a.scale &&
          std::abs(a.angle - b.angle) < 1.0f) {
        ++count;
      }
    }
  }
  return count;
}

TEST(SiftOptions, DefaultsAreValid) { EXPECT_NO_THROW(SiftOptions().Check()); }

TEST(SiftOptions, RejectsBadValues) {
  SiftOptions o;
  o.tile_size_px = 32;
  EXPECT_THROW(o.Check(), ConfigError);
  o = SiftOptions();
  o.tile_size_px = 256;
  o.tile_overlap_px = 300;
  EXPECT_THROW(o.Check(), ConfigError);
  o = SiftOptions();
  o.contrast_threshold = 0.0;
  EXPECT_THROW(o.Check(), ConfigError);
  o = SiftOptions();
  o.max_features = -1;
  EXPECT_THROW(o.Check(), ConfigError);
}

TEST(Sift, OutputIsConsistentAndSortedByResponse) {
  const Image image = testing::TexturedImage(400, 300, 1);
  SiftOptions o;
  o.max_features = 300;
  const FrameFeatures f = ExtractSift(image, o);
  ASSERT_EQ(f.keypoints.size(), 300u);
  EXPECT_EQ(f.descriptors.rows(), 300);
  for (size_t i = 1; i < f.keypoints.size(); ++i) {
    EXPECT_GE(f.keypoints[i - 1].response, f.keypoints[i].response);
  }
  // Descriptors are not all zero.
  EXPECT_GT(f.descriptors.cast<int>().sum(), 0);
}

TEST(Sift, TiledAgreesWithWholeFrameWithoutDuplicates) {
  const Image image = testing::TexturedImage(640, 480, 2);
  SiftOptions whole;
  whole.max_features = 0;
  SiftOptions tiled = whole;
  tiled.tile_size_px = 200;
  tiled.tile_overlap_px = 48;
  ThreadPool pool(2);
  const FrameFeatures a = ExtractSift(image, whole);
  const FrameFeatures b = ExtractSift(image, tiled, &pool);
  ASSERT_GT(a.keypoints.size(), 1000u);
  EXPECT_NEAR(static_cast<double>(b.keypoints.size()) / a.keypoints.size(), 1.0,
              0.05);
  EXPECT_GT(Agreement(a, b, 1.0), 0.95);
  EXPECT_GT(Agreement(b, a, 1.0), 0.95);
  EXPECT_EQ(Duplicates(b), Duplicates(a));
}

TEST(Sift, TilesWithoutOverlapLoseBorderKeypoints) {
  // The check above must be able to fail: without context around the cores,
  // keypoints near tile borders are lost.
  const Image image = testing::TexturedImage(640, 480, 2);
  SiftOptions whole;
  whole.max_features = 0;
  SiftOptions tiled = whole;
  tiled.tile_size_px = 128;
  tiled.tile_overlap_px = 0;
  const FrameFeatures a = ExtractSift(image, whole);
  const FrameFeatures b = ExtractSift(image, tiled);
  EXPECT_LT(Agreement(a, b, 1.0), 0.95);
}

TEST(Sift, TiledHonoursMaxFeatures) {
  const Image image = testing::TexturedImage(640, 480, 3);
  SiftOptions o;
  o.max_features = 500;
  o.tile_size_px = 200;
  ThreadPool pool(2);
  const FrameFeatures whole =
      ExtractSift(image, SiftOptions{.max_features = 500});
  const FrameFeatures tiled = ExtractSift(image, o, &pool);
  EXPECT_EQ(tiled.keypoints.size(), 500u);
  EXPECT_GT(Agreement(whole, tiled, 1.0), 0.9);
}

TEST(Sift, PixelCentreConvention) {
  // A symmetric blob centred on pixel (200, 150): its keypoint is there.
  cv::Mat m(300, 400, CV_8UC1, cv::Scalar(20));
  cv::circle(m, cv::Point(200, 150), 6, cv::Scalar(230), cv::FILLED);
  cv::GaussianBlur(m, m, cv::Size(0, 0), 2.0);
  const FrameFeatures f = ExtractSift(ToImage(m), SiftOptions());
  ASSERT_FALSE(f.keypoints.empty());
  const Keypoint* best = nullptr;
  for (const Keypoint& k : f.keypoints) {
    if ((k.xy - Eigen::Vector2f(200, 150)).norm() < 3 &&
        (best == nullptr || k.response > best->response)) {
      best = &k;
    }
  }
  ASSERT_NE(best, nullptr);
  EXPECT_NEAR(best->xy.x(), 200.0, 0.1);
  EXPECT_NEAR(best->xy.y(), 150.0, 0.1);
}

TEST(Sift, ColourInputAndEmptyImage) {
  const Image grey = testing::TexturedImage(300, 200, 4);
  cv::Mat bgr;
  cv::cvtColor(AsMat(grey), bgr, cv::COLOR_GRAY2BGR);
  const FrameFeatures a = ExtractSift(grey, SiftOptions());
  const FrameFeatures b = ExtractSift(ToImage(bgr), SiftOptions());
  EXPECT_EQ(a.keypoints.size(), b.keypoints.size());
  EXPECT_TRUE(ExtractSift(Image(), SiftOptions()).keypoints.empty());
}

}  // namespace
}  // namespace vl
