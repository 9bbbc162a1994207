#include "localizer/geometry/tum.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

TEST(Tum, LineRoundTrip) {
  StampedPose pose;
  pose.t = 12.345678;
  pose.world_from_cam =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                  0.7, Eigen::Vector3d(1, 2, 3).normalized())),
              Eigen::Vector3d(1234.5678901, -2.25, 0.000000001));
  std::string why;
  const auto back = ParseTumLine(FormatTumLine(pose), &why);
  ASSERT_TRUE(back.has_value()) << why;
  EXPECT_NEAR(back->t, pose.t, 1e-6);
  EXPECT_LT((back->world_from_cam.translation - pose.world_from_cam.translation)
                .norm(),
            1e-9);
  EXPECT_LT(RotationAngle(back->world_from_cam.rotation,
                          pose.world_from_cam.rotation),
            1e-10);
  EXPECT_TRUE(back->has_rotation);
}

TEST(Tum, OrderIsXyzw) {
  std::string why;
  const auto pose =
      ParseTumLine("1.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476", &why);
  ASSERT_TRUE(pose.has_value()) << why;
  // 90 degrees about z: x axis to y axis.
  EXPECT_LT((pose->world_from_cam.rotation * Eigen::Vector3d::UnitX() -
             Eigen::Vector3d::UnitY())
                .norm(),
            1e-12);
}

TEST(Tum, PositionOnly) {
  std::string why;
  const auto pose = ParseTumLine("0.1 4 5 6", &why);  // The older 4-value form.
  ASSERT_TRUE(pose.has_value()) << why;
  EXPECT_FALSE(pose->has_rotation);
  // Written with all 8 values, so that evo reads it.
  EXPECT_EQ(FormatTumLine(*pose),
            "0.100000 4.000000000 5.000000000 6.000000000 0.000000000000 "
            "0.000000000000 0.000000000000 1.000000000000");
}

TEST(Tum, PositionOnlyFileRoundTrip) {
  const fs::path dir = testing_util::TempDir("vl_tum");
  Trajectory positions;
  for (int i = 0; i < 3; ++i) {
    StampedPose p;
    p.t = i;
    p.world_from_cam.translation = Eigen::Vector3d(i, -i, 0.5);
    p.has_rotation = false;
    positions.push_back(p);
  }
  WriteTum(dir / "gt.txt", positions, "clicks");
  std::ifstream in(dir / "gt.txt");
  std::string first, second, third;
  std::getline(in, first);
  std::getline(in, second);
  std::getline(in, third);
  EXPECT_EQ(first, kPositionOnlyLine);
  EXPECT_EQ(second, "# clicks");
  std::istringstream values(third);
  int count = 0;
  for (std::string v; values >> v;) ++count;
  EXPECT_EQ(count, 8);
  const Trajectory back = ReadTum(dir / "gt.txt");
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_FALSE(back[i].has_rotation);
    EXPECT_LT((back[i].world_from_cam.translation -
               positions[i].world_from_cam.translation)
                  .norm(),
              1e-9);
  }
  // The older 4-value files still read, as position-only.
  std::ofstream(dir / "old.txt") << "0 1 2 3\n1 2 3 4\n";
  const Trajectory old = ReadTum(dir / "old.txt");
  ASSERT_EQ(old.size(), 2u);
  EXPECT_FALSE(old[1].has_rotation);
  // A trajectory is position-only as a whole.
  positions[1].has_rotation = true;
  EXPECT_THROW(WriteTum(dir / "mixed.txt", positions), ConfigError);
  EXPECT_FALSE(fs::exists(dir / "mixed.txt"));
}

TEST(Tum, MalformedLines) {
  std::string why;
  EXPECT_FALSE(ParseTumLine("1 2 3", &why));
  EXPECT_NE(why.find("got 3"), std::string::npos);
  EXPECT_FALSE(ParseTumLine("1 2 3 x", &why));
  EXPECT_NE(why.find("'x'"), std::string::npos);
  EXPECT_FALSE(ParseTumLine("1 2 3 4 0 0 0 2", &why));
  EXPECT_NE(why.find("quaternion"), std::string::npos);
  EXPECT_FALSE(ParseTumLine("1 nan 3 4", &why));
}

TEST(Tum, FileRoundTripAndErrors) {
  const fs::path dir = testing_util::TempDir("vl_tum");
  Trajectory trajectory;
  for (int i = 0; i < 5; ++i) {
    StampedPose pose;
    pose.t = i / 30.0;
    pose.world_from_cam = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                                      0.1 * i, Eigen::Vector3d::UnitZ())),
                                  Eigen::Vector3d(i, 2.0 * i, 0.5));
    trajectory.push_back(pose);
  }
  WriteTum(dir / "gt.txt", trajectory, "ground truth\nworld_from_cam");
  const Trajectory back = ReadTum(dir / "gt.txt");
  ASSERT_EQ(back.size(), trajectory.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_NEAR(back[i].t, trajectory[i].t, 1e-6);
    EXPECT_LT((back[i].world_from_cam.translation -
               trajectory[i].world_from_cam.translation)
                  .norm(),
              1e-9);
  }
  std::ofstream(dir / "bad.txt") << "# header\n0 0 0 0 0 0 0 1\n\n1 0 0\n";
  try {
    ReadTum(dir / "bad.txt");
    ADD_FAILURE() << "malformed TUM file accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadTum(dir / "missing.txt"), FileError);
}

}  // namespace
}  // namespace vl
