#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "localizer/calibration/calibration.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl::testing {

// Pictures of a flat calibration board as a known camera sees it: the board
// drawn flat (OpenCV's drawing for ChArUco), projected by the homography of a
// pose, then distorted through the camera's own model; antialiased by
// rendering at three times the resolution and averaging.
class BoardRenderer {
 public:
  BoardRenderer(const Camera& camera, const CalibrationBoard& board);
  // 8-bit grey, the camera's size; the plane beyond the board is mid grey.
  cv::Mat Render(const Rigid3d& cam_from_board) const;

 private:
  Camera camera_;
  cv::Mat texture_;  // The board with one square of white margin.
  // Board metres (x, y, 1) of a texture pixel (j, i, 1).
  cv::Matx33d board_from_texture_;
  // For each pixel of the supersampled distorted image, where it is in the
  // supersampled undistorted one.
  cv::Mat map_x_, map_y_;
};

// `count` views from in front of the board, about `distance_m` away, tilted
// up to ~35 degrees, the board's centre up to `reach` x distance_m off the
// optical axis (0.18 keeps a 9x7 board of 3 cm squares whole at 0.42 m in a
// 640 px wide image of f = 520 px; ChArUco boards may leave the image).
std::vector<Rigid3d> BoardViewPoses(const CalibrationBoard& board, int count,
                                    double distance_m, double reach = 0.18);

// A fresh folder `name` under the test temp directory holding one PNG per
// pose (view_0.png, ...).
std::filesystem::path WriteBoardViews(const std::string& name,
                                      const BoardRenderer& renderer,
                                      const std::vector<Rigid3d>& poses);

}  // namespace vl::testing
