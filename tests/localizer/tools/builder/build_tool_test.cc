// End-to-end tests of the vl-build binary: a small KITTI survey (the first 40
// frames of sequence 07, every 2nd) through COLMAP to a model, the aliased
// synthetic street repaired or refused, and the exit codes and
// no-partial-output guarantees on bad input.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/model/model.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

const fs::path kTool = vl::testing_util::ToolPath("vl-build");

fs::path DataDir() {
  if (const char* env = std::getenv("VL_DATA_DIR")) return env;
  return vl::testing_util::SourceDir() / ".." / "shared" / "datasets";
}

// Runs vl-build with stdout and stderr in `log`; returns its exit code.
int RunBuild(const std::vector<std::string>& args, const fs::path& log) {
  ProcessOptions po;
  po.argv = {kTool.string()};
  po.argv.insert(po.argv.end(), args.begin(), args.end());
  po.log_file = log;
  return RunProcess(po).exit_code;
}

// vl-synth's quick street survey (2 threads) with `extra` flags into `out`,
// its output in out + ".log"; true if it succeeded.
bool RunSynth(const std::vector<std::string>& extra, const fs::path& out) {
  ProcessOptions po;
  po.argv = {vl::testing_util::ToolPath("vl-synth").string(),
             "--world",
             "street",
             "--quick",
             "--survey-only",
             "--threads",
             "2",
             "--out",
             out.string()};
  po.argv.insert(po.argv.end(), extra.begin(), extra.end());
  po.log_file = out.string() + ".log";
  return RunProcess(po).ok();
}

bool ColmapAvailable() {
  ProcessOptions po;
  po.argv = {"colmap", "-h"};
  po.capture_stdout = po.capture_stderr = true;
  return RunProcess(po).ok();
}

class BuildToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vl_build_tool_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A manifest for KITTI 07 frames [first, first + frames) (image symlinks,
  // times and TUM ground truth converted from the 3x4 poses). False if the
  // data is absent.
  bool MakeKitti(int frames, int first = 0) {
    const fs::path seq = DataDir() / "kitti" / "sequences" / "07";
    if (!fs::exists(seq / "image_0")) return false;
    fs::create_directories(dir_ / "images");
    std::ifstream times_in(seq / "times.txt"),
        poses_in(DataDir() / "kitti" / "poses" / "07.txt"),
        calib(seq / "calib.txt");
    std::ofstream times(dir_ / "times.txt"), gt(dir_ / "gt.txt");
    for (int i = 0; i < first + frames; ++i) {
      double t = 0.0, m[12];
      times_in >> t;
      for (double& v : m) poses_in >> v;
      if (i < first) continue;
      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", i);
      fs::create_symlink(seq / "image_0" / name, dir_ / "images" / name);
      times << t << "\n";
      const Eigen::Matrix3d r = (Eigen::Matrix3d() << m[0], m[1], m[2], m[4],
                                 m[5], m[6], m[8], m[9], m[10])
                                    .finished();
      const Eigen::Quaterniond q(r);
      gt << t << " " << m[3] << " " << m[7] << " " << m[11] << " " << q.x()
         << " " << q.y() << " " << q.z() << " " << q.w() << "\n";
    }
    std::string label;
    double p[12];
    calib >> label;
    for (double& v : p) calib >> v;
    std::ofstream(dir_ / "camera.yaml")
        << "model: PINHOLE\nwidth: 1226\nheight: 370\nfx: " << p[0]
        << "\nfy: " << p[5] << "\ncx: " << p[2] << "\ncy: " << p[6] << "\n";
    std::ofstream(dir_ / "dataset.yaml")
        << "name: kitti-07-short\ncamera: camera.yaml\nsurvey:\n  video: "
           "images\n"
           "  times: times.txt\n  fps: 10\n  ground_truth: gt.txt\nqueries: "
           "[]\n";
    return true;
  }

  fs::path dir_;
};

TEST_F(BuildToolTest, UsageErrorsExitTwo) {
  EXPECT_EQ(RunBuild({}, dir_ / "log"), 2);
  EXPECT_EQ(
      RunBuild({"--dataset", "x.yaml", "--out", "m.vlm", "--align", "sideways"},
               dir_ / "log"),
      2);
  EXPECT_EQ(RunBuild({"--help"}, dir_ / "log"), 0);
}

TEST_F(BuildToolTest, MissingDatasetExitsOneWithoutModel) {
  EXPECT_EQ(RunBuild({"--dataset", (dir_ / "none.yaml").string(), "--out",
                      (dir_ / "m.vlm").string()},
                     dir_ / "log"),
            1);
  EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
  const std::string log = ReadFile(dir_ / "log");
  EXPECT_NE(log.find("vl-build: error:"), std::string::npos) << log;
  EXPECT_NE(log.find("none.yaml"), std::string::npos) << log;
}

// --align gps and --orient gps without a file take the dataset's survey
// track: a dataset without one is an error naming it, before any work.
TEST_F(BuildToolTest, GpsWithoutAFileNeedsTheDatasetsTrack) {
  fs::create_directories(dir_ / "images");
  std::ofstream(dir_ / "camera.yaml")
      << "model: PINHOLE\nwidth: 64\nheight: 48\nfx: 50\nfy: 50\ncx: 32\n"
         "cy: 24\n";
  std::ofstream(dir_ / "dataset.yaml")
      << "name: no-gps\ncamera: camera.yaml\ngeo_origin: {lat: 41.87, lon: "
         "-87.65, alt: 180}\nsurvey:\n  video: images\n  fps: 10\n"
         "queries: []\n";
  for (const std::vector<std::string>& align :
       {std::vector<std::string>{"--align", "gps"},
        std::vector<std::string>{"--align", "distance:A,B,10", "--orient",
                                 "gps"}}) {
    std::vector<std::string> args = {"--dataset",
                                     (dir_ / "dataset.yaml").string(), "--out",
                                     (dir_ / "m.vlm").string()};
    args.insert(args.end(), align.begin(), align.end());
    const int code = RunBuild(args, dir_ / "log");
    const std::string log = ReadFile(dir_ / "log");
    EXPECT_EQ(code, 1) << log;
    EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
    if (align.size() == 2) {
      EXPECT_NE(log.find("dataset.yaml gives the survey no gps track"),
                std::string::npos)
          << log;
    }
  }
}

TEST_F(BuildToolTest, UnwritableOutputExitsOne) {
  if (!MakeKitti(4)) GTEST_SKIP() << "KITTI data not found under " << DataDir();
  EXPECT_EQ(RunBuild({"--dataset", (dir_ / "dataset.yaml").string(), "--out",
                      "/proc/nonexistent/m.vlm", "--frame-step", "1"},
                     dir_ / "log"),
            1);
}

TEST_F(BuildToolTest, MissingColmapExitsOneWithoutModel) {
  if (!MakeKitti(6)) GTEST_SKIP() << "KITTI data not found under " << DataDir();
  EXPECT_EQ(
      RunBuild({"--dataset", (dir_ / "dataset.yaml").string(), "--out",
                (dir_ / "m.vlm").string(), "--frame-step", "1",
                "--max-features", "500", "--colmap", "/nonexistent/colmap"},
               dir_ / "log"),
      1);
  EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
  const std::string log = ReadFile(dir_ / "log");
  EXPECT_NE(log.find("COLMAP"), std::string::npos) << log;
}

// --ratio outside (0, 1] is refused before any work, naming the setting.
TEST_F(BuildToolTest, RatioOutOfRangeExitsOneWithoutModel) {
  if (!MakeKitti(4)) GTEST_SKIP() << "KITTI data not found under " << DataDir();
  EXPECT_EQ(RunBuild({"--dataset", (dir_ / "dataset.yaml").string(), "--out",
                      (dir_ / "m.vlm").string(), "--ratio", "1.5"},
                     dir_ / "log"),
            1);
  EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
  const std::string log = ReadFile(dir_ / "log");
  EXPECT_NE(log.find("ratio"), std::string::npos) << log;
}

TEST_F(BuildToolTest, BuildsKittiModel) {
  if (!MakeKitti(40))
    GTEST_SKIP() << "KITTI data not found under " << DataDir();
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not installed";
  std::ofstream(dir_ / "locations.csv") << "id,name,x,y,z\n1,start,0,0,0\n";
  const int code = RunBuild({"--dataset",     (dir_ / "dataset.yaml").string(),
                             "--out",         (dir_ / "m.vlm").string(),
                             "--report",      (dir_ / "b.json").string(),
                             "--ply",         (dir_ / "m.ply").string(),
                             "--locations",   (dir_ / "locations.csv").string(),
                             "--frame-step",  "2",
                             "--min-frames",  "3",
                             "--descriptors", "mean",
                             "--seed",        "3",
                             "--threads",     "2"},
                            dir_ / "log");
  ASSERT_EQ(code, 0) << ReadFile(dir_ / "log");
  const Model model = LoadModel(dir_ / "m.vlm");
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  EXPECT_EQ(report["selected_frames"].get<int>(), 20);
  EXPECT_GE(report["registered_frames"].get<int>(), 15);
  EXPECT_EQ(report["points"].get<long>(),
            static_cast<long>(model.points.size()));
  EXPECT_EQ(report["descriptors"].get<long>(),
            static_cast<long>(model.descriptors.rows()));
  // Mean descriptors: one per point.
  EXPECT_EQ(model.descriptors.rows(), static_cast<long>(model.points.size()));
  EXPECT_EQ(report["model_bytes"].get<long>(),
            static_cast<long>(fs::file_size(dir_ / "m.vlm")));
  EXPECT_EQ(report["alignment"]["method"], "survey-gt");
  EXPECT_EQ(report["settings"]["seed"], 3);  // The mapper's --random_seed.
  // KITTI's ground truth is metric; a 40-frame (~40 m) map aligns to < 1 m.
  EXPECT_LT(report["alignment"]["median_m"].get<double>(), 1.0);
  EXPECT_GT(report["alignment"]["rms_m"].get<double>(), 0.0);
  EXPECT_GT(report["storage"]["compression_ratio"].get<double>(), 1.0);
  for (const char* stage :
       {"select", "features", "matching", "mapper", "align", "compress"}) {
    EXPECT_TRUE(report["stages_s"].contains(stage)) << stage;
  }
  // One mapper run, kept, agreeing with the pairs' own geometry.
  ASSERT_EQ(report["mapper_attempts"].size(), 1u) << report.dump(2);
  EXPECT_EQ(report["mapper_attempts"][0]["kept"], true);
  EXPECT_EQ(report["two_view_consistency"]["consistent"], true);
  EXPECT_EQ(report["checks"]["passed"], true) << report["checks"].dump(2);
  EXPECT_GT(report["two_view_consistency"]["pairs"].get<int>(), 20);
  for (uint32_t n : model.observations) EXPECT_GE(n, 3u);
  ASSERT_EQ(model.locations.size(), 1u);
  EXPECT_EQ(model.locations[0].name, "start");
  EXPECT_TRUE(fs::exists(dir_ / "m.ply"));
}

TEST_F(BuildToolTest, RetriesTheMapperUntilTheModelAgrees) {
  if (!MakeKitti(40))
    GTEST_SKIP() << "KITTI data not found under " << DataDir();
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not installed";
  // No pair may disagree: 20 frames matched across the whole 40 m give some
  // pairs with a poor two-view pose, so each setting is tried in turn.
  const int code = RunBuild(
      {"--dataset", (dir_ / "dataset.yaml").string(), "--out",
       (dir_ / "m.vlm").string(), "--report", (dir_ / "b.json").string(),
       "--frame-step", "2", "--threads", "2", "--mapper-init", "0.95:16,1.0:2",
       "--max-disagreeing-fraction", "0", "--force"},
      dir_ / "log");
  ASSERT_EQ(code, 0) << ReadFile(dir_ / "log");
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  const nlohmann::json& attempts = report["mapper_attempts"];
  ASSERT_GE(attempts.size(), 1u);
  ASSERT_LE(attempts.size(), 2u);
  // One run is kept: a mapper run, or a repair's run that passed.
  int kept = 0;
  for (const auto& a : attempts) kept += a["kept"].get<bool>() ? 1 : 0;
  for (const auto& r : report["repairs"]) kept += r["kept"].get<bool>() ? 1 : 0;
  EXPECT_EQ(kept, 1) << report.dump(2);
  EXPECT_DOUBLE_EQ(attempts[0]["init_min_tri_angle_deg"].get<double>(), 16.0);
  const std::string log = ReadFile(dir_ / "log");
  if (attempts[0]["two_view_consistency"]["disagreeing_pairs"].get<int>() > 0) {
    ASSERT_EQ(attempts.size(), 2u) << log;
    EXPECT_DOUBLE_EQ(attempts[1]["init_min_tri_angle_deg"].get<double>(), 2.0);
  }
  // A bent model fails its checks: written only because of --force, which
  // the console and the report say.
  const bool consistent = report["two_view_consistency"]["consistent"];
  const bool passed = report["checks"]["passed"];
  EXPECT_EQ(report["checks"]["repaired"].get<bool>(),
            !report["repairs"].empty() && report["repairs"].back()["kept"]);
  EXPECT_EQ(report["checks"]["forced"].get<bool>(), !passed);
  EXPECT_EQ(report["checks"]["model_written"], true);
  if (!consistent) {
    EXPECT_FALSE(passed);
    EXPECT_NE(log.find("written with --force, failing its checks: "
                       "two_view_consistency"),
              std::string::npos)
        << log;
  }
  // Each run is listed on the console, the kept one marked.
  EXPECT_NE(log.find("[kept]"), std::string::npos) << log;
  EXPECT_NE(log.find("init_min_tri_angle 16.0"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(dir_ / "m.vlm"));
}

// A model that compression empties fails its checks: exit 1 naming the
// check, no model file, the report saying why; --force does not write it
// either.
TEST_F(BuildToolTest, EmptyModelIsNeverWritten) {
  if (!MakeKitti(40))
    GTEST_SKIP() << "KITTI data not found under " << DataDir();
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not installed";
  // BuildsKittiModel's sound map of 20 selected frames: no point can be seen
  // in 21 of them.
  std::vector<std::string> args = {
      "--dataset",    (dir_ / "dataset.yaml").string(),
      "--out",        (dir_ / "m.vlm").string(),
      "--report",     (dir_ / "b.json").string(),
      "--frame-step", "2",
      "--min-frames", "21",
      "--threads",    "2"};
  ASSERT_EQ(RunBuild(args, dir_ / "log"), 1) << ReadFile(dir_ / "log");
  const std::string log = ReadFile(dir_ / "log");
  EXPECT_NE(log.find("vl-build: error: the model fails its checks"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("points_after_compression: 0 points"), std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
  nlohmann::json report = nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  EXPECT_EQ(report["checks"]["passed"], false);
  EXPECT_EQ(report["checks"]["model_written"], false);
  EXPECT_EQ(report["points"].get<long>(), 0);

  args.push_back("--force");
  ASSERT_EQ(RunBuild(args, dir_ / "log"), 1) << ReadFile(dir_ / "log");
  EXPECT_NE(ReadFile(dir_ / "log").find("not even with --force"),
            std::string::npos)
      << ReadFile(dir_ / "log");
  EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
  report = nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  EXPECT_EQ(report["checks"]["forced"], false);
  EXPECT_EQ(report["checks"]["model_written"], false);
}

// A model whose pairs disagree with it (none may, here) is repaired: the
// survey mapped again without the disagreeing pairs, or with the window
// narrowed short of them. Kept if it passes (exit 0), else refused (exit 1,
// one line naming the repair, no model); the report records the repair.
TEST_F(BuildToolTest, FailingModelIsRepairedOrRefused) {
  if (!MakeKitti(40))
    GTEST_SKIP() << "KITTI data not found under " << DataDir();
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not installed";
  const int code =
      RunBuild({"--dataset", (dir_ / "dataset.yaml").string(), "--out",
                (dir_ / "m.vlm").string(), "--report",
                (dir_ / "b.json").string(), "--frame-step", "2", "--threads",
                "2", "--window", "40", "--full-gap-frames", "6",
                "--mapper-init", "0.95:16", "--max-disagreeing-fraction", "0"},
               dir_ / "log");
  const std::string log = ReadFile(dir_ / "log");
  ASSERT_TRUE(code == 0 || code == 1) << log;
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  const nlohmann::json& first = report["mapper_attempts"].at(0);
  const int disagreeing =
      first["two_view_consistency"]["disagreeing_pairs"].get<int>();
  if (disagreeing == 0) {
    // Nothing to repair: the model passed as mapped.
    EXPECT_EQ(code, 0) << log;
    EXPECT_TRUE(report["repairs"].empty()) << report.dump(2);
    return;
  }
  ASSERT_EQ(report["repairs"].size(), 1u) << report.dump(2);
  const nlohmann::json& repair = report["repairs"][0];
  const std::string action = repair["action"];
  EXPECT_TRUE(action == "drop_pairs" || action == "narrow_window") << action;
  EXPECT_EQ(repair["disagreeing_pairs"].get<int>(), disagreeing);
  EXPECT_GE(repair["dropped_pairs"].get<int>(), disagreeing);
  EXPECT_EQ(
      repair["pairs_left"].get<int>() + repair["dropped_pairs"].get<int>(),
      report["matched_pairs"].get<int>());
  EXPECT_EQ(repair["window"].is_null(), action == "drop_pairs");
  EXPECT_NE(repair["trigger"].get<std::string>().find("two_view_consistency"),
            std::string::npos);
  EXPECT_TRUE(report["stages_s"].contains("repair"));
  if (code == 0) {
    EXPECT_EQ(repair["kept"], true) << report.dump(2);
    EXPECT_EQ(report["checks"]["passed"], true);
    EXPECT_EQ(report["checks"]["repaired"], true);
    EXPECT_EQ(first["kept"], false);
    EXPECT_EQ(report["two_view_consistency"]["disagreeing_pairs"], 0);
    EXPECT_TRUE(fs::exists(dir_ / "m.vlm"));
    EXPECT_NE(log.find("repair (" + action + ")"), std::string::npos) << log;
  } else {
    EXPECT_EQ(repair["kept"], false) << report.dump(2);
    EXPECT_EQ(report["checks"]["passed"], false);
    EXPECT_EQ(report["checks"]["model_written"], false);
    EXPECT_FALSE(fs::exists(dir_ / "m.vlm"));
    EXPECT_NE(log.find("vl-build: error: the model fails its checks"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("(repair " + action + ": discarded: "),
              std::string::npos)
        << log;
  }
}

// The aliased street (vl-synth --aliased) reproduces wrong distant matches
// without real data: with a window over the whole survey, pairs about one
// facade period (10 m, 55-70 video frames of the walk) apart disagree with
// the model. Held to 2% of the pairs, the model fails, is repaired without
// them and passes (exit 0), or is refused (exit 1, no model); either way
// the repair is in the report.
TEST_F(BuildToolTest, AliasedStreetIsRepairedOrRefused) {
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not installed";
  ASSERT_TRUE(RunSynth({"--aliased", "--length-m", "40"}, dir_ / "aliased"))
      << ReadFile(dir_ / "aliased.log");
  const int code = RunBuild(
      {"--dataset", (dir_ / "aliased" / "dataset.yaml").string(), "--out",
       (dir_ / "m.vlm").string(), "--report", (dir_ / "b.json").string(),
       "--frame-step", "5", "--window", "300", "--mapper-init", "0.95:8",
       "--max-disagreeing-fraction", "0.02", "--threads", "2"},
      dir_ / "log");
  const std::string log = ReadFile(dir_ / "log");
  ASSERT_TRUE(code == 0 || code == 1) << log;
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  const nlohmann::json& first =
      report["mapper_attempts"].at(0)["two_view_consistency"];
  // Wrong distant matches: more than the 2% allowed disagree.
  ASSERT_GT(first["disagreeing_pairs"].get<double>(),
            0.02 * first["pairs"].get<double>())
      << report.dump(2);
  ASSERT_EQ(report["repairs"].size(), 1u) << report.dump(2);
  const nlohmann::json& repair = report["repairs"][0];
  EXPECT_NE(repair["action"], "none");
  EXPECT_EQ(repair["disagreeing_pairs"], first["disagreeing_pairs"]);
  EXPECT_EQ(repair["kept"].get<bool>(), code == 0) << report.dump(2);
  EXPECT_EQ(fs::exists(dir_ / "m.vlm"), code == 0);
  EXPECT_EQ(report["checks"]["passed"].get<bool>(), code == 0);
  if (code == 1) {
    EXPECT_NE(log.find("(repair "), std::string::npos) << log;
  } else {
    EXPECT_LE(report["two_view_consistency"]["disagreeing_pairs"].get<double>(),
              0.02 * report["two_view_consistency"]["pairs"].get<double>());
  }
}

// A straight street aligned by its consumer GPS log alone (--align gps, the
// dataset's track): the fit leaves the roll about the street free and the
// tilt to the altitude noise, which the upright cameras fix, so the mapped
// cameras stand upright in the world (the synthetic camera pitches 3.4 deg).
TEST_F(BuildToolTest, GpsAlignedStreetStandsUpright) {
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not installed";
  ASSERT_TRUE(RunSynth({}, dir_ / "street")) << ReadFile(dir_ / "street.log");
  ASSERT_EQ(
      RunBuild({"--dataset", (dir_ / "street" / "dataset.yaml").string(),
                "--out", (dir_ / "m.vlm").string(), "--report",
                (dir_ / "b.json").string(), "--align", "gps", "--threads", "2"},
               dir_ / "log"),
      0)
      << ReadFile(dir_ / "log");
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(dir_ / "b.json"));
  EXPECT_EQ(report["alignment"]["method"], "gps");
  EXPECT_TRUE(report["alignment"].contains("levelled_deg"));
  const Model model = LoadModel(dir_ / "m.vlm");
  ASSERT_FALSE(model.frames.empty());
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (const ModelFrame& f : model.frames) {
    const Eigen::Quaterniond model_from_cam =
        f.cam_from_model.Inverse().rotation;
    up += model.world_from_model.rotation *
          (model_from_cam * -Eigen::Vector3d::UnitY());
  }
  const double tilt_deg =
      std::acos(std::clamp(up.normalized().z(), -1.0, 1.0)) * 180.0 / M_PI;
  std::printf("gps-aligned street: cameras' mean up %.2f deg from vertical\n",
              tilt_deg);
  EXPECT_LT(tilt_deg, 6.0);
}

TEST_F(BuildToolTest, BadMapperInitIsAUsageError) {
  EXPECT_EQ(
      RunBuild({"--dataset", "x.yaml", "--out", "m.vlm", "--mapper-init", "16"},
               dir_ / "log"),
      2);
  EXPECT_NE(ReadFile(dir_ / "log").find("--mapper-init"), std::string::npos);
}

}  // namespace
}  // namespace vl
