#include "localizer/geometry/similarity.h"

#include <random>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

const Sim3d kTruth(2.5,
                   Eigen::Quaterniond(Eigen::AngleAxisd(
                       1.2, Eigen::Vector3d(1, -2, 0.5).normalized())),
                   Eigen::Vector3d(100, -50, 7));

std::vector<Eigen::Vector3d> SomePoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-20, 20);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng), 0.2 * u(rng));
  return points;
}

std::vector<Eigen::Vector3d> Map(const Sim3d& t,
                                 const std::vector<Eigen::Vector3d>& src) {
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.push_back(t * p);
  return dst;
}

TEST(Sim3, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(Sim3Options().Check());
  Sim3Options bad;
  bad.huber_m = 0;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(Sim3, ExactRecovery) {
  for (bool robust : {false, true}) {
    Sim3Options options;
    options.robust = robust;
    const auto src = SomePoints(6, 1);
    const Sim3Result r = EstimateSim3(src, Map(kTruth, src), options);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.dst_from_src.scale, kTruth.scale, 1e-9);
    EXPECT_LT(RotationAngle(r.dst_from_src.rotation, kTruth.rotation), 1e-9);
    EXPECT_LT((r.dst_from_src.translation - kTruth.translation).norm(), 1e-9);
    EXPECT_LT(r.rms_m, 1e-9);
    EXPECT_EQ(r.residuals_m.size(), src.size());
  }
}

TEST(Sim3, ThreePointsSuffice) {
  const std::vector<Eigen::Vector3d> src = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  const Sim3Result r = EstimateSim3(src, Map(kTruth, src));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.dst_from_src.scale, kTruth.scale, 1e-9);
}

TEST(Sim3, RigidWhenScaleFixed) {
  const Sim3d rigid(1.0, kTruth.rotation, kTruth.translation);
  const auto src = SomePoints(5, 2);
  Sim3Options options;
  options.estimate_scale = false;
  const Sim3Result r = EstimateSim3(src, Map(rigid, src), options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_DOUBLE_EQ(r.dst_from_src.scale, 1.0);
  EXPECT_LT(r.rms_m, 1e-9);
  // A scaled target cannot be fit rigidly.
  const Sim3Result scaled = EstimateSim3(src, Map(kTruth, src), options);
  EXPECT_DOUBLE_EQ(scaled.dst_from_src.scale, 1.0);
  EXPECT_GT(scaled.rms_m, 1.0);
}

TEST(Sim3, Noise) {
  const auto src = SomePoints(50, 3);
  auto dst = Map(kTruth, src);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (auto& p : dst) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const Sim3Result r = EstimateSim3(src, dst);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.dst_from_src.scale, kTruth.scale, 0.01);
  EXPECT_NEAR(r.rms_m, 0.05 * std::sqrt(3.0), 0.03);
}

TEST(Sim3, RobustRefinementResistsOneOutlier) {
  const std::vector<Eigen::Vector3d> src = {
      {0, 0, 0}, {10, 0, 0.5}, {0, 8, -0.3}, {9, 11, 1}, {-5, 4, 2}};
  auto dst = Map(kTruth, src);
  dst[3] += Eigen::Vector3d(0.6, -0.8, 0);  // 1 m error.
  double worst_plain = 0.0, worst_robust = 0.0;
  for (bool robust : {false, true}) {
    Sim3Options options;
    options.robust = robust;
    const Sim3Result r = EstimateSim3(src, dst, options);
    ASSERT_TRUE(r.ok()) << r.message;
    double worst = 0.0;
    for (const auto& p : src)
      worst = std::max(worst, (r.dst_from_src * p - kTruth * p).norm());
    (robust ? worst_robust : worst_plain) = worst;
    if (robust) {
      // The outlier keeps its error; the inliers fit.
      EXPECT_GT(r.residuals_m[3], 0.8);
      EXPECT_LT(r.residuals_m[0], 0.2);
    }
  }
  EXPECT_LT(worst_robust, 0.2);
  EXPECT_LT(worst_robust, worst_plain);
}

TEST(Sim3, DegenerateSets) {
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  Sim3Result r = EstimateSim3(two, two);
  EXPECT_EQ(r.status, Sim3Result::Status::kTooFewPoints);
  EXPECT_NE(r.message.find("3"), std::string::npos);

  const std::vector<Eigen::Vector3d> dup = {
      {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  r = EstimateSim3(dup, Map(kTruth, dup));
  EXPECT_EQ(r.status, Sim3Result::Status::kDuplicatePoints);
  EXPECT_NE(r.message.find("1 and 3"), std::string::npos) << r.message;

  const std::vector<Eigen::Vector3d> line = {
      {0, 0, 0}, {1, 1, 1}, {2, 2, 2.0000001}, {5, 5, 5}};
  r = EstimateSim3(line, Map(kTruth, line));
  EXPECT_EQ(r.status, Sim3Result::Status::kCollinear);
  EXPECT_NE(r.message.find("collinear"), std::string::npos);

  r = EstimateSim3(SomePoints(4, 5), SomePoints(3, 5));
  EXPECT_EQ(r.status, Sim3Result::Status::kSizeMismatch);
  EXPECT_FALSE(r.ok());
}

}  // namespace
}  // namespace vl
