#include "tests/localizer/calibration/board_views.h"

#include <cmath>

#include <Eigen/Geometry>

#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vl::testing {
namespace {

constexpr int kSupersample = 3;  // Samples per pixel side.
constexpr int kTexturePx = 120;  // Texture pixels per board square.
constexpr uint8_t kBackground = 128;

cv::Mat CheckerTexture(const CalibrationBoard& board) {
  cv::Mat t((board.rows + 2) * kTexturePx, (board.columns + 2) * kTexturePx,
            CV_8U, cv::Scalar(255));
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.columns; ++c) {
      if ((r + c) % 2 != 0) continue;
      cv::rectangle(t,
                    cv::Rect((c + 1) * kTexturePx, (r + 1) * kTexturePx,
                             kTexturePx, kTexturePx),
                    cv::Scalar(0), cv::FILLED);
    }
  }
  return t;
}

cv::Mat CharucoTexture(const CalibrationBoard& board) {
  const auto charuco = cv::aruco::CharucoBoard::create(
      board.columns, board.rows, static_cast<float>(board.square_m),
      static_cast<float>(board.marker_m),
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
  cv::Mat t;
  charuco->draw(
      cv::Size((board.columns + 2) * kTexturePx, (board.rows + 2) * kTexturePx),
      t, kTexturePx, 1);
  return t;
}

}  // namespace

BoardRenderer::BoardRenderer(const Camera& camera,
                             const CalibrationBoard& board)
    : camera_(camera) {
  texture_ = board.type == CalibrationBoard::Type::kCharuco
                 ? CharucoTexture(board)
                 : CheckerTexture(board);
  // Texture pixel j's centre is j in OpenCV's warp and covers
  // [j, j + 1) texture pixels from the margin's outer edge.
  const double m = board.square_m / kTexturePx;
  const double origin = -board.square_m + 0.5 * m;
  board_from_texture_ = cv::Matx33d(m, 0, origin, 0, m, origin, 0, 0, 1);
  const int w = kSupersample * camera.width, h = kSupersample * camera.height;
  map_x_.create(h, w, CV_32F);
  map_y_.create(h, w, CV_32F);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d ideal = camera.UndistortPoint(
          {(u + 0.5) / kSupersample - 0.5, (v + 0.5) / kSupersample - 0.5});
      map_x_.at<float>(v, u) =
          static_cast<float>((ideal.x() + 0.5) * kSupersample - 0.5);
      map_y_.at<float>(v, u) =
          static_cast<float>((ideal.y() + 0.5) * kSupersample - 0.5);
    }
  }
}

cv::Mat BoardRenderer::Render(const Rigid3d& cam_from_board) const {
  const Eigen::Matrix3d k = camera_.Scaled(kSupersample).K();
  const Eigen::Matrix3d r = cam_from_board.rotation.toRotationMatrix();
  const Eigen::Vector3d& t = cam_from_board.translation;
  Eigen::Matrix3d plane;
  plane << r.col(0), r.col(1), t;
  const Eigen::Matrix3d image_from_board = k * plane;
  cv::Matx33d h;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) h(i, j) = image_from_board(i, j);
  }
  const cv::Size size(map_x_.cols, map_x_.rows);
  cv::Mat ideal, distorted, out;
  cv::warpPerspective(texture_, ideal, cv::Mat(h * board_from_texture_), size,
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(kBackground));
  cv::remap(ideal, distorted, map_x_, map_y_, cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar(kBackground));
  cv::resize(distorted, out, cv::Size(camera_.width, camera_.height), 0, 0,
             cv::INTER_AREA);
  return out;
}

std::vector<Rigid3d> BoardViewPoses(const CalibrationBoard& board, int count,
                                    double distance_m, double reach) {
  const Eigen::Vector3d centre(board.columns * board.square_m / 2,
                               board.rows * board.square_m / 2, 0);
  std::vector<Rigid3d> poses;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * M_PI * i / count;
    const Eigen::Matrix3d tilt =
        (Eigen::AngleAxisd(0.6 * std::cos(a), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(0.5 * std::sin(a), Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(0.15 * std::sin(3 * a), Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    // Board centre pushed off the optical axis, towards the image edges.
    const Eigen::Vector3d offset(reach * std::cos(a + 0.4) * distance_m,
                                 0.72 * reach * std::sin(a + 0.4) * distance_m,
                                 distance_m * (1 + 0.15 * std::sin(2 * a)));
    poses.emplace_back(tilt, offset - tilt * centre);
  }
  return poses;
}

std::filesystem::path WriteBoardViews(const std::string& name,
                                      const BoardRenderer& renderer,
                                      const std::vector<Rigid3d>& poses) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("vl_calibration_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    cv::imwrite((dir / ("view_" + std::to_string(i) + ".png")).string(),
                renderer.Render(poses[i]));
  }
  return dir;
}

}  // namespace vl::testing
