#include "evaluation/bench/peer.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/evaluation/bench/fake_bench.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

TEST(PeerTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(PeerOptions().Check());
  PeerOptions bad;
  bad.overlap = 0;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(PeerTest, QueriesPairWithTheNearestSurveyImagesInTime) {
  const std::vector<std::pair<std::string, double>> survey = {
      {"survey/0", 0.0},
      {"survey/2", 0.2},
      {"survey/4", 0.4},
      {"survey/6", 0.6},
      {"survey/8", 0.8}};
  const std::vector<std::pair<std::string, double>> queries = {{"q/1", 0.1},
                                                               {"q/7", 0.7}};
  const auto pairs = PeerQueryPairs(queries, survey, 2, false);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[0], (std::pair<std::string, std::string>{"q/1", "survey/0"}));
  EXPECT_EQ(pairs[1], (std::pair<std::string, std::string>{"q/1", "survey/2"}));
  EXPECT_EQ(pairs[2], (std::pair<std::string, std::string>{"q/7", "survey/6"}));
  EXPECT_EQ(pairs[3], (std::pair<std::string, std::string>{"q/7", "survey/8"}));
  // Unordered surveys: every survey image.
  EXPECT_EQ(PeerQueryPairs(queries, survey, 2, true).size(), 10u);
}

TEST(PeerTest, ReadsColmapImagesAsWorldFromCam) {
  const fs::path dir = testing::FreshDir("peer_images");
  // cam_from_world: rotation 90 degrees about z, translation (1, 2, 3).
  const double h = std::sqrt(0.5);
  testing::WriteText(
      dir / "images.txt",
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "1 " +
          std::to_string(h) + " 0 0 " + std::to_string(h) +
          " 1 2 3 1 survey/000000.png\n"
          "10.5 20.5 -1 11.0 3.0 7\n"
          "2 1 0 0 0 0 0 0 1 query-query/000001.png\n"
          "\n");
  const auto images = ReadColmapImagesTxt(dir / "images.txt");
  ASSERT_EQ(images.size(), 2u);
  const Rigid3d& a = images.at("survey/000000.png");
  // Centre = -R^T t: R^T (1, 2, 3) = (2, -1, 3).
  EXPECT_NEAR(a.translation.x(), -2.0, 1e-5);
  EXPECT_NEAR(a.translation.y(), 1.0, 1e-5);
  EXPECT_NEAR(a.translation.z(), -3.0, 1e-5);
  EXPECT_NEAR(images.at("query-query/000001.png").translation.norm(), 0.0,
              1e-12);
  testing::WriteText(dir / "bad.txt", "1 0.5 0 0\n");
  EXPECT_THROW(ReadColmapImagesTxt(dir / "bad.txt"), FileError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
