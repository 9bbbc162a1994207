// The vl-synth command line: exit codes for bad input (docs/command_line.md)
// and an end-to-end --quick run that must produce every output; vl-synth-check
// on a quick street.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/tum.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/base/run_tool.h"
#include "tests/localizer/base/temp_dir.h"

namespace {

namespace fs = std::filesystem;

const std::string kTool = vl::testing_util::ToolPath("vl-synth").string();
const std::string kCheckTool =
    vl::testing_util::ToolPath("vl-synth-check").string();

using vl::testing_util::RunTool;

int Synth(const std::vector<std::string>& args) {
  return RunTool(kTool, args).exit_code;
}

TEST(VlSynthCli, HelpExitsZero) { EXPECT_EQ(Synth({"--help"}), 0); }

TEST(VlSynthCli, UsageErrorsExitTwo) {
  const std::string out =
      (vl::testing_util::TempDir("vl_synth_cli") / "usage").string();
  EXPECT_EQ(Synth({"--world", "moon", "--out", out}), 2);
  EXPECT_EQ(Synth({"--out", out}), 2);         // No --world.
  EXPECT_EQ(Synth({"--world", "street"}), 2);  // No --out.
  EXPECT_EQ(Synth({"--world", "street", "--out", out, "--size", "640"}), 2);
  EXPECT_EQ(Synth({"--world", "street", "--out", out, "--size", "641x360"}), 2);
  EXPECT_EQ(Synth({"--world", "street", "--out", out, "--size", "0x0"}), 2);
  EXPECT_EQ(Synth({"--world", "street", "--out", out, "--fps", "-3"}), 2);
  EXPECT_EQ(Synth({"--world", "street", "--out", out, "--length-m", "1"}), 2);
  EXPECT_EQ(Synth({"--world", "street", "--out", out, "--bogus"}), 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(VlSynthCli, UnwritableOutputExitsOne) {
  // /proc refuses new folders even to root.
  EXPECT_EQ(
      Synth({"--world", "street", "--quick", "--out", "/proc/vl_synth_no"}), 1);
  const fs::path file = vl::testing_util::TempDir("vl_synth_cli") / "file";
  std::ofstream(file.string()) << "x";
  EXPECT_EQ(Synth({"--world", "street", "--quick", "--out", file.string()}), 1);
  fs::remove(file);
}

TEST(VlSynthCli, QuickRunWritesEveryOutputAndRefusesToOverwrite) {
  const fs::path out = vl::testing_util::TempDir("vl_synth_cli") / "quick";
  ASSERT_EQ(Synth({"--world", "street", "--quick", "--size", "320x180",
                   "--threads", "2", "--out", out.string()}),
            0);
  for (const char* f :
       {"dataset.yaml", "camera.yaml", "survey.mp4", "survey_gt.txt",
        "survey.gpx", "query_same_day.mp4", "query_same_day_gt.txt",
        "query_same_day_clicks.csv", "query_different_day.mp4",
        "query_different_day_gt.txt", "query_different_day_clicks.csv",
        "control_points.csv", "landmarks.csv", "path.csv", "marks_truth.csv",
        "marks_times.txt", "marks_gt.txt"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  const vl::DatasetManifest m = vl::ReadDatasetManifest(out / "dataset.yaml");
  const vl::Camera cam = vl::ReadCameraYaml(m.camera);
  EXPECT_EQ(cam.width, 320);
  EXPECT_EQ(cam.height, 180);
  ASSERT_EQ(m.queries.size(), 3u);
  EXPECT_EQ(m.queries[0].name, "same-day");
  EXPECT_EQ(m.queries[1].name, "different-day");
  EXPECT_EQ(m.queries[2].name, "marks");
  EXPECT_EQ(m.queries[2].kind, "intermittent");
  ASSERT_TRUE(m.marks.has_value());
  EXPECT_DOUBLE_EQ(m.marks->spacing_m, 1.524);
  const vl::Trajectory marks_gt = vl::ReadTum(m.queries[2].ground_truth);
  int photos = 0;
  for (const auto& e : fs::directory_iterator(m.marks->photos)) {
    photos += e.path().extension() == ".jpg";
  }
  EXPECT_EQ(photos, static_cast<int>(marks_gt.size()));
  EXPECT_GE(photos, 5);
  const vl::GpxTrack gps = vl::ReadGpx(m.survey.gps);
  EXPECT_GE(gps.points.size(), 5u);
  const std::string truth = vl::ReadFile(out / "marks_truth.csv");
  EXPECT_NE(truth.find(",skipped"), std::string::npos);
  EXPECT_NE(truth.find(",duplicate"), std::string::npos);

  // An existing dataset is kept unless --force.
  const std::string before = vl::ReadFile(out / "survey_gt.txt");
  EXPECT_EQ(Synth({"--world", "street", "--quick", "--size", "320x180",
                   "--seed", "2", "--out", out.string()}),
            1);
  EXPECT_EQ(vl::ReadFile(out / "survey_gt.txt"), before);
  fs::remove_all(out);
}

// The ground-truth check end to end: COLMAP's own pipeline on the
// quick street's survey frames agrees with the ground truth to < 5 cm.
TEST(VlSynthCheck, QuickStreetGroundTruthAgreesWithColmap) {
  const fs::path out = vl::testing_util::TempDir("vl_synth_cli") / "check";
  ASSERT_EQ(Synth({"--world", "street", "--quick", "--survey-only", "--threads",
                   "2", "--out", out.string()}),
            0);
  const vl::ProcessResult r =
      RunTool(kCheckTool, {"--dataset", (out / "dataset.yaml").string(),
                           "--step", "4", "--threads", "2"});
  const std::string output = r.stdout_text + r.stderr_text;
  ASSERT_EQ(r.signal, 0) << output;
  EXPECT_EQ(r.exit_code, 0) << output;
  EXPECT_NE(output.find("PASS: median"), std::string::npos) << output;
  fs::remove_all(out);
}

TEST(VlSynthCheck, MissingDatasetFailsWithItsName) {
  const vl::ProcessResult r =
      RunTool(kCheckTool, {"--dataset", "/nonexistent/dataset.yaml"});
  ASSERT_EQ(r.signal, 0);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.stdout_text + r.stderr_text).find("/nonexistent/dataset.yaml"),
            std::string::npos);
}

}  // namespace
