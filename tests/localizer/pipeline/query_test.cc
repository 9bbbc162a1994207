#include "localizer/pipeline/query.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/tum.h"
#include "localizer/pipeline/run.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

// Two 64x48 frames in a folder, their camera, and a dataset whose survey is
// that folder, with a continuous query and an intermittent one.
class QueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("vl_query_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "frames");
    for (const char* name : {"0000.png", "0001.png"}) {
      cv::imwrite((dir_ / "frames" / name).string(), AsMat(Image(64, 48, 1)));
    }
    camera_.width = 64;
    camera_.height = 48;
    camera_.fx = camera_.fy = 50.0;
    camera_.cx = 31.5;
    camera_.cy = 23.5;
    WriteCameraYaml(dir_ / "camera.yaml", camera_);
    DatasetManifest manifest;
    manifest.name = "tiny";
    manifest.camera = dir_ / "camera.yaml";
    manifest.survey = {"survey", dir_ / "frames", {}, 10.0};
    Sequence video{"walk", dir_ / "frames", {}, 5.0};
    Sequence stills{"marks", dir_ / "frames", {}, 1.0};
    stills.kind = "intermittent";
    manifest.queries = {video, stills};
    WriteDatasetManifest(dir_ / "dataset.yaml", manifest);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  Camera camera_;
};

TEST_F(QueryTest, DatasetQueriesCarryTheirCameraRateAndKind) {
  const Query walk = DatasetQuery(dir_ / "dataset.yaml", "walk");
  EXPECT_EQ(walk.kind, QueryKind::kVideo);
  EXPECT_EQ(walk.camera.width, 64);
  EXPECT_DOUBLE_EQ(walk.source_options.fps, 5.0);
  EXPECT_EQ(fs::path(walk.source), dir_ / "frames");
  const Query marks = DatasetQuery(dir_ / "dataset.yaml", "marks");
  EXPECT_EQ(marks.kind, QueryKind::kStills);
  EXPECT_THROW(DatasetQuery(dir_ / "dataset.yaml", "nope"), ConfigError);
}

TEST_F(QueryTest, VideoQueriesAreVideosAndOpenAtTheCameraSize) {
  const Query query = VideoQuery(dir_ / "frames", dir_ / "camera.yaml");
  EXPECT_EQ(query.kind, QueryKind::kVideo);
  EXPECT_EQ(query.source_options.fps, 0.0);
  Query at_rate = query;
  at_rate.source_options.fps = 10.0;
  const auto source = OpenQuery(at_rate);
  EXPECT_EQ(source->width(), 64);
  Query wrong = at_rate;
  wrong.camera.width = 80;
  EXPECT_THROW(OpenQuery(wrong), FileError);
}

TEST(RunOutputs, WritesTheGivenFilesOnly) {
  RunSummary run;
  FrameResult posed;
  posed.status = "ok";
  posed.raw_world_from_cam = posed.filtered_world_from_cam = Rigid3d();
  FrameResult lost;
  lost.index = 1;
  lost.t = 0.1;
  lost.status = "too_few";
  run.frames = {posed, lost};
  run.wall_s = 1.0;
  EXPECT_EQ(FramesWithRawPose(run), 1);
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("vl_run_outputs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RunOutputPaths paths;
  paths.trajectory = dir / "trajectory.txt";
  paths.timing = dir / "timing.json";
  WriteRunOutputs(run, paths, "test run");
  EXPECT_EQ(ReadTum(paths.trajectory).size(), 1u);
  EXPECT_TRUE(fs::exists(paths.timing));
  EXPECT_FALSE(fs::exists(dir / "diagnostics.csv"));
  paths.diagnostics = dir / "diagnostics.csv";
  WriteRunOutputs(run, paths, "test run");
  std::ifstream csv(paths.diagnostics);
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 3);  // Header and two frames.
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
