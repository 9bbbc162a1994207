#include "localizer/pose/pnp.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/pose/synthetic_scene.h"

namespace vl {
namespace {

constexpr double kPi = 3.14159265358979323846;

void ExpectNearPose(const Rigid3d& actual, const Rigid3d& expected,
                    double max_m, double max_deg) {
  // Compare camera centres (what localization reports) and orientation.
  const Eigen::Vector3d c_actual = actual.Inverse().translation;
  const Eigen::Vector3d c_expected = expected.Inverse().translation;
  EXPECT_LT((c_actual - c_expected).norm(), max_m);
  EXPECT_LT(RotationAngle(actual.rotation, expected.rotation) * 180.0 / kPi,
            max_deg);
}

TEST(PnpOptions, DefaultsAreValid) { EXPECT_NO_THROW(PnpOptions().Check()); }

TEST(PnpOptions, RejectsBadConfidence) {
  PnpOptions options;
  options.confidence = 1.0;
  EXPECT_THROW(options.Check(), ConfigError);
}

class PnpWithOutliers : public ::testing::TestWithParam<double> {};

TEST_P(PnpWithOutliers, RecoversPose) {
  const Rigid3d truth = testing::TestCamFromWorld();
  std::vector<bool> is_outlier;
  const auto correspondences = testing::SyntheticCorrespondences(
      200, GetParam(), 0.3, truth, 11, &is_outlier);
  const PnpResult result =
      EstimatePose(correspondences, testing::TestCamera(), {});
  ASSERT_EQ(result.status, PnpStatus::kOk);
  ExpectNearPose(result.cam_from_world, truth, 0.01, 0.05);
  int wrong = 0;
  for (int i : result.inliers) wrong += is_outlier[i] ? 1 : 0;
  // An outlier can land within the threshold by chance; very few do.
  EXPECT_LE(wrong, 3);
  const int good =
      static_cast<int>(std::count(is_outlier.begin(), is_outlier.end(), false));
  EXPECT_GE(static_cast<int>(result.inliers.size()), good * 95 / 100);
  EXPECT_LT(result.rms_error_px, 1.0);
  EXPECT_GT(result.rms_error_px, 0.0);
}

INSTANTIATE_TEST_SUITE_P(OutlierFractions, PnpWithOutliers,
                         ::testing::Values(0.3, 0.4, 0.5));

TEST(EstimatePose, SameSeedSameResult) {
  const auto correspondences = testing::SyntheticCorrespondences(
      100, 0.4, 0.5, testing::TestCamFromWorld(), 3);
  PnpOptions options;
  options.seed = 42;
  const PnpResult a =
      EstimatePose(correspondences, testing::TestCamera(), options);
  const PnpResult b =
      EstimatePose(correspondences, testing::TestCamera(), options);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.cam_from_world.translation, b.cam_from_world.translation);
}

TEST(EstimatePose, TooFewCorrespondencesIsAStatus) {
  const auto correspondences = testing::SyntheticCorrespondences(
      5, 0.0, 0.0, testing::TestCamFromWorld(), 4);
  const PnpResult result =
      EstimatePose(correspondences, testing::TestCamera(), {});
  EXPECT_EQ(result.status, PnpStatus::kTooFewCorrespondences);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(EstimatePose({}, testing::TestCamera(), {}).status,
            PnpStatus::kTooFewCorrespondences);
}

TEST(EstimatePose, AllOutliersIsNoConsensus) {
  const auto correspondences = testing::SyntheticCorrespondences(
      60, 1.0, 0.0, testing::TestCamFromWorld(), 5);
  const PnpResult result =
      EstimatePose(correspondences, testing::TestCamera(), {});
  EXPECT_EQ(result.status, PnpStatus::kNoConsensus);
}

TEST(EstimatePose, ClumpedInliersAreDegenerate) {
  const Rigid3d truth = testing::TestCamFromWorld();
  auto correspondences =
      testing::SyntheticCorrespondences(40, 0.0, 0.0, truth, 6);
  // Squeeze every point into a 4 px patch around one pixel: exact but useless.
  const Rigid3d world_from_cam = truth.Inverse();
  for (std::size_t i = 0; i < correspondences.size(); ++i) {
    const Eigen::Vector2d uv(600 + (i % 4), 300 + (i / 4) % 4);
    const double depth = 4.0 + 0.25 * i;
    correspondences[i].xy = uv;
    correspondences[i].xyz =
        world_from_cam *
        (Eigen::Vector3d((uv.x() - 639.5) / 900, (uv.y() - 359.5) / 900, 1) *
         depth);
  }
  const PnpResult result =
      EstimatePose(correspondences, testing::TestCamera(), {});
  EXPECT_NE(result.status, PnpStatus::kOk);
}

// Correspondences of the test pose through `camera`: the inliers (distance
// under 150) reprojected with its distortion, the outliers left as they are.
void ExpectPoseThrough(const Camera& camera) {
  const Rigid3d truth = testing::TestCamFromWorld();
  auto correspondences =
      testing::SyntheticCorrespondences(120, 0.3, 0.0, truth, 8);
  for (Correspondence& c : correspondences) {
    if (const auto uv = ProjectPoint(camera, truth, c.xyz);
        uv && c.descriptor_distance < 150) {
      c.xy = *uv;
    }
  }
  const PnpResult result = EstimatePose(correspondences, camera, {});
  ASSERT_TRUE(result.ok()) << camera.ModelName();
  ExpectNearPose(result.cam_from_world, truth, 0.01, 0.05);
}

TEST(EstimatePose, HandlesDistortion) {
  Camera camera = testing::TestCamera();
  camera.model = Camera::Model::kOpenCV;
  camera.k1 = -0.2;
  camera.k2 = 0.05;
  ExpectPoseThrough(camera);
}

// The rational (8-coefficient) and fisheye models go through OpenCV's
// undistortion (cv::undistortPoints, cv::fisheye::undistortPoints).
TEST(EstimatePose, HandlesRationalAndFisheyeDistortion) {
  Camera rational = testing::TestCamera();
  rational.model = Camera::Model::kOpenCV;
  rational.k1 = -0.2;
  rational.k2 = 0.05;
  rational.k4 = 0.1;
  rational.k5 = -0.02;
  rational.k6 = 0.004;
  ExpectPoseThrough(rational);
  Camera fisheye = testing::TestCamera();
  fisheye.model = Camera::Model::kFisheye;
  fisheye.k1 = 0.08;
  fisheye.k2 = -0.02;
  fisheye.k3 = 0.004;
  fisheye.k4 = -0.001;
  ExpectPoseThrough(fisheye);
}

}  // namespace
}  // namespace vl
