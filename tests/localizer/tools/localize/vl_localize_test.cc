// End-to-end: vl-localize on a tiny synthetic input (a model written with
// SaveModel, frames written as PNGs), and its exit codes on bad input.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/cpu_affinity.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/trajectory_io.h"
#include "localizer/geometry/tum.h"
#include "localizer/model/catalogue.h"
#include "localizer/model/model.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/pipeline/planar_scene.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

int Localize(const std::vector<std::string>& args) {
  ProcessOptions po;
  po.argv = {vl::testing_util::ToolPath("vl-localize").string()};
  po.argv.insert(po.argv.end(), args.begin(), args.end());
  po.capture_stdout = po.capture_stderr = true;
  return RunProcess(po).exit_code;
}

std::vector<std::string> With(std::vector<std::string> args,
                              const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// `args` split at blanks (the test's paths have none): no shell.
std::vector<std::string> Words(const std::string& args) {
  std::istringstream in(args);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

int LocalizeLine(const std::string& args) { return Localize(Words(args)); }

// The run's exit code and what it printed, for messages.
ProcessResult RunLocalize(const std::string& args) {
  ProcessOptions options;
  options.argv = {vl::testing_util::ToolPath("vl-localize").string()};
  const std::vector<std::string> words = Words(args);
  options.argv.insert(options.argv.end(), words.begin(), words.end());
  options.capture_stdout = true;
  options.capture_stderr = true;
  options.timeout_s = 600;
  return RunProcess(options);
}

class VlLocalizeTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs this suite's tests in parallel.
    dir_ =
        new fs::path(fs::path(::testing::TempDir()) /
                     ("vl_localize_tool_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_ / "frames");
    scene_ = new testing::PlanarScene(testing::MakePlanarScene(15));
    SaveModel(*dir_ / "model.vlm", scene_->model);
    WriteCameraYaml(*dir_ / "camera.yaml", scene_->camera);
    Camera wrong = scene_->camera;
    wrong.width = 800;
    wrong.cx = 399.5;
    WriteCameraYaml(*dir_ / "wrong_camera.yaml", wrong);
    // A model whose camera does not fit the frames: used only when no
    // camera is given.
    Model small = scene_->model;
    small.camera = wrong;
    SaveModel(*dir_ / "wrong_size_model.vlm", small);
    for (int i = 0; i < static_cast<int>(scene_->world_from_cam.size()); ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "%04d.png", i);
      cv::imwrite((*dir_ / "frames" / name).string(), AsMat(scene_->Render(i)));
    }
    std::ofstream(*dir_ / "garbage.vlm") << "not a model";
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete dir_;
  }
  static std::string P(const std::string& name) {
    return (*dir_ / name).string();
  }
  // The trajectory written to `name` (TUM, 10 fps) has a pose for every frame
  // of the scene, each within 5 cm of the truth.
  static void ExpectPosesEveryFrame(const std::string& name) {
    const Trajectory trajectory = ReadTum(P(name));
    ASSERT_EQ(trajectory.size(), scene_->world_from_cam.size());
    for (const StampedPose& pose : trajectory) {
      const int i = static_cast<int>(std::lround(pose.t * 10));
      EXPECT_LT((pose.world_from_cam.translation -
                 scene_->world_from_cam[i].translation)
                    .norm(),
                0.05)
          << i;
    }
  }

  static fs::path* dir_;
  static testing::PlanarScene* scene_;
};
fs::path* VlLocalizeTool::dir_ = nullptr;
testing::PlanarScene* VlLocalizeTool::scene_ = nullptr;

TEST_F(VlLocalizeTool, LocalizesAndWritesAllOutputs) {
  const std::vector<std::string> args = {"--model",       P("model.vlm"),
                                         "--video",       P("frames"),
                                         "--camera",      P("camera.yaml"),
                                         "--fps",         "10",
                                         "--out",         P("traj.txt"),
                                         "--diagnostics", P("frames.csv"),
                                         "--timing",      P("timing.json"),
                                         "--overlay",     P("overlay.mp4"),
                                         "--threads",     "2",
                                         "--cores",       "1",
                                         "--seed",        "3"};
  ASSERT_EQ(Localize({args}), 0);
  ExpectPosesEveryFrame("traj.txt");
  EXPECT_TRUE(fs::exists(P("frames.csv")));
  EXPECT_TRUE(fs::exists(P("timing.json")));
  EXPECT_GT(fs::file_size(P("overlay.mp4")), 0u);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The default mode is for CI regression: same input and seed, same bytes.
TEST_F(VlLocalizeTool, SameInputAndSeedWriteTheSameTrajectory) {
  const std::vector<std::string> args = {
      "--model",   P("model.vlm"), "--video",
      P("frames"), "--camera",     P("camera.yaml"),
      "--fps",     "10",           "--threads",
      "2",         "--seed",       "5",
      "--out"};
  ASSERT_EQ(Localize({With(args, {P("same_a.txt")})}), 0);
  ASSERT_EQ(Localize({With(args, {P("same_b.txt")})}), 0);
  const std::string a = ReadAll(P("same_a.txt"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadAll(P("same_b.txt")));
}

TEST_F(VlLocalizeTool, RealtimeModeRuns) {
  // By the wall clock, whether the first match lands before the clip ends
  // depends on the machine: "no frame localized" (exit 1) is a valid outcome,
  // a crash is not; the timing report is written either way.
  const int code = LocalizeLine(
      "--model " + P("model.vlm") + " --video " + P("frames") + " --camera " +
      P("camera.yaml") + " --fps 10 --realtime --slowdown 2 --out " +
      P("traj_rt.txt") + " --timing " + P("timing_rt.json") +
      " --diagnostics " + P("frames_rt.csv"));
  EXPECT_TRUE(code == 0 || code == 1) << code;
  const nlohmann::json timing =
      nlohmann::json::parse(ReadAll(P("timing_rt.json")));
  EXPECT_EQ(timing["frames"], 15);
  EXPECT_EQ(timing["realtime"], true);
  EXPECT_EQ(timing["slowdown"], 2.0);
  EXPECT_TRUE(timing.contains("device_poses_per_s"));
  EXPECT_TRUE(timing["late_matches"].contains("count"));
  EXPECT_TRUE(timing["late_matches"].contains("discarded"));
  EXPECT_NE(ReadAll(P("frames_rt.csv")).find(",published_t,"),
            std::string::npos);
  // --clock-scale is the older name of --slowdown.
  EXPECT_NE(LocalizeLine("--model " + P("model.vlm") + " --video " +
                         P("frames") + " --camera " + P("camera.yaml") +
                         " --fps 10 --realtime --clock-scale 2 --out " +
                         P("traj_cs.txt")),
            2);
  // A slowdown needs the real-time clock, and is at least 1.
  EXPECT_EQ(LocalizeLine("--model " + P("model.vlm") + " --video " +
                         P("frames") + " --camera " + P("camera.yaml") +
                         " --fps 10 --slowdown 2 --out " + P("traj_sd.txt")),
            2);
}

// A --cores budget binds: the process may run on that many CPUs, and its
// pool and OpenCV's threads are sized from the mask, not from the machine.
TEST_F(VlLocalizeTool, CoreBudgetSizesThreadsFromTheAffinityMask) {
  if (AllowedCpuCount() < 2) {
    GTEST_SKIP() << "one CPU allowed: a 1-core budget cannot be told apart";
  }
  ASSERT_EQ(LocalizeLine("--model " + P("model.vlm") + " --video " +
                         P("frames") + " --camera " + P("camera.yaml") +
                         " --fps 10 --cores 1 --out " + P("traj_c1.txt") +
                         " --timing " + P("timing_c1.json")),
            0);
  const nlohmann::json timing =
      nlohmann::json::parse(ReadAll(P("timing_c1.json")));
  EXPECT_EQ(timing["cpus"], 1);
  EXPECT_EQ(timing["threads"], 1);
  EXPECT_EQ(timing["opencv_threads"], 1);
}

// Stills have nothing to track between arrivals: in real time each is
// matched as it arrives (an asynchronous match would land after the next
// still and localize nothing).
TEST_F(VlLocalizeTool, RealtimeStillsAreMatchedAsTheyArrive) {
  {
    std::ofstream times(P("stills_times.txt"));
    for (std::size_t i = 0; i < scene_->world_from_cam.size(); ++i)
      times << 0.4 * i << "\n";
    std::ofstream(P("stills.yaml"))
        << "name: stills\ncamera: camera.yaml\nsurvey:\n  video: frames\n"
           "  times: stills_times.txt\nqueries:\n  - name: marks\n"
           "    video: frames\n    times: stills_times.txt\n"
           "    kind: intermittent\n";
  }
  ASSERT_EQ(
      Localize({"--model", P("model.vlm"), "--dataset", P("stills.yaml"),
                "--query", "marks", "--realtime", "--out", P("stills_rt.txt")}),
      0);
  // Stills that arrive while one is being matched are dropped, so how many
  // get a pose depends on the machine; each pose must be right.
  const Trajectory trajectory = ReadTum(P("stills_rt.txt"));
  ASSERT_FALSE(trajectory.empty());
  for (const StampedPose& pose : trajectory) {
    const int i = static_cast<int>(std::lround(pose.t / 0.4));
    ASSERT_LT(i, static_cast<int>(scene_->world_from_cam.size()));
    EXPECT_LT((pose.world_from_cam.translation -
               scene_->world_from_cam[i].translation)
                  .norm(),
              0.05)
        << i;
  }
}

// --catalogue: the model covering --near localizes as --model does; a query
// far from every model is exit 1 naming the nearest one and its distance; a
// model damaged since it was catalogued is refused.
TEST_F(VlLocalizeTool, PicksItsModelFromACatalogue) {
  Model placed = scene_->model;
  placed.geo_origin = GeoPoint{48.1374, 11.5755, 520.0};
  SaveModel(*dir_ / "placed.vlm", placed);
  const fs::path catalogue = *dir_ / "catalogue";
  ModelCatalogue(catalogue).AddFile(*dir_ / "placed.vlm", "plane");
  const std::string query = " --video " + P("frames") + " --camera " +
                            P("camera.yaml") + " --fps 10 --seed 3 --out ";
  const std::string from_catalogue = "--catalogue " + catalogue.string();
  const ProcessResult inside = RunLocalize(
      from_catalogue + " --near 48.1374,11.5755" + query + P("cat.txt"));
  ASSERT_TRUE(inside.ok()) << inside.stderr_text;
  EXPECT_NE(inside.stdout_text.find("model 'plane'"), std::string::npos)
      << inside.stdout_text;
  ASSERT_EQ(
      LocalizeLine("--model " + P("placed.vlm") + query + P("direct.txt")), 0);
  const Trajectory chosen = ReadTum(P("cat.txt"));
  const Trajectory direct = ReadTum(P("direct.txt"));
  ASSERT_EQ(chosen.size(), direct.size());
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    EXPECT_EQ(chosen[i].world_from_cam.translation,
              direct[i].world_from_cam.translation);
  }

  // About 1.1 km north of the model.
  const ProcessResult far = RunLocalize(
      from_catalogue + " --near 48.1474,11.5755" + query + P("far.txt"));
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_NE(far.stderr_text.find("the nearest, 'plane', is 1"),
            std::string::npos)
      << far.stderr_text;
  EXPECT_FALSE(fs::exists(P("far.txt")));

  EXPECT_EQ(RunLocalize(from_catalogue + query + P("x.txt")).exit_code, 2);
  EXPECT_EQ(RunLocalize(from_catalogue + " --model " + P("placed.vlm") +
                        " --near 48.1374,11.5755" + query + P("x.txt"))
                .exit_code,
            2);
  EXPECT_EQ(RunLocalize("--model " + P("placed.vlm") +
                        " --near 48.1374,11.5755" + query + P("x.txt"))
                .exit_code,
            2);

  std::ofstream(catalogue / "plane.vlm", std::ios::app) << "x";
  const ProcessResult damaged = RunLocalize(
      from_catalogue + " --near 48.1374,11.5755" + query + P("damaged.txt"));
  EXPECT_EQ(damaged.exit_code, 1);
  EXPECT_NE(damaged.stderr_text.find("changed or is damaged"),
            std::string::npos)
      << damaged.stderr_text;
  EXPECT_FALSE(fs::exists(P("x.txt")));
}

// Either gate localizes the clean clip; an unknown one is a usage error.
TEST_F(VlLocalizeTool, GateIsAFlag) {
  const std::string args = "--model " + P("model.vlm") + " --video " +
                           P("frames") + " --camera " + P("camera.yaml") +
                           " --fps 10 --seed 3 --out " + P("gate.txt");
  ASSERT_EQ(LocalizeLine(args + " --gate per-component"), 0);
  EXPECT_EQ(ReadTum(P("gate.txt")).size(), scene_->world_from_cam.size());
  EXPECT_EQ(LocalizeLine(args + " --gate sideways"), 2);
}

// The trajectory in the formats other tools read: KITTI with its times, and
// a visuallocalization.net results file keyed by the frames' file names.
TEST_F(VlLocalizeTool, WritesKittiAndVisualLocalizationResults) {
  const std::string input = "--model " + P("model.vlm") + " --video " +
                            P("frames") + " --camera " + P("camera.yaml") +
                            " --fps 10 --threads 2 --seed 3";
  ASSERT_EQ(LocalizeLine(input + " --out " + P("tum.txt")), 0);
  ASSERT_EQ(LocalizeLine(input + " --format kitti --out " + P("kitti.txt")), 0);
  ASSERT_EQ(LocalizeLine(input + " --format vlnet --out " + P("vlnet.txt")), 0);
  const Trajectory tum = ReadTum(P("tum.txt"));
  const Trajectory kitti =
      ReadKitti(P("kitti.txt"), ReadTimesFile(P("kitti.times.txt")));
  const Trajectory vlnet = ReadVisualLocalizationResults(P("vlnet.txt"));
  ASSERT_EQ(kitti.size(), tum.size());
  ASSERT_EQ(vlnet.size(), tum.size());
  for (std::size_t k = 0; k < tum.size(); ++k) {
    const int i = static_cast<int>(std::lround(tum[k].t * 10));
    char name[32];
    std::snprintf(name, sizeof(name), "%04d.png", i);
    EXPECT_EQ(vlnet[k].name, name);
    EXPECT_NEAR(kitti[k].t, tum[k].t, 1e-6);
    for (const Trajectory* other : {&kitti, &vlnet}) {
      EXPECT_LT(((*other)[k].world_from_cam.translation -
                 tum[k].world_from_cam.translation)
                    .norm(),
                1e-6);
    }
  }
  // Names need an image folder.
  EXPECT_EQ(LocalizeLine("--model " + P("model.vlm") + " --video " +
                         P("missing.mp4") + " --camera " + P("camera.yaml") +
                         " --format vlnet --out " + P("x.txt")),
            2);
}

// Without --camera, the model's camera (the survey's, as vl-build
// --refine-intrinsics left it) is the query's; --camera still wins.
TEST_F(VlLocalizeTool, WithoutACameraUsesTheModels) {
  ASSERT_EQ(
      Localize({"--model", P("model.vlm"), "--video", P("frames"), "--fps",
                "10", "--seed", "3", "--out", P("model_camera.txt")}),
      0);
  ExpectPosesEveryFrame("model_camera.txt");
  // The model's camera is 800 px wide, the frames are not: its size is
  // checked, naming the model.
  const ProcessResult wrong =
      RunLocalize("--model " + P("wrong_size_model.vlm") + " --video " +
                  P("frames") + " --fps 10 --out " + P("wrong_size.txt"));
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.stderr_text.find("wrong_size_model.vlm"), std::string::npos)
      << wrong.stderr_text;
  // A camera file wins over the model's.
  EXPECT_EQ(Localize({"--model", P("wrong_size_model.vlm"), "--video",
                      P("frames"), "--camera", P("camera.yaml"), "--fps", "10",
                      "--out", P("file_camera.txt")}),
            0);
  EXPECT_FALSE(fs::exists(P("wrong_size.txt")));
}

TEST_F(VlLocalizeTool, UsageErrorsExitTwo) {
  EXPECT_EQ(Localize({"--model", P("model.vlm"), "--video", P("frames")}), 2);
  EXPECT_EQ(Localize({"--model", P("model.vlm"), "--camera", P("camera.yaml"),
                      "--out", P("x.txt")}),
            2);
  EXPECT_EQ(Localize({"--model", P("model.vlm"), "--video", P("frames"),
                      "--dataset", "d.yaml", "--query", "q", "--camera",
                      "c.yaml", "--out", "x.txt"}),
            2);
  EXPECT_EQ(Localize({"--help"}), 0);
}

TEST_F(VlLocalizeTool, BadInputExitsOne) {
  const std::vector<std::string> tail = {"--out", P("bad.txt")};
  EXPECT_EQ(Localize(With({"--model", P("garbage.vlm"), "--video", P("frames"),
                           "--camera", P("camera.yaml"), "--fps", "10"},
                          tail)),
            1);
  EXPECT_EQ(Localize(With({"--model", P("model.vlm"), "--video", P("frames"),
                           "--camera", P("wrong_camera.yaml"), "--fps", "10"},
                          tail)),
            1);
  EXPECT_EQ(Localize(With({"--model", P("model.vlm"), "--video",
                           P("missing.mp4"), "--camera", P("camera.yaml")},
                          tail)),
            1);
  EXPECT_FALSE(fs::exists(P("bad.txt")));
}

}  // namespace
}  // namespace vl
