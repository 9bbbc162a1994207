// vl-calibrate: camera intrinsics and lens distortion from a video or a photo
// folder of a checkerboard or ChArUco board, written as camera.yaml.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/tool_main.h"
#include "localizer/calibration/calibration.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/geometry/camera.h"

namespace {

void PrintSummary(const std::string& out, const vl::CalibrationResult& r) {
  const vl::Camera& c = r.camera;
  std::printf(
      "vl-calibrate: %s: %s %dx%d fx %.2f fy %.2f cx %.2f cy %.2f k1 %.5f "
      "k2 %.5f; rms %.3f px from %d views (%d of %d examined rejected)\n",
      out.c_str(), c.ModelName().c_str(), c.width, c.height, c.fx, c.fy, c.cx,
      c.cy, c.k1, c.k2, r.rms_px, r.views_used, r.views_rejected,
      r.views_examined);
}

int Main(int argc, char** argv) {
  CLI::App app{
      "Calibrates a camera from a video or photo folder of a flat board "
      "(OpenCV's calibration; ChArUco through OpenCV contrib's aruco) and "
      "writes camera.yaml for the frames as delivered upright."};
  std::string input, board_text, out, report, model = "OPENCV";
  std::string log_level = "warn";
  vl::CalibrationOptions options;
  std::string dictionary = vl::CalibrationBoard().dictionary;
  app.add_option("input", input, "Video file or folder of photos")->required();
  app.add_option("--board", board_text,
                 "checkerboard:COLSxROWS:SQUARE_M or "
                 "charuco:COLSxROWS:SQUARE_M:MARKER_M (COLS x ROWS squares, "
                 "sides in metres)")
      ->required();
  app.add_option("--out", out, "camera.yaml to write")->required();
  app.add_option("--report", report,
                 "CALIB.json: rms_px, views_used, views_rejected, camera");
  app.add_option("--model", model,
                 "PINHOLE or OPENCV (k1 k2 p1 p2, and k3 with --k3)")
      ->capture_default_str();
  app.add_flag("--k3", options.estimate_k3, "OPENCV: fit k3 too (wide lenses)");
  app.add_option("--max-views", options.max_views,
                 "Views used at most, spread over the input")
      ->capture_default_str();
  app.add_option("--min-views", options.min_views,
                 "Fewer views showing the board is an error")
      ->capture_default_str();
  app.add_option("--dictionary", dictionary,
                 "ChArUco: OpenCV's ArUco dictionary")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "warn | info | debug")
      ->capture_default_str();
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(log_level);
  vl::CalibrationBoard board = vl::CalibrationBoard::Parse(board_text);
  board.dictionary = dictionary;
  const auto parsed_model = vl::CameraModelFromName(model);
  if (!parsed_model || *parsed_model == vl::Camera::Model::kFisheye)
    throw vl::UsageError("--model must be PINHOLE or OPENCV, not '" + model +
                         "'");
  options.model = *parsed_model;
  options.Check();
  for (const std::string& path : {out, report}) {
    if (!path.empty())
      vl::EnsureWritableDirectory(
          std::filesystem::absolute(path).parent_path());
  }

  // Photos carry no frame times; calibration needs none.
  vl::FrameSourceOptions source_options;
  source_options.fps = 1.0;
  const std::unique_ptr<vl::FrameSource> source =
      vl::OpenFrameSource(input, source_options);
  const vl::CalibrationResult result =
      vl::Calibrate(*source, board, options, vl::ConsoleProgress());
  // The report first: camera.yaml is what other tools take as done.
  if (!report.empty())
    vl::WriteFileAtomic(report, vl::CalibrationReportJson(result, board));
  vl::WriteCameraYaml(out, result.camera);
  PrintSummary(out, result);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-calibrate", [&] { return Main(argc, argv); });
}
