#include "localizer/model/compression.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

// Point p is seen in p+1 frames (0..p), keypoint p in each; frame f's
// keypoint k has descriptor bytes all equal to 10*f + k.
struct Fixture {
  Reconstruction rec;
  std::map<int, FrameFeatures> features;
};

Fixture MakeFixture(int num_points) {
  Fixture fx;
  for (int f = 0; f < num_points; ++f) {
    FrameFeatures& ff = fx.features[f];
    ff.keypoints.resize(num_points);
    ff.descriptors.resize(num_points, kDescriptorDim);
    for (int k = 0; k < num_points; ++k) {
      ff.descriptors.row(k).setConstant(static_cast<uint8_t>(10 * f + k));
    }
  }
  for (int p = 0; p < num_points; ++p) {
    ReconstructedPoint point;
    point.xyz = Eigen::Vector3d(p, 0, 0);
    for (int f = 0; f <= p; ++f) point.track.push_back(TrackElement{f, p});
    fx.rec.points.push_back(point);
  }
  return fx;
}

TEST(CompressionTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(CompressionOptions{}.Check());
  CompressionOptions bad;
  bad.min_frames = 0;
  EXPECT_THROW(bad.Check(), ConfigError);
  EXPECT_THROW(ParseDescriptorMode("some"), ConfigError);
  EXPECT_EQ(ParseDescriptorMode("mean"), DescriptorMode::kMean);
}

TEST(CompressionTest, TableArithmetic) {
  const Fixture fx = MakeFixture(10);  // Points seen in 1..10 frames: 55 obs.
  CompressionOptions options;
  options.min_frames =
      4;  // Keeps points seen in 4..10 frames: 7 points, 49 obs.
  options.descriptors = DescriptorMode::kMean;
  const CompressionResult r =
      CompressReconstruction(fx.rec, fx.features, options);
  EXPECT_EQ(r.table.all_all.points, 10);
  EXPECT_EQ(r.table.all_all.descriptors, 55);
  EXPECT_EQ(r.table.min_all.points, 7);
  EXPECT_EQ(r.table.min_all.descriptors, 49);
  EXPECT_EQ(r.table.min_mean.points, 7);
  EXPECT_EQ(r.table.min_mean.descriptors, 7);
  EXPECT_EQ(r.table.all_all.bytes, 10 * 28 + 55 * 132);
  EXPECT_EQ(r.table.min_mean.bytes, 7 * 28 + 7 * 132);
  EXPECT_NEAR(r.table.CompressionRatio(), (280.0 + 55 * 132) / (7 * 160.0),
              1e-12);
  EXPECT_EQ(r.table.min_mean.name, ">=4/mean");
  EXPECT_EQ(r.dropped_points, 3);
  ASSERT_EQ(r.observation_histogram.size(), 11u);
  EXPECT_EQ(r.observation_histogram[0], 0);
  for (int k = 1; k <= 10; ++k) EXPECT_EQ(r.observation_histogram[k], 1) << k;
  ASSERT_EQ(r.points.size(), 7u);
  EXPECT_EQ(r.points[0].x(), 3.0);
  EXPECT_EQ(r.observations[0], 4u);
  EXPECT_EQ(r.source_point[0], 3);
}

TEST(CompressionTest, MeanDescriptorIsRoundedMean) {
  const Fixture fx = MakeFixture(4);
  CompressionOptions options;
  options.descriptors = DescriptorMode::kMean;
  const CompressionResult r =
      CompressReconstruction(fx.rec, fx.features, options);
  ASSERT_EQ(r.descriptors.rows(), 4);
  // Point 3: frames 0..3, keypoint 3: bytes 3, 13, 23, 33 -> mean 18.
  EXPECT_EQ(r.descriptors(3, 0), 18);
  EXPECT_EQ(r.descriptors(3, 127), 18);
  // Point 2: 2, 12, 22 -> 12.
  EXPECT_EQ(r.descriptors(2, 5), 12);
  EXPECT_EQ(r.descriptor_point[3], 3u);
}

TEST(CompressionTest, AllKeepsEveryObservation) {
  const Fixture fx = MakeFixture(4);
  CompressionOptions options;
  options.min_frames = 3;
  const CompressionResult r =
      CompressReconstruction(fx.rec, fx.features, options);
  ASSERT_EQ(r.descriptors.rows(), 3 + 4);
  EXPECT_EQ(r.descriptor_point, (std::vector<uint32_t>{0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(r.descriptors(0, 0), 2);   // Frame 0, keypoint 2.
  EXPECT_EQ(r.descriptors(6, 0), 33);  // Frame 3, keypoint 3.
}

TEST(CompressionTest, RepeatedFrameCountsOnceAndMissingFeaturesAreSkipped) {
  Fixture fx = MakeFixture(3);
  fx.rec.points[2].track.push_back(TrackElement{2, 2});   // Same frame again.
  fx.rec.points[2].track.push_back(TrackElement{99, 0});  // Unknown frame.
  CompressionOptions options;
  options.min_frames = 3;
  const CompressionResult r =
      CompressReconstruction(fx.rec, fx.features, options);
  EXPECT_EQ(r.missing_descriptors, 1);
  // Frames {0,1,2,99} = 4 distinct frames.
  ASSERT_EQ(r.observations.size(), 1u);
  EXPECT_EQ(r.observations[0], 4u);
  EXPECT_EQ(r.descriptors.rows(), 4);
}

}  // namespace
}  // namespace vl
