// End-to-end: vl-calibrate on a folder of rendered board views, and its exit
// codes and one-line errors on bad input.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/synth/board_render.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/geometry/camera.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/calibration/board_views.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

ProcessResult Calibrate(std::vector<std::string> args) {
  ProcessOptions options;
  options.argv = {vl::testing_util::ToolPath("vl-calibrate").string()};
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.capture_stdout = true;
  options.capture_stderr = true;
  return RunProcess(options);
}

class VlCalibrateTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Camera truth = Camera::Pinhole(640, 480, 520.0, 520.0, 322.0, 237.5);
    truth.model = Camera::Model::kOpenCV;
    truth.k1 = -0.12;
    truth.k2 = 0.05;
    truth_ = new Camera(truth);
    const CalibrationBoard board =
        CalibrationBoard::Parse("checkerboard:9x7:0.03");
    // One folder per process: ctest runs this suite's tests in parallel.
    views_ = new fs::path(
        testing::WriteBoardViews("tool_" + std::to_string(::getpid()),
                                 synth::BoardRenderer(truth, board),
                                 synth::BoardViewPoses(board, 12, 0.42)));
    blank_ = new fs::path(*views_ / "blank");
    fs::create_directories(*blank_);
    for (int i = 0; i < 8; ++i) {
      cv::imwrite((*blank_ / ("IMG_" + std::to_string(i) + ".png")).string(),
                  cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*views_);
    delete views_;
    delete blank_;
    delete truth_;
  }
  static std::string Out(const std::string& name) {
    return (*views_ / "out" / name).string();
  }

  static fs::path* views_;
  static fs::path* blank_;
  static Camera* truth_;
};
fs::path* VlCalibrateTool::views_ = nullptr;
fs::path* VlCalibrateTool::blank_ = nullptr;
Camera* VlCalibrateTool::truth_ = nullptr;

TEST_F(VlCalibrateTool, WritesCameraYamlAndReport) {
  const ProcessResult r =
      Calibrate({views_->string(), "--board", "checkerboard:9x7:0.03", "--out",
                 Out("camera.yaml"), "--report", Out("calib.json")});
  ASSERT_TRUE(r.ok()) << r.Describe() << ": " << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("rms"), std::string::npos) << r.stdout_text;
  const Camera c = ReadCameraYaml(Out("camera.yaml"));
  EXPECT_EQ(c.model, Camera::Model::kOpenCV);
  EXPECT_EQ(c.source, "calibration");
  EXPECT_GT(c.rms_px, 0.0);
  EXPECT_LT(c.rms_px, 0.3);
  EXPECT_NEAR(c.fx / truth_->fx, 1.0, 0.005);
  EXPECT_NEAR(c.k1, truth_->k1, 0.01);
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(Out("calib.json")));
  EXPECT_DOUBLE_EQ(report.at("rms_px").get<double>(), c.rms_px);
  EXPECT_EQ(report.at("views_used").get<int>(), 12);
  EXPECT_EQ(report.at("views_rejected").get<int>(), 0);
  EXPECT_DOUBLE_EQ(report.at("camera").at("fx").get<double>(), c.fx);
}

TEST_F(VlCalibrateTool, NoBoardIsOneLineErrorAndWritesNothing) {
  const ProcessResult r =
      Calibrate({blank_->string(), "--board", "checkerboard:9x7:0.03", "--out",
                 Out("blank.yaml"), "--report", Out("blank.json")});
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  // Progress lines, then the error as the one last line.
  const std::string& err = r.stderr_text;
  ASSERT_FALSE(err.empty());
  ASSERT_EQ(err.back(), '\n');
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  EXPECT_EQ(last.rfind("vl-calibrate: error: " + blank_->string() + ": ", 0),
            0u)
      << err;
  EXPECT_NE(last.find("seen in 0 of 8"), std::string::npos) << err;
  EXPECT_EQ(err.find("error: "), err.rfind("error: ")) << err;  // Only one.
  EXPECT_FALSE(fs::exists(Out("blank.yaml")));
  EXPECT_FALSE(fs::exists(Out("blank.json")));
}

TEST_F(VlCalibrateTool, TooFewViewsIsAnError) {
  const ProcessResult r =
      Calibrate({views_->string(), "--board", "checkerboard:9x7:0.03", "--out",
                 Out("few.yaml"), "--min-views", "20", "--max-views", "40"});
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("seen in 12 of 12"), std::string::npos)
      << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("at least 20"), std::string::npos);
  EXPECT_FALSE(fs::exists(Out("few.yaml")));
}

TEST_F(VlCalibrateTool, BadCommandLinesExit2) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{
           {views_->string(), "--board", "dots:9x7:0.03", "--out",
            Out("x.yaml")},
           {views_->string(), "--board", "checkerboard:9x7:0.03", "--out",
            Out("x.yaml"), "--model", "FISHEYE"},
           {views_->string(), "--out", Out("x.yaml")}}) {
    const ProcessResult r = Calibrate(args);
    EXPECT_EQ(r.exit_code, 2) << args[2] << ": " << r.stderr_text;
  }
  EXPECT_FALSE(fs::exists(Out("x.yaml")));
}

}  // namespace
}  // namespace vl
