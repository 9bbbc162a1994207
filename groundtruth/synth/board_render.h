#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "localizer/calibration/calibration.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl::synth {

struct BoardRenderOptions {
  int supersample = 3;       // Samples per pixel side, area-averaged.
  int texture_px = 120;      // Texture pixels per board square.
  uint8_t white = 255;       // The board's light squares and margin (grey).
  uint8_t black = 0;         // Its dark squares and ChArUco markers.
  uint8_t background = 128;  // The plane beyond the board.
  void Check() const;        // Throws ConfigError.
};

// Pictures of a flat calibration board (checkerboard, or ChArUco in OpenCV's
// drawing) as a known camera sees it: the board with one square of margin,
// projected by the homography of a pose, then distorted through the camera's
// own model; antialiased by rendering at `supersample` times the resolution
// and averaging.
class BoardRenderer {
 public:
  BoardRenderer(const Camera& camera, const CalibrationBoard& board,
                const BoardRenderOptions& options = {});
  // 8-bit grey, the camera's size.
  cv::Mat Render(const Rigid3d& cam_from_board) const;

 private:
  Camera camera_;
  BoardRenderOptions options_;
  cv::Mat texture_;  // The board with one square of margin.
  // Board metres (x, y, 1) of a texture pixel (j, i, 1).
  cv::Matx33d board_from_texture_;
  // For each pixel of the supersampled distorted image, where it is in the
  // supersampled undistorted one.
  cv::Mat map_x_, map_y_;
};

// Held views around a board: view i of n at angle a = 2 pi i / n swings the
// board by yaw_rad cos(a) about its y axis, pitch_rad sin(a) about its x axis
// and roll_rad sin(3a) about its normal, and pushes its centre off the
// optical axis towards the image's edges and corners.
struct BoardViewOptions {
  double yaw_rad = 0.6;
  double pitch_rad = 0.5;
  double roll_rad = 0.15;
  // The board's centre up to reach x distance across the optical axis, and
  // vertical_reach times that up and down.
  double reach = 0.18;
  double vertical_reach = 0.72;
  // Every near_every-th view (the first among them) at near_reach instead,
  // the board near the image's centre; 0: none.
  int near_every = 0;
  double near_reach = 0.08;
  void Check() const;  // Throws ConfigError.
};

// `count` cam_from_board poses from in front of the board, about
// `distance_m` away (varying by 15%). The defaults keep a 9x7 board of 3 cm
// squares whole at 0.42 m in a 640 px wide image of f = 520 px.
std::vector<Rigid3d> BoardViewPoses(const CalibrationBoard& board, int count,
                                    double distance_m,
                                    const BoardViewOptions& options = {});

}  // namespace vl::synth
