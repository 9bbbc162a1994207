#include "localizer/pose/correspondences.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/pose/synthetic_scene.h"

namespace vl {
namespace {

TEST(SelectionOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(SelectionOptions().Check());
  EXPECT_EQ(SelectionOptions().gate_px, 10.0);
  EXPECT_EQ(SelectionOptions().top_k, 100);
}

TEST(SelectionOptions, RejectsBadValues) {
  SelectionOptions options;
  options.top_k = 2;
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.gate_px = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(ProjectPoint, MatchesCameraProject) {
  Camera camera = testing::TestCamera();
  camera.model = Camera::Model::kOpenCV;
  camera.k1 = -0.1;
  camera.p1 = 0.001;
  const Rigid3d pose = testing::TestCamFromWorld();
  const Eigen::Vector3d xyz(1.0, -0.5, 2.0);
  const auto a = ProjectPoint(camera, pose, xyz);
  const auto b = camera.Project(pose * xyz);
  ASSERT_TRUE(a && b);
  EXPECT_LT((*a - *b).norm(), 1e-9);
  EXPECT_FALSE(ProjectPoint(camera, Rigid3d(), Eigen::Vector3d(0, 0, -1)));
}

TEST(SelectCorrespondences, GatesAgainstThePrediction) {
  const Rigid3d truth = testing::TestCamFromWorld();
  std::vector<bool> is_outlier;
  const auto correspondences =
      testing::SyntheticCorrespondences(300, 0.4, 0.5, truth, 21, &is_outlier);
  SelectionOptions options;
  options.top_k = 1000;
  const auto kept = SelectCorrespondences(
      correspondences, testing::TestCamera(), truth, options);
  int good = 0;
  for (bool b : is_outlier) good += b ? 0 : 1;
  // All true correspondences pass (noise 0.5 px << 10 px); few outliers do.
  int kept_good = 0, kept_bad = 0;
  for (int i : kept) {
    ++(is_outlier[i] ? kept_bad : kept_good);
    const auto uv =
        ProjectPoint(testing::TestCamera(), truth, correspondences[i].xyz);
    ASSERT_TRUE(uv);
    EXPECT_LE((*uv - correspondences[i].xy).norm(), options.gate_px);
  }
  EXPECT_EQ(kept_good, good);
  EXPECT_LT(kept_bad, 5);
}

TEST(SelectCorrespondences, NoGateWithoutPrediction) {
  const auto correspondences = testing::SyntheticCorrespondences(
      50, 0.5, 0.5, testing::TestCamFromWorld(), 22);
  const auto kept = SelectCorrespondences(
      correspondences, testing::TestCamera(), std::nullopt, {});
  EXPECT_EQ(kept.size(), correspondences.size());
}

TEST(SelectCorrespondences, KeepsTopKByDescriptorDistance) {
  const auto correspondences = testing::SyntheticCorrespondences(
      300, 0.3, 0.5, testing::TestCamFromWorld(), 23);
  SelectionOptions options;
  options.top_k = 40;
  const auto kept = SelectCorrespondences(
      correspondences, testing::TestCamera(), std::nullopt, options);
  ASSERT_EQ(kept.size(), 40u);
  float worst_kept = 0.0f;
  for (std::size_t j = 0; j < kept.size(); ++j) {
    const float d = correspondences[kept[j]].descriptor_distance;
    if (j > 0) {
      EXPECT_GE(d, correspondences[kept[j - 1]].descriptor_distance);
    }
    worst_kept = std::max(worst_kept, d);
  }
  int better_left_out = 0;
  for (int i = 0; i < static_cast<int>(correspondences.size()); ++i) {
    if (std::find(kept.begin(), kept.end(), i) == kept.end() &&
        correspondences[i].descriptor_distance < worst_kept) {
      ++better_left_out;
    }
  }
  EXPECT_EQ(better_left_out, 0);
}

TEST(SelectCorrespondences, PointsBehindThePredictionFail) {
  std::vector<Correspondence> correspondences(1);
  correspondences[0].xyz = Eigen::Vector3d(0, 0, -5);
  correspondences[0].xy = Eigen::Vector2d(639.5, 359.5);
  const auto kept = SelectCorrespondences(correspondences,
                                          testing::TestCamera(), Rigid3d(), {});
  EXPECT_TRUE(kept.empty());
}

}  // namespace
}  // namespace vl
