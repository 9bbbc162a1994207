#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/base/progress.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/geometry/camera.h"

namespace vl {

// A flat calibration target, as `vl-calibrate --board` names it.
struct CalibrationBoard {
  enum class Type { kCheckerboard, kCharuco };
  Type type = Type::kCheckerboard;
  int columns = 0;        // Squares across.
  int rows = 0;           // Squares down.
  double square_m = 0.0;  // Side of a square, metres.
  double marker_m = 0.0;  // Side of a ChArUco marker, metres.
  // ChArUco's ArUco dictionary (OpenCV's name, e.g. DICT_4X4_50).
  std::string dictionary = "DICT_4X4_50";

  // "checkerboard:COLSxROWS:SQUARE_M" or
  // "charuco:COLSxROWS:SQUARE_M:MARKER_M" (COLS and ROWS count squares);
  // throws UsageError naming the problem.
  static CalibrationBoard Parse(const std::string& text);
  // The corners found in views: the (columns - 1) x (rows - 1) inner corners,
  // row by row, in board metres (z = 0).
  std::vector<Eigen::Vector3d> Corners() const;
  std::string Name() const;  // As Parse reads it.
};

struct CalibrationOptions {
  // PINHOLE or OPENCV (k1 k2 p1 p2, and k3 with estimate_k3).
  Camera::Model model = Camera::Model::kOpenCV;
  // OPENCV: fit k3 as well; for wide lenses (a phone's mild distortion
  // over-fits it, trading k3 against k1 and k2).
  bool estimate_k3 = false;
  int max_views = 40;  // Views used at most, spread over the input.
  int min_views = 8;   // Fewer views showing the board is an error.
  // Frames examined per view used at most: frames are sampled evenly.
  int frames_per_view = 3;
  // A view whose reprojection RMS exceeds both this (pixels) and three times
  // the median view's is dropped and the calibration redone.
  double max_view_rms_px = 0.5;
  void Check() const;  // Throws ConfigError.
};

struct CalibrationView {
  int frame = 0;        // Frame index in the source.
  int corners = 0;      // Board corners found.
  double rms_px = 0.0;  // Reprojection RMS of this view, pixels.
  bool used = false;    // In the final calibration.
};

struct CalibrationResult {
  Camera camera;           // source "calibration", rms_px set.
  double rms_px = 0.0;     // Reprojection RMS over the used views, pixels.
  int views_examined = 0;  // Frames looked at for the board.
  int views_used = 0;      // In the final calibration.
  int views_rejected = 0;  // Examined but not used: no board, an outlier.
  std::vector<CalibrationView> views;  // Every view showing the board.
};

// Calibrates the camera of `source`'s (upright) frames from views of
// `board`. Throws FileError naming the source when fewer than min_views show
// the board or the fit fails.
CalibrationResult Calibrate(FrameSource& source, const CalibrationBoard& board,
                            const CalibrationOptions& options,
                            const ProgressCallback& progress = {});

// `vl-calibrate --report`: rms_px, views_used, views_rejected,
// views_examined, the board, the camera (camera.yaml's keys) and every view.
std::string CalibrationReportJson(const CalibrationResult& result,
                                  const CalibrationBoard& board);

}  // namespace vl
