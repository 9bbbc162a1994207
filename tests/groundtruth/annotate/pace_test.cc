#include "groundtruth/annotate/pace.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl::annotate {
namespace {

// Five landmarks 20 m apart along x, passed at 1.25 m/s from t = 2 s.
Landmarks StraightLandmarks() {
  Landmarks landmarks;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5; ++i) {
    landmarks.ids.push_back("pole" + std::to_string(i));
    landmarks.distance_m.push_back(20.0 * i);
    points.emplace_back(20.0 * i, 0.0, 0.0);
  }
  landmarks.route = Polyline(points);
  return landmarks;
}

std::vector<double> FrameTimes(double fps, double duration) {
  std::vector<double> t;
  for (int i = 0; i < fps * duration; ++i) t.push_back(i / fps);
  return t;
}

TEST(PaceOptions, DefaultsAreValid) { EXPECT_NO_THROW(PaceOptions{}.Check()); }

TEST(InterpolateConstantPace, InterpolatesBetweenClicksOnly) {
  const std::vector<double> clicks = {2.0, 18.0, 34.0, 50.0, 66.0};
  const auto gt = InterpolateConstantPace(clicks, StraightLandmarks(),
                                          FrameTimes(10, 80), {});
  ASSERT_TRUE(gt.ok) << gt.error;
  EXPECT_TRUE(gt.missed.empty());
  ASSERT_EQ(gt.positions.size(), 641u);  // 2.0 s .. 66.0 s at 10 Hz.
  EXPECT_NEAR(gt.positions.front().t, 2.0, 1e-9);
  EXPECT_NEAR(gt.positions.back().t, 66.0, 1e-9);
  for (const auto& p : gt.positions) {
    EXPECT_FALSE(p.has_rotation);
    EXPECT_NEAR(p.world_from_cam.translation.x(), 1.25 * (p.t - 2.0), 1e-6)
        << p.t;
  }
}

TEST(InterpolateConstantPace, VaryingPaceBetweenClicks) {
  // Slower on the second stretch: constant pace within each interval.
  const std::vector<double> clicks = {0.0, 16.0, 36.0, 52.0, 68.0};
  const auto gt =
      InterpolateConstantPace(clicks, StraightLandmarks(), {26.0}, {});
  ASSERT_TRUE(gt.ok) << gt.error;
  ASSERT_EQ(gt.positions.size(), 1u);
  EXPECT_NEAR(gt.positions[0].world_from_cam.translation.x(), 30.0, 1e-9);
}

TEST(InterpolateConstantPace, FlagsAMissedClickAndInterpolatesAcrossIt) {
  const std::vector<double> clicks = {2.0, 18.0, 50.5, 66.0};  // pole2 missed.
  const auto gt =
      InterpolateConstantPace(clicks, StraightLandmarks(), {34.25}, {});
  ASSERT_TRUE(gt.ok) << gt.error;
  ASSERT_EQ(gt.missed.size(), 1u);
  EXPECT_EQ(gt.missed[0].id, "pole2");
  EXPECT_NEAR(gt.missed[0].t, 34.25, 1e-9);
  EXPECT_EQ(gt.landmark_of_click, (std::vector<int>{0, 1, 3, 4}));
  ASSERT_EQ(gt.positions.size(), 1u);
  EXPECT_NEAR(gt.positions[0].world_from_cam.translation.x(), 40.0, 1e-9);
}

TEST(InterpolateConstantPace, CountMismatchIsAnError) {
  const auto landmarks = StraightLandmarks();
  // Six clicks for five landmarks.
  auto gt = InterpolateConstantPace({1, 2, 3, 4, 5, 6}, landmarks, {}, {});
  EXPECT_FALSE(gt.ok);
  EXPECT_NE(gt.error.find("6 clicks for 5 landmarks"), std::string::npos)
      << gt.error;
  // Three evenly spaced clicks cannot cover five landmarks.
  gt = InterpolateConstantPace({10, 20, 30}, landmarks, {}, {});
  EXPECT_FALSE(gt.ok);
  EXPECT_NE(gt.error.find("3 clicks"), std::string::npos) << gt.error;
  EXPECT_NE(gt.error.find("pole4"), std::string::npos) << gt.error;
}

TEST(ReadLandmarks, ReadsBothFormsAndProjectsOntoThePath) {
  const auto dir = std::filesystem::temp_directory_path() / "vl_pace_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "xyz.csv") << "id,x,y,z\na,0,3,0\nb,10,3,0\nc,20,3,0\n";
  std::ofstream(dir / "dist.csv") << "id,distance_m\na,0\nb,10\n";
  std::ofstream(dir / "bad.csv") << "id,distance_m\na,5\nb,4\n";
  std::ofstream(dir / "path.csv") << "x,y,z\n-5,0,0\n30,0,0\n";
  const Polyline path = ReadPathCsv(dir / "path.csv");
  const Landmarks on_path = ReadLandmarks(dir / "xyz.csv", path);
  EXPECT_NEAR(on_path.distance_m[1], 15.0, 1e-9);
  EXPECT_NEAR(on_path.route.PointAt(15.0).y(), 0.0, 1e-9);
  const Landmarks own = ReadLandmarks(dir / "xyz.csv", std::nullopt);
  EXPECT_NEAR(own.distance_m[2], 20.0, 1e-9);
  EXPECT_NEAR(own.route.PointAt(5.0).y(), 3.0, 1e-9);
  EXPECT_EQ(ReadLandmarks(dir / "dist.csv", path).ids.size(), 2u);
  EXPECT_THROW(ReadLandmarks(dir / "dist.csv", std::nullopt), FileError);
  try {
    ReadLandmarks(dir / "bad.csv", path);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vl::annotate
