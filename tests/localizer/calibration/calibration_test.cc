#include "localizer/calibration/calibration.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/synth/board_render.h"
#include "localizer/base/error.h"
#include "localizer/dataset/frame_source.h"
#include "tests/localizer/calibration/board_views.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

// A phone-like lens: mild barrel distortion, principal point off centre.
Camera PhoneCamera() {
  Camera c = Camera::Pinhole(640, 480, 520.0, 520.0, 322.0, 237.5);
  c.model = Camera::Model::kOpenCV;
  c.k1 = -0.12;
  c.k2 = 0.05;
  return c;
}

CalibrationResult CalibrateFolder(const fs::path& dir,
                                  const CalibrationBoard& board,
                                  const CalibrationOptions& options) {
  FrameSourceOptions source_options;
  source_options.fps = 1.0;
  const auto source = OpenFrameSource(dir.string(), source_options);
  return Calibrate(*source, board, options);
}

void ExpectCameraNear(const Camera& c, const Camera& truth, double focal_rel,
                      double k1_abs) {
  EXPECT_NEAR(c.fx / truth.fx, 1.0, focal_rel);
  EXPECT_NEAR(c.fy / truth.fy, 1.0, focal_rel);
  EXPECT_NEAR(c.cx, truth.cx, 2.0);
  EXPECT_NEAR(c.cy, truth.cy, 2.0);
  EXPECT_NEAR(c.k1, truth.k1, k1_abs);
  // The fitted model maps the image as the true one does.
  for (const Eigen::Vector2d& uv :
       {Eigen::Vector2d(20, 20), Eigen::Vector2d(600, 450),
        Eigen::Vector2d(320, 240)}) {
    EXPECT_LT((truth.Project(c.Unproject(uv)).value() - uv).norm(), 1.0)
        << uv.transpose() << " fitted fx " << c.fx << " fy " << c.fy << " cx "
        << c.cx << " cy " << c.cy << " k1 " << c.k1 << " k2 " << c.k2;
  }
}

TEST(Calibration, CheckerboardRecoversFocalLengthAndDistortion) {
  const CalibrationBoard board =
      CalibrationBoard::Parse("checkerboard:9x7:0.03");
  const Camera truth = PhoneCamera();
  const fs::path dir =
      testing::WriteBoardViews("checker", synth::BoardRenderer(truth, board),
                               synth::BoardViewPoses(board, 14, 0.42));
  const CalibrationResult result = CalibrateFolder(dir, board, {});
  EXPECT_EQ(result.views_examined, 14);
  EXPECT_EQ(result.views_used, 14);
  EXPECT_EQ(result.views_rejected, 0);
  EXPECT_LT(result.rms_px, 0.3);
  const Camera& c = result.camera;
  EXPECT_EQ(c.model, Camera::Model::kOpenCV);
  EXPECT_EQ(c.source, "calibration");
  EXPECT_DOUBLE_EQ(c.rms_px, result.rms_px);
  EXPECT_EQ(c.width, truth.width);
  EXPECT_EQ(c.height, truth.height);
  ExpectCameraNear(c, truth, 0.005, 0.01);
  fs::remove_all(dir);
}

TEST(Calibration, PinholeModelFitsNoDistortion) {
  const CalibrationBoard board =
      CalibrationBoard::Parse("checkerboard:9x7:0.03");
  const Camera truth = Camera::Pinhole(640, 480, 480.0, 480.0, 318.0, 241.0);
  const fs::path dir =
      testing::WriteBoardViews("pinhole", synth::BoardRenderer(truth, board),
                               synth::BoardViewPoses(board, 10, 0.45));
  CalibrationOptions options;
  options.model = Camera::Model::kPinhole;
  const CalibrationResult result = CalibrateFolder(dir, board, options);
  EXPECT_LT(result.rms_px, 0.3);
  EXPECT_EQ(result.camera.model, Camera::Model::kPinhole);
  EXPECT_EQ(result.camera.k1, 0.0);
  ExpectCameraNear(result.camera, truth, 0.005, 1e-12);
  fs::remove_all(dir);
}

TEST(Calibration, CharucoBoard) {
  const CalibrationBoard board =
      CalibrationBoard::Parse("charuco:7x5:0.04:0.03");
  const Camera truth = PhoneCamera();
  const fs::path dir = testing::WriteBoardViews(
      "charuco", synth::BoardRenderer(truth, board),
      synth::BoardViewPoses(board, 16, 0.4, {.reach = 0.4}));
  const CalibrationResult result = CalibrateFolder(dir, board, {});
  EXPECT_GE(result.views_used, 10);
  EXPECT_LT(result.rms_px, 0.3);
  ExpectCameraNear(result.camera, truth, 0.01, 0.02);
  const std::string report = CalibrationReportJson(result, board);
  EXPECT_NE(report.find("\"views_used\""), std::string::npos);
  EXPECT_NE(report.find("charuco:7x5:0.04:0.03"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Calibration, TooFewBoardsNamesTheSource) {
  const CalibrationBoard board =
      CalibrationBoard::Parse("checkerboard:9x7:0.03");
  // Four views of the board, the rest blank.
  const fs::path dir = testing::WriteBoardViews(
      "few", synth::BoardRenderer(PhoneCamera(), board),
      synth::BoardViewPoses(board, 4, 0.42));
  for (int i = 0; i < 6; ++i) {
    cv::imwrite((dir / ("blank_" + std::to_string(i) + ".png")).string(),
                cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  }
  try {
    CalibrateFolder(dir, board, {});
    ADD_FAILURE() << "no error for 4 views of the board";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir.string()), std::string::npos) << what;
    EXPECT_NE(what.find("seen in 4 of 10"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

TEST(Calibration, OptionsCheck) {
  CalibrationOptions options;
  EXPECT_NO_THROW(options.Check());
  options.min_views = 2;
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.max_views = options.min_views - 1;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(Calibration, BoardParsing) {
  const CalibrationBoard b = CalibrationBoard::Parse("checkerboard:10x7:0.025");
  EXPECT_EQ(b.type, CalibrationBoard::Type::kCheckerboard);
  EXPECT_EQ(b.columns, 10);
  EXPECT_EQ(b.rows, 7);
  EXPECT_DOUBLE_EQ(b.square_m, 0.025);
  EXPECT_EQ(b.Corners().size(), 9u * 6u);
  EXPECT_EQ(b.Name(), "checkerboard:10x7:0.025");
  const CalibrationBoard c = CalibrationBoard::Parse("charuco:5x7:0.04:0.03");
  EXPECT_EQ(c.type, CalibrationBoard::Type::kCharuco);
  EXPECT_DOUBLE_EQ(c.marker_m, 0.03);
  for (const char* bad :
       {"", "checkerboard", "checkerboard:9x:0.03", "checkerboard:2x5:0.03",
        "checkerboard:9x7:-1", "checkerboard:9x7x2:0.03",
        "checkerboard:9x7a:0.03", "checkerboard:9x7:abc", "charuco:5x7:0.04",
        "charuco:5x7:0.04:0.05", "dots:5x7:0.04"}) {
    EXPECT_THROW(CalibrationBoard::Parse(bad), UsageError) << bad;
  }
}

}  // namespace
}  // namespace vl
