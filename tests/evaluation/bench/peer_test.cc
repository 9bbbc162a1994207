#include "evaluation/bench/peer.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/geometry/camera.h"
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

// The value after `flag` in a command's arguments; empty without it.
std::string ArgAfter(const ColmapCommand& command, const std::string& flag) {
  const auto it = std::find(command.args.begin(), command.args.end(), flag);
  return it == command.args.end() || std::next(it) == command.args.end()
             ? ""
             : *std::next(it);
}

// Self-calibration, as vl-build's: the mapper refines the focal length and
// the distortion, starting a PINHOLE camera with OpenCV terms at zero; without
// it the dataset's camera stays fixed.
TEST(PeerTest, RefineIntrinsicsLetsTheMapperRefineTheCamera) {
  const fs::path dir = testing::FreshDir("peer_refine");
  DatasetManifest dataset;
  dataset.camera = dir / "camera.yaml";
  Camera camera;
  camera.width = 640;
  camera.height = 360;
  camera.fx = camera.fy = 500.0;
  camera.cx = 319.5;
  camera.cy = 179.5;
  WriteCameraYaml(dataset.camera, camera);
  dataset.survey.video = dir / "survey";
  fs::create_directories(dataset.survey.video);
  for (const char* name : {"0.png", "1.png", "2.png"}) {
    testing::WriteText(dataset.survey.video / name, "");
  }
  // Each case: refine_intrinsics, the extractor's camera model, the mapper's
  // refinement flags.
  const std::vector<std::tuple<bool, std::string, std::string>> cases = {
      {false, "PINHOLE", "0"}, {true, "RADIAL", "1"}};
  for (const auto& [refine, model, flag] : cases) {
    PeerOptions options;
    options.refine_intrinsics = refine;
    const PeerMapPlan plan = PlanPeerMap(dataset, dir / "map", options);
    ASSERT_EQ(plan.commands.size(), 3u);
    EXPECT_EQ(ArgAfter(plan.commands[0], "--ImageReader.camera_model"), model);
    EXPECT_EQ(ArgAfter(plan.commands[2], "--Mapper.ba_refine_focal_length"),
              flag);
    EXPECT_EQ(ArgAfter(plan.commands[2], "--Mapper.ba_refine_extra_params"),
              flag);
  }
}

}  // namespace
}  // namespace vl
