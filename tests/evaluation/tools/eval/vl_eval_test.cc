// Runs the vl-eval binary: exit codes, formats, side-by-side estimates and the
// --json schema (docs/evaluation.md).
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/geometry/trajectory_io.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

Trajectory Path(int n, double z_offset) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    StampedPose p;
    p.t = 0.05 * i;
    p.world_from_cam =
        Rigid3d(Eigen::Quaterniond(
                    Eigen::AngleAxisd(0.02 * i, Eigen::Vector3d::UnitY())),
                Eigen::Vector3d(0.3 * i, std::cos(0.2 * i), z_offset));
    p.name = std::to_string(i) + ".png";
    t.push_back(p);
  }
  return t;
}

class VlEval : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing_util::TempDir("vl_eval_tool"); }
  // Runs vl-eval with `args` split at blanks (the test's paths have none): no
  // shell.
  int Run(const std::string& args) {
    ProcessOptions options;
    options.argv = {vl::testing_util::ToolPath("vl-eval").string()};
    std::istringstream in(args);
    for (std::string word; in >> word;) options.argv.push_back(word);
    options.capture_stdout = options.capture_stderr = true;
    const ProcessResult result = RunProcess(options);
    out_ = result.stdout_text;
    err_ = result.stderr_text;
    return result.exit_code;
  }
  std::string P(const std::string& name) const {
    return (dir_ / name).string();
  }
  nlohmann::json Json(const std::string& name) const {
    return nlohmann::json::parse(ReadFile(dir_ / name));
  }
  fs::path dir_;
  std::string out_, err_;
};

TEST_F(VlEval, ExitCodes) {
  EXPECT_EQ(Run("--help"), 0);
  EXPECT_NE(out_.find("--delta-unit"), std::string::npos);
  EXPECT_EQ(Run(""), 2);
  WriteTrajectory(P("gt.txt"), Path(10, 0), TrajectoryFormat::kTum);
  EXPECT_EQ(Run(P("gt.txt") + " " + P("missing.txt")), 2);
  EXPECT_EQ(Run(P("gt.txt") + " " + P("gt.txt") + " --align affine"), 2);
  EXPECT_EQ(Run(P("gt.txt") + " " + P("gt.txt") + " --bins 0.5"), 2);
  std::ofstream(P("bad.txt")) << "0 1 2\n";
  EXPECT_EQ(Run(P("gt.txt") + " " + P("bad.txt")), 1);
  EXPECT_NE(err_.find("bad.txt"), std::string::npos) << err_;
  EXPECT_NE(err_.find("line 1"), std::string::npos) << err_;
}

TEST_F(VlEval, SideBySideJson) {
  WriteTrajectory(P("gt.txt"), Path(40, 0), TrajectoryFormat::kTum);
  WriteTrajectory(P("a.txt"), Path(40, 0.05), TrajectoryFormat::kTum);
  WriteTrajectory(P("b.txt"), Path(20, 0.5), TrajectoryFormat::kTum);
  ASSERT_EQ(Run(P("gt.txt") + " " + P("a.txt") + " " + P("b.txt") +
                " --delta 0.5 --delta-unit m --bins 0.1:1,1:5 --json " +
                P("eval.json")),
            0)
      << err_;
  EXPECT_NE(out_.find("a "), std::string::npos) << out_;
  const nlohmann::json j = Json("eval.json");
  ASSERT_EQ(j["estimates"].size(), 2u);
  EXPECT_EQ(j["options"]["delta_unit"], "m");
  const nlohmann::json& a = j["estimates"][0];
  const nlohmann::json& b = j["estimates"][1];
  EXPECT_EQ(a["name"], "a");
  EXPECT_EQ(a["matched"], 40);
  EXPECT_NEAR(a["ape"]["rmse"].get<double>(), 0.05, 1e-8);
  EXPECT_NEAR(b["ape"]["median"].get<double>(), 0.5, 1e-8);
  EXPECT_EQ(b["matched"], 20);
  EXPECT_NEAR(a["recall"]["bins"][0]["fraction"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(b["recall"]["bins"][0]["fraction"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(b["recall"]["bins"][1]["fraction"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(a["rpe"]["rmse"].get<double>(), 0.0, 1e-8);
  EXPECT_GT(a["rpe"]["pairs"].get<int>(), 3);
}

TEST_F(VlEval, ReportAsVlBenchWritesIt) {
  WriteTrajectory(P("gt.txt"), Path(40, 0), TrajectoryFormat::kTum);
  WriteTrajectory(P("a.txt"), Path(40, 0.05), TrajectoryFormat::kTum);
  WriteTrajectory(P("b.txt"), Path(20, 0.5), TrajectoryFormat::kTum);
  ASSERT_EQ(Run(P("gt.txt") + " " + P("a.txt") + " " + P("b.txt") +
                " --report " + P("report")),
            0)
      << err_;
  EXPECT_TRUE(fs::exists(dir_ / "report" / "report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "report" / "report.md"));
  const nlohmann::json j = Json("report/results.json");
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["id"], "a");
  EXPECT_EQ(j["runs"][0]["dataset"], "gt");
  EXPECT_NEAR(j["runs"][0]["position_error_m"]["median"].get<double>(), 0.05,
              1e-8);
  EXPECT_NEAR(j["runs"][1]["coverage"].get<double>(), 0.5, 1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "report" / "b-errors.csv"));
  const std::string md = ReadFile(dir_ / "report" / "report.md");
  EXPECT_NE(md.find("0.050"), std::string::npos) << md;
}

TEST_F(VlEval, KittiByLineAndSim3) {
  // A KITTI estimate at half scale, paired line by line, aligned with Sim3.
  Trajectory est = Path(25, 0);
  for (StampedPose& p : est) p.world_from_cam.translation *= 0.5;
  WriteKitti(P("gt.kitti"), Path(25, 0));
  WriteKitti(P("est.kitti"), est);
  ASSERT_EQ(Run(P("gt.kitti") + " " + P("est.kitti") +
                " --format kitti --align sim3 --json " + P("k.json")),
            0)
      << err_;
  const nlohmann::json e = Json("k.json")["estimates"][0];
  EXPECT_EQ(e["matched"], 25);
  EXPECT_EQ(e["alignment"]["method"], "sim3");
  EXPECT_NEAR(e["alignment"]["scale"].get<double>(), 2.0, 1e-6);
  EXPECT_LT(e["ape"]["max"].get<double>(), 1e-6);
  EXPECT_TRUE(e.contains("rpe_aligned"));
  // Fewer lines than the ground truth cannot pair by line: exit 1.
  Trajectory shorter(est.begin(), est.begin() + 10);
  WriteKitti(P("short.kitti"), shorter);
  EXPECT_EQ(Run(P("gt.kitti") + " " + P("short.kitti") + " --format kitti"), 1);
  EXPECT_NE(err_.find("as many poses"), std::string::npos) << err_;
}

TEST_F(VlEval, TumGroundTruthAgainstKittiWithTimes) {
  WriteTrajectory(P("gt.txt"), Path(30, 0), TrajectoryFormat::kTum);
  Trajectory est(Path(30, 0.2));
  est.erase(est.begin(), est.begin() + 10);  // Frames 10-29 only.
  WriteTrajectory(P("est.txt"), est, TrajectoryFormat::kKitti);
  ASSERT_EQ(Run(P("gt.txt") + " " + P("est.txt") +
                " --gt-format tum --format kitti --times " +
                P("est.times.txt") + " --json " + P("t.json")),
            0)
      << err_;
  const nlohmann::json e = Json("t.json")["estimates"][0];
  EXPECT_EQ(e["matched"], 20);
  EXPECT_NEAR(e["ape"]["mean"].get<double>(), 0.2, 1e-6);
}

TEST_F(VlEval, UnpairedEstimateFailsAfterWritingTheOthers) {
  WriteTrajectory(P("gt.txt"), Path(10, 0), TrajectoryFormat::kTum);
  Trajectory late = Path(10, 0);
  for (StampedPose& p : late) p.t += 100.0;
  WriteTrajectory(P("late.txt"), late, TrajectoryFormat::kTum);
  EXPECT_EQ(Run(P("gt.txt") + " " + P("gt.txt") + " " + P("late.txt") +
                " --json " + P("j.json")),
            1);
  EXPECT_NE(err_.find("late.txt"), std::string::npos) << err_;
  const nlohmann::json j = Json("j.json");
  EXPECT_EQ(j["estimates"][0]["status"], "ok");
  EXPECT_NE(j["estimates"][1]["status"], "ok");
}

}  // namespace
}  // namespace vl
