#include "localizer/geometry/trajectory_io.h"

#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

Trajectory Sample() {
  Trajectory trajectory;
  for (int i = 0; i < 4; ++i) {
    StampedPose p;
    p.t = 0.1 * i + 0.05;
    p.world_from_cam =
        Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                    0.3 * i + 0.1, Eigen::Vector3d(1, -2, 0.5).normalized())),
                Eigen::Vector3d(10.0 * i, -3.25 * i, 1.5));
    p.name = "db/img " + std::to_string(i) + ".jpg";
    trajectory.push_back(p);
  }
  return trajectory;
}

void ExpectSamePoses(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(
        (a[i].world_from_cam.translation - b[i].world_from_cam.translation)
            .norm(),
        1e-8);
    EXPECT_LT(RotationAngle(a[i].world_from_cam.rotation,
                            b[i].world_from_cam.rotation),
              1e-8);
  }
}

TEST(Kitti, RoundTripWithAndWithoutTimes) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  const Trajectory poses = Sample();
  WriteKitti(dir / "poses.txt", poses, dir / "times.txt");
  const Trajectory untimed = ReadKitti(dir / "poses.txt");
  ExpectSamePoses(untimed, poses);
  EXPECT_DOUBLE_EQ(untimed[2].t, 2.0);  // Line number: pairs line by line.
  const Trajectory timed =
      ReadKitti(dir / "poses.txt", {0.05, 0.15, 0.25, 0.35});
  EXPECT_DOUBLE_EQ(timed[3].t, 0.35);
  std::ifstream times(dir / "times.txt");
  double t = 0;
  for (int i = 0; i < 4; ++i) times >> t;
  EXPECT_NEAR(t, 0.35, 1e-9);
  EXPECT_THROW(ReadKitti(dir / "poses.txt", {0.0, 1.0}), FileError);
}

TEST(Kitti, RowMajorWorldFromCam) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  // 90 degrees about z; camera centre (1, 2, 3).
  std::ofstream(dir / "p.txt") << "0 -1 0 1 1 0 0 2 0 0 1 3\n";
  const Trajectory t = ReadKitti(dir / "p.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_LT((t[0].world_from_cam.translation - Eigen::Vector3d(1, 2, 3)).norm(),
            1e-12);
  EXPECT_LT((t[0].world_from_cam * Eigen::Vector3d::UnitX() -
             Eigen::Vector3d(1, 3, 3))
                .norm(),
            1e-12);
}

TEST(Kitti, MalformedFiles) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  std::ofstream(dir / "short.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0\n";
  try {
    ReadKitti(dir / "short.txt");
    ADD_FAILURE() << "accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "scaled.txt") << "2 0 0 0 0 2 0 0 0 0 2 0\n";
  EXPECT_THROW(ReadKitti(dir / "scaled.txt"), FileError);
  std::ofstream(dir / "nan.txt") << "1 0 0 nan 0 1 0 0 0 0 1 0\n";
  EXPECT_THROW(ReadKitti(dir / "nan.txt"), FileError);
  EXPECT_THROW(ReadKitti(dir / "missing.txt"), FileError);
}

TEST(VisualLocalization, RoundTripKeyedByName) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  const Trajectory poses = Sample();
  WriteVisualLocalizationResults(dir / "results.txt", poses);
  const Trajectory back = ReadVisualLocalizationResults(dir / "results.txt");
  ExpectSamePoses(back, poses);
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].name, poses[i].name);  // Blanks in names survive.
  }
}

TEST(VisualLocalization, LinesAreCamFromWorldWxyz) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  // cam_from_world: 90 degrees about z, t = (1, 0, 0); the camera centre is
  // -R^T t = (0, 1, 0).
  std::ofstream(dir / "r.txt")
      << "query/a.jpg 0.7071067811865476 0 0 0.7071067811865476 1 0 0\n";
  const Trajectory t = ReadVisualLocalizationResults(dir / "r.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].name, "query/a.jpg");
  EXPECT_LT((t[0].world_from_cam.translation - Eigen::Vector3d(0, 1, 0)).norm(),
            1e-12);
}

TEST(VisualLocalization, Errors) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  std::ofstream(dir / "twice.txt")
      << "a.jpg 1 0 0 0 0 0 0\na.jpg 1 0 0 0 1 1 1\n";
  EXPECT_THROW(ReadVisualLocalizationResults(dir / "twice.txt"), FileError);
  std::ofstream(dir / "few.txt") << "a.jpg 1 0 0 0 0 0\n";
  EXPECT_THROW(ReadVisualLocalizationResults(dir / "few.txt"), FileError);
  Trajectory unnamed = Sample();
  unnamed[1].name.clear();
  EXPECT_THROW(WriteVisualLocalizationResults(dir / "out.txt", unnamed),
               ConfigError);
  EXPECT_FALSE(fs::exists(dir / "out.txt"));
}

TEST(Colmap, ReadsImagesAsWorldFromCamSkippingPointLines) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  // cam_from_world: rotation 90 degrees about z, translation (1, 2, 3).
  std::ofstream(dir / "images.txt")
      << "# Image list with two lines of data per image:\n"
         "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
         "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
         "1 0.7071067811865476 0 0 0.7071067811865476 1 2 3 1 "
         "survey/000000.png\n"
         "10.5 20.5 -1 11.0 3.0 7\n"
         "2 1 0 0 0 0 0 0 1 query-query/000001.png\n"
         "\n";
  const Trajectory t = ReadColmapImages(dir / "images.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].name, "survey/000000.png");
  // Centre = -R^T t: R^T (1, 2, 3) = (2, -1, 3).
  EXPECT_LT(
      (t[0].world_from_cam.translation - Eigen::Vector3d(-2, 1, -3)).norm(),
      1e-12);
  EXPECT_EQ(t[1].name, "query-query/000001.png");
  EXPECT_LT(t[1].world_from_cam.translation.norm(), 1e-12);
}

TEST(Colmap, RoundTripAndErrors) {
  const fs::path dir = testing_util::TempDir("vl_trajectory_io");
  const Trajectory poses = Sample();
  WriteTrajectory(dir / "images.txt", poses, TrajectoryFormat::kColmap);
  const Trajectory back = ReadColmapImages(dir / "images.txt");
  ExpectSamePoses(back, poses);
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].name, poses[i].name);
  }
  EXPECT_EQ(ParseTrajectoryFormat("colmap"), TrajectoryFormat::kColmap);
  std::ofstream(dir / "short.txt") << "1 0.5 0 0\n";
  EXPECT_THROW(ReadColmapImages(dir / "short.txt"), FileError);
  std::ofstream(dir / "twice.txt") << "1 1 0 0 0 0 0 0 1 a.png\n\n"
                                      "2 1 0 0 0 1 1 1 1 a.png\n\n";
  EXPECT_THROW(ReadColmapImages(dir / "twice.txt"), FileError);
  std::ofstream(dir / "norm.txt") << "1 2 0 0 0 0 0 0 1 a.png\n\n";
  EXPECT_THROW(ReadColmapImages(dir / "norm.txt"), FileError);
}

}  // namespace
}  // namespace vl
