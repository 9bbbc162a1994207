#include "localizer/pipeline/localizer.h"
#include "localizer/features/sift.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/geometry/tum.h"
#include "localizer/pipeline/run.h"
#include "tests/localizer/pipeline/planar_scene.h"

namespace vl {
namespace {

// As in vl-localize: parallelism from vl's pool only. OpenCV's own threads
// (TBB, not instrumented) would also show up as false races under TSan.
class SerialOpenCv : public ::testing::Environment {
 public:
  void SetUp() override { SetOpenCvThreads(1); }
};
const ::testing::Environment* const kSerialOpenCv =
    ::testing::AddGlobalTestEnvironment(new SerialOpenCv);

double PositionError(const Rigid3d& a, const Rigid3d& b) {
  return (a.translation - b.translation).norm();
}

TEST(LocalizerOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(LocalizerOptions().Check());
  EXPECT_NO_THROW(RunOptions().Check());
}

// A pixel count resizes frames to about that area, never enlarging them and
// never above match_scale.
TEST(LocalizerOptions, MatchScaleForPixelCount) {
  LocalizerOptions options;
  EXPECT_EQ(options.MatchScaleFor(1280, 720), 1.0);
  options.match_pixels = 1280.0 * 720.0 / 4.0;
  EXPECT_NEAR(options.MatchScaleFor(1280, 720), 0.5, 1e-12);
  EXPECT_NEAR(options.MatchScaleFor(640, 360), 1.0, 1e-12);
  EXPECT_EQ(options.MatchScaleFor(320, 180), 1.0);
  options.match_scale = 0.25;
  EXPECT_EQ(options.MatchScaleFor(1280, 720), 0.25);
}

// The mode presets vl-localize applies: real time matches asynchronously on
// frames resized to a pixel count, stills synchronously and each on its own.
TEST(LocalizerOptions, ModePresets) {
  const LocalizerOptions offline =
      LocalizerOptions::ForMode(Pacing::kOffline, QueryKind::kVideo);
  EXPECT_FALSE(offline.asynchronous);
  EXPECT_FALSE(offline.stills);
  EXPECT_EQ(offline.MatchScaleFor(1280, 720), 1.0);
  const LocalizerOptions realtime =
      LocalizerOptions::ForMode(Pacing::kRealtime, QueryKind::kVideo);
  EXPECT_TRUE(realtime.asynchronous);
  EXPECT_FALSE(realtime.stills);
  EXPECT_NEAR(realtime.MatchScaleFor(1280, 720), std::sqrt(120000.0 / 921600),
              1e-12);
  const LocalizerOptions stills =
      LocalizerOptions::ForMode(Pacing::kOffline, QueryKind::kStills);
  EXPECT_FALSE(stills.asynchronous);
  EXPECT_TRUE(stills.stills);
  EXPECT_EQ(stills.MatchScaleFor(1280, 720), 1.0);
  const LocalizerOptions realtime_stills =
      LocalizerOptions::ForMode(Pacing::kRealtime, QueryKind::kStills);
  EXPECT_FALSE(realtime_stills.asynchronous);
  EXPECT_TRUE(realtime_stills.stills);
  EXPECT_EQ(realtime_stills.MatchScaleFor(1280, 720),
            realtime.MatchScaleFor(1280, 720));
  for (const LocalizerOptions& o :
       {offline, realtime, stills, realtime_stills}) {
    EXPECT_NO_THROW(o.Check());
  }
  EXPECT_TRUE(RunOptions::ForMode(Pacing::kRealtime).realtime);
  EXPECT_FALSE(RunOptions::ForMode(Pacing::kOffline).realtime);

  // A preset changes only the fields it decides.
  LocalizerOptions tuned;
  tuned.match_every = 3;
  tuned.ApplyMode(Pacing::kRealtime, QueryKind::kVideo);
  EXPECT_EQ(tuned.match_every, 3);
  EXPECT_TRUE(tuned.asynchronous);
}

TEST(LocalizerOptions, RejectsBadValues) {
  LocalizerOptions options;
  options.match_every = 0;
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.rematch_lost_fraction = 1.5;
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.max_tracked = 10;
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.match_scale = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
  options.match_scale = 1.5;
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.match_pixels = -1.0;
  EXPECT_THROW(options.Check(), ConfigError);
  RunOptions run = RunOptions::ForMode(Pacing::kRealtime);
  run.slowdown = 0.5;  // A device faster than this machine is not emulated.
  EXPECT_THROW(run.Check(), ConfigError);
  run.slowdown = 10.0;
  EXPECT_NO_THROW(run.Check());
  run.realtime = false;  // Offline has no clock to slow down.
  EXPECT_THROW(run.Check(), ConfigError);
  EXPECT_EQ(ParsePublish("predicted"), Publish::kPredicted);
  EXPECT_EQ(ToString(ParsePublish("estimate")), "estimate");
  EXPECT_THROW(ParsePublish("latest"), ConfigError);
  // Real time publishes the prediction to the present by default.
  EXPECT_EQ(RunOptions::ForMode(Pacing::kRealtime).publish,
            Publish::kPredicted);
}

class PipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new testing::PlanarScene(testing::MakePlanarScene(20));
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  RunSummary Run(const LocalizerOptions& options,
                 const RunOptions& run_options = {}) {
    ThreadPool pool(2);
    Localizer localizer(scene_->model, scene_->camera, options, &pool);
    testing::PlanarSource source(*scene_);
    return RunLocalizer(source, localizer, run_options, nullptr);
  }
  static testing::PlanarScene* scene_;
};
testing::PlanarScene* PipelineTest::scene_ = nullptr;

TEST_F(PipelineTest, TracksAndLocalizesEveryFrame) {
  const RunSummary run = Run({});
  ASSERT_EQ(run.frames.size(), scene_->world_from_cam.size());
  int matched_frames = 0;
  for (const FrameResult& r : run.frames) {
    SCOPED_TRACE(r.index);
    ASSERT_TRUE(r.raw_world_from_cam) << r.status;
    ASSERT_TRUE(r.filtered_world_from_cam);
    const Rigid3d& truth = scene_->world_from_cam[r.index];
    EXPECT_LT(PositionError(*r.raw_world_from_cam, truth), 0.05);
    EXPECT_LT(RotationAngle(r.raw_world_from_cam->rotation, truth.rotation),
              0.005);
    EXPECT_LT(PositionError(*r.filtered_world_from_cam, truth), 0.05);
    EXPECT_GE(r.inliers, 12);
    EXPECT_LE(r.gated, LocalizerOptions().selection.top_k);
    EXPECT_FALSE(r.nearest_location.empty());
    if (r.matched_frame >= 0) ++matched_frames;
  }
  // Matching every 5th frame: the frames in between rely on tracking alone.
  EXPECT_LE(matched_frames, 10);
  EXPECT_EQ(run.frames[0].matched_frame, 0);
  EXPECT_EQ(run.frames[1].matched_frame, -1);
  EXPECT_GT(run.frames[1].tracked, 50);
}

// rematch_lost_fraction: a frame on which tracking lost more than that
// fraction of the set is matched, so no unmatched frame lost more; off (1),
// some frames lose more and stay unmatched.
TEST_F(PipelineTest, FramesLosingTrackedPointsAreMatched) {
  const auto worst_unmatched_loss = [&](double fraction) {
    LocalizerOptions options;
    options.rematch_lost_fraction = fraction;
    const RunSummary run = Run(options);
    double worst = 0.0;
    for (std::size_t i = 1; i < run.frames.size(); ++i) {
      const FrameResult& r = run.frames[i];
      const int before = run.frames[i - 1].tracked;
      if (r.matched_frame >= 0 || before == 0) continue;
      worst = std::max(worst, 1.0 - static_cast<double>(r.tracked) / before);
    }
    return worst;
  };
  const double off = worst_unmatched_loss(1.0);
  EXPECT_GT(off, 0.0);
  EXPECT_LE(worst_unmatched_loss(off / 2), off / 2);
}

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The default (deterministic) mode with the default, approximate model index:
// two runs write byte-identical trajectories (the index is rebuilt per run).
TEST_F(PipelineTest, SameInputAndSeedGiveTheSameTrajectory) {
  LocalizerOptions options;
  options.seed = 7;
  const std::filesystem::path dir = ::testing::TempDir();
  const std::string stem = "vl_pipeline_same_" + std::to_string(::getpid());
  const std::filesystem::path a = dir / (stem + "_a.txt");
  const std::filesystem::path b = dir / (stem + "_b.txt");
  const RunSummary first = Run(options);
  WriteTum(a, FilteredTrajectory(first), "run a");
  WriteTum(b, FilteredTrajectory(Run(options)), "run a");
  const std::string bytes = ReadAll(a);
  ASSERT_FALSE(FilteredTrajectory(first).empty());
  EXPECT_EQ(bytes, ReadAll(b));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

// Matching on half-size frames: keypoints come back in full-frame pixels, so
// the poses stay accurate.
TEST_F(PipelineTest, HalfScaleMatchingLocalizes) {
  // Every pose from this frame's matches alone.
  LocalizerOptions options =
      LocalizerOptions::ForMode(Pacing::kOffline, QueryKind::kStills);
  options.match_scale = 0.5;
  const RunSummary run = Run(options);
  int with_pose = 0;
  for (const FrameResult& r : run.frames) {
    if (!r.raw_world_from_cam) continue;
    ++with_pose;
    EXPECT_LT(
        PositionError(*r.raw_world_from_cam, scene_->world_from_cam[r.index]),
        0.05)
        << r.index;
  }
  EXPECT_GE(with_pose, static_cast<int>(run.frames.size()) * 9 / 10);
}

TEST_F(PipelineTest, StillsLocalizeFromMatchingAlone) {
  const LocalizerOptions options =
      LocalizerOptions::ForMode(Pacing::kOffline, QueryKind::kStills);
  const RunSummary run = Run(options);
  int with_pose = 0;
  for (const FrameResult& r : run.frames) {
    EXPECT_EQ(r.matched_frame, r.index);
    // Nothing carried over: the set is this frame's matches (up to the cap).
    EXPECT_EQ(r.tracked, std::min(r.matched, options.max_tracked));
    if (!r.raw_world_from_cam) continue;
    ++with_pose;
    EXPECT_LT(
        PositionError(*r.raw_world_from_cam, scene_->world_from_cam[r.index]),
        0.05);
  }
  EXPECT_EQ(with_pose, static_cast<int>(run.frames.size()));
}

TEST_F(PipelineTest, UnrelatedModelGivesStatusesNotPoses) {
  Model other = testing::MakePlanarScene(1, 99).model;
  ThreadPool pool(2);
  Localizer localizer(other, scene_->camera, {}, &pool);
  testing::PlanarSource source(*scene_);
  const RunSummary run = RunLocalizer(source, localizer, {}, nullptr);
  for (const FrameResult& r : run.frames) {
    EXPECT_NE(r.status, "ok");
    if (r.raw_world_from_cam) {
      EXPECT_TRUE(r.raw_world_from_cam->translation.allFinite());
    }
  }
  EXPECT_TRUE(FilteredTrajectory(run).size() < run.frames.size() / 2);
}

TEST_F(PipelineTest, FrameOfTheWrongSizeIsAConfigError) {
  ThreadPool pool(1);
  Localizer localizer(scene_->model, scene_->camera, {}, &pool);
  Frame frame;
  frame.image = Image(320, 240, 1);
  EXPECT_THROW(localizer.Process(frame), ConfigError);
}

TEST_F(PipelineTest, TimingAndDiagnosticsFollowTheSpec) {
  const RunSummary run = Run({});
  const nlohmann::json j = nlohmann::json::parse(TimingJson(run));
  EXPECT_EQ(j["frames"], run.frames.size());
  EXPECT_EQ(j["frames_with_pose"], run.frames.size());
  EXPECT_GT(j["poses_per_s"].get<double>(), 0.0);
  ASSERT_TRUE(j["latency_ms"].contains("median"));
  ASSERT_TRUE(j["latency_ms"].contains("p95"));
  EXPECT_GT(j["latency_ms"]["median"].get<double>(), 0.0);
  for (const char* stage : {"extract", "match", "track", "pose", "filter"}) {
    SCOPED_TRACE(stage);
    const auto& s = j["stages"][stage];
    for (const char* key :
         {"count", "mean_ms", "median_ms", "p95_ms", "max_ms"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_GT(s["count"].get<int>(), 0);
    EXPECT_GE(s["max_ms"].get<double>(), s["median_ms"].get<double>());
  }
  EXPECT_LT(j["stages"]["extract"]["count"].get<int>(),
            j["stages"]["track"]["count"].get<int>());

  const std::filesystem::path csv =
      std::filesystem::path(::testing::TempDir()) /
      ("vl_pipeline_frames_" + std::to_string(::getpid()) + ".csv");
  WriteDiagnosticsCsv(csv, run);
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("frame,t,status,tracked,matched,gated,inliers,", 0),
            0u);
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
  }
  EXPECT_EQ(lines, static_cast<int>(run.frames.size()));
}

}  // namespace
}  // namespace vl
