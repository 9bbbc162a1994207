#include "localizer/sfm/two_view_consistency.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A walk along the optical axis (z), one frame every 10 video frames, 0.5 m
// apart, as a survey looking ahead.
Reconstruction Walk(int frames) {
  Reconstruction r;
  for (int i = 0; i < frames; ++i) {
    const Rigid3d world_from_cam(Eigen::Quaterniond::Identity(),
                                 Eigen::Vector3d(0, 0, 0.5 * i));
    r.images[10 * i] = ReconstructedImage{10 * i, world_from_cam.Inverse()};
  }
  return r;
}

std::vector<int> FrameIndices(const Reconstruction& r) {
  std::vector<int> frames;
  for (const auto& [frame, image] : r.images) frames.push_back(frame);
  return frames;
}

// Every pair up to `window` positions apart, with the two-view pose of the
// truth: rotation exact, translation of unit length.
std::vector<PairResult> TruePairs(const Reconstruction& truth, int window) {
  const std::vector<int> frames = FrameIndices(truth);
  std::vector<PairResult> pairs;
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(frames.size()) && j <= i + window;
         ++j) {
      PairResult pair;
      pair.image1 = i;
      pair.image2 = j;
      Rigid3d cam2_from_cam1 =
          truth.images.at(frames[j]).cam_from_world *
          truth.images.at(frames[i]).cam_from_world.Inverse();
      cam2_from_cam1.translation.normalize();
      pair.geometry.verified = true;
      pair.geometry.cam2_from_cam1 = cam2_from_cam1;
      pairs.push_back(pair);
    }
  }
  return pairs;
}

TEST(TwoViewConsistency, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(TwoViewConsistencyOptions{}.Check());
  TwoViewConsistencyOptions o;
  o.max_rotation_deg = 0.0;
  EXPECT_THROW(o.Check(), ConfigError);
  o = {};
  o.max_direction_deg = 180.0;
  EXPECT_THROW(o.Check(), ConfigError);
  o = {};
  o.max_disagreeing_fraction = 1.5;
  EXPECT_THROW(o.Check(), ConfigError);
  o = {};
  o.min_inliers = -1;
  EXPECT_THROW(o.Check(), ConfigError);
}

TEST(TwoViewConsistency, ASoundModelAgreesAtAnyScaleAndFrame) {
  const Reconstruction truth = Walk(30);
  const std::vector<PairResult> pairs = TruePairs(truth, 10);
  // The model is the truth in another frame and scale, as SfM leaves it.
  Reconstruction model = truth;
  const Rigid3d world_from_model(
      Eigen::Quaterniond(
          Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(4, -5, 6));
  for (auto& [frame, image] : model.images) {
    image.cam_from_world = image.cam_from_world * world_from_model;
    image.cam_from_world.translation *= 3.0;
  }
  const TwoViewConsistency c =
      MeasureTwoViewConsistency(model, FrameIndices(truth), pairs, {});
  EXPECT_EQ(c.pairs, static_cast<int>(pairs.size()));
  EXPECT_EQ(c.disagreeing_pairs, 0);
  EXPECT_NEAR(c.rotation_p90_deg, 0.0, 1e-6);
  EXPECT_NEAR(c.direction_p90_deg, 0.0, 1e-4);
  EXPECT_TRUE(c.consistent);
  EXPECT_NE(c.Summary().find("0/"), std::string::npos) << c.Summary();
}

TEST(TwoViewConsistency, ABentModelDisagrees) {
  // The model turns by 30 degrees about the vertical after frame 100 and
  // walks on in its new heading, as the bent street models did.
  const Reconstruction truth = Walk(30);
  const std::vector<PairResult> pairs = TruePairs(truth, 10);
  Reconstruction bent;
  Rigid3d world_from_cam;
  for (const auto& [frame, image] : truth.images) {
    if (frame > 100) {
      world_from_cam.rotation = Eigen::Quaterniond(
          Eigen::AngleAxisd(30.0 * kDeg, Eigen::Vector3d::UnitY()));
    }
    bent.images[frame] = ReconstructedImage{frame, world_from_cam.Inverse()};
    world_from_cam.translation +=
        world_from_cam.rotation * Eigen::Vector3d(0, 0, 0.5);
  }
  const TwoViewConsistency c =
      MeasureTwoViewConsistency(bent, FrameIndices(truth), pairs, {});
  EXPECT_EQ(c.pairs, static_cast<int>(pairs.size()));
  // Every pair across the bend (frame 100 to 110) disagrees in rotation.
  EXPECT_GE(c.disagreeing_pairs, 10 * 11 / 2);
  EXPECT_GT(c.DisagreeingFraction(), 0.1);
  EXPECT_NEAR(c.rotation_p90_deg, 30.0, 1e-6);
  EXPECT_FALSE(c.consistent);
}

TEST(TwoViewConsistency, ABaselineInTheWrongDirectionDisagrees) {
  // Rotations right, but one frame sits off the line: its pairs' baselines
  // point sideways.
  const Reconstruction truth = Walk(12);
  const std::vector<PairResult> pairs = TruePairs(truth, 1);
  Reconstruction model = truth;
  Rigid3d world_from_cam = model.images.at(50).cam_from_world.Inverse();
  world_from_cam.translation.x() += 2.0;
  model.images.at(50).cam_from_world = world_from_cam.Inverse();
  TwoViewConsistencyOptions o;
  o.max_disagreeing_fraction = 0.5;
  const TwoViewConsistency c =
      MeasureTwoViewConsistency(model, FrameIndices(truth), pairs, o);
  EXPECT_EQ(c.pairs, 11);
  EXPECT_EQ(c.disagreeing_pairs, 2);  // 40-50 and 50-60.
  ASSERT_EQ(c.disagreeing.size(), 2u);
  EXPECT_EQ(pairs[c.disagreeing[0]].image2, 5);
  EXPECT_EQ(pairs[c.disagreeing[1]].image1, 5);
  EXPECT_NEAR(c.rotation_p90_deg, 0.0, 1e-9);
  EXPECT_TRUE(c.consistent);
}

TEST(TwoViewConsistency, PairsWithFewInliersAreNotJudged) {
  // A sound model whose distant pairs (gap > 3) hold 20 budgeted matches and
  // two-view rotations 10 degrees off, as noisy small pairs give.
  const Reconstruction truth = Walk(30);
  std::vector<PairResult> pairs = TruePairs(truth, 10);
  int small = 0;
  for (PairResult& pair : pairs) {
    const bool near = pair.image2 - pair.image1 <= 3;
    pair.geometry.inliers.resize(near ? 200 : 20);
    if (near) continue;
    ++small;
    pair.geometry.cam2_from_cam1.rotation = Eigen::Quaterniond(
        Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()));
  }
  const TwoViewConsistency c =
      MeasureTwoViewConsistency(truth, FrameIndices(truth), pairs, {});
  EXPECT_EQ(c.pairs, static_cast<int>(pairs.size()) - small);
  EXPECT_EQ(c.disagreeing_pairs, 0);
  EXPECT_TRUE(c.consistent);
  TwoViewConsistencyOptions all;
  all.min_inliers = 0;
  const TwoViewConsistency every =
      MeasureTwoViewConsistency(truth, FrameIndices(truth), pairs, all);
  EXPECT_EQ(every.pairs, static_cast<int>(pairs.size()));
  EXPECT_EQ(every.disagreeing_pairs, small);
  EXPECT_FALSE(every.consistent);
}

TEST(TwoViewConsistency, SkipsUnverifiedPairsAndUnregisteredFrames) {
  const Reconstruction truth = Walk(5);
  std::vector<PairResult> pairs = TruePairs(truth, 4);  // 10 pairs.
  pairs[0].geometry.verified = false;
  pairs[0].geometry.cam2_from_cam1.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  Reconstruction model = truth;
  model.images.erase(40);  // In 4 pairs.
  const TwoViewConsistency c =
      MeasureTwoViewConsistency(model, FrameIndices(truth), pairs, {});
  EXPECT_EQ(c.pairs, 10 - 1 - 4);
  EXPECT_EQ(c.disagreeing_pairs, 0);
  EXPECT_TRUE(c.consistent);
  // Nothing to compare: not consistent.
  const TwoViewConsistency none =
      MeasureTwoViewConsistency(model, FrameIndices(truth), {}, {});
  EXPECT_EQ(none.pairs, 0);
  EXPECT_FALSE(none.consistent);
}

}  // namespace
}  // namespace vl
