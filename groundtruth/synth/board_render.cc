#include "groundtruth/synth/board_render.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

cv::Mat CheckerTexture(const CalibrationBoard& board,
                       const BoardRenderOptions& o) {
  const int px = o.texture_px;
  cv::Mat t((board.rows + 2) * px, (board.columns + 2) * px, CV_8U,
            cv::Scalar(o.white));
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.columns; ++c) {
      if ((r + c) % 2 != 0) continue;
      cv::rectangle(t, cv::Rect((c + 1) * px, (r + 1) * px, px, px),
                    cv::Scalar(o.black), cv::FILLED);
    }
  }
  return t;
}

// OpenCV's drawing (black 0, white 255) mapped onto the options' greys.
cv::Mat CharucoTexture(const CalibrationBoard& board,
                       const BoardRenderOptions& o) {
  const int px = o.texture_px;
  const auto charuco = cv::aruco::CharucoBoard::create(
      board.columns, board.rows, static_cast<float>(board.square_m),
      static_cast<float>(board.marker_m),
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
  cv::Mat drawn, t;
  charuco->draw(cv::Size((board.columns + 2) * px, (board.rows + 2) * px),
                drawn, px, 1);
  drawn.convertTo(t, CV_8U, (o.white - o.black) / 255.0, o.black);
  return t;
}

}  // namespace

void BoardRenderOptions::Check() const {
  CheckOption(supersample >= 1 && supersample <= 8,
              "board render: supersample must be in [1, 8]");
  CheckOption(texture_px >= 8, "board render: texture_px must be >= 8");
  CheckOption(white > black, "board render: white must be lighter than black");
}

void BoardViewOptions::Check() const {
  CheckOption(reach >= 0 && near_reach >= 0 && vertical_reach >= 0,
              "board views: reaches must be >= 0");
  CheckOption(near_every >= 0, "board views: near_every must be >= 0");
}

BoardRenderer::BoardRenderer(const Camera& camera,
                             const CalibrationBoard& board,
                             const BoardRenderOptions& options)
    : camera_(camera), options_(options) {
  options.Check();
  if (board.type == CalibrationBoard::Type::kCharuco &&
      board.dictionary != "DICT_4X4_50") {
    throw ConfigError(
        "board render: ChArUco boards are drawn with "
        "DICT_4X4_50 only, not " +
        board.dictionary);
  }
  texture_ = board.type == CalibrationBoard::Type::kCharuco
                 ? CharucoTexture(board, options)
                 : CheckerTexture(board, options);
  // Texture pixel j's centre is j in OpenCV's warp and covers
  // [j, j + 1) texture pixels from the margin's outer edge.
  const int s = options.supersample;
  const double m = board.square_m / options.texture_px;
  const double origin = -board.square_m + 0.5 * m;
  board_from_texture_ = cv::Matx33d(m, 0, origin, 0, m, origin, 0, 0, 1);
  const int w = s * camera.width, h = s * camera.height;
  map_x_.create(h, w, CV_32F);
  map_y_.create(h, w, CV_32F);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d ideal =
          camera.UndistortPoint({(u + 0.5) / s - 0.5, (v + 0.5) / s - 0.5});
      map_x_.at<float>(v, u) = static_cast<float>((ideal.x() + 0.5) * s - 0.5);
      map_y_.at<float>(v, u) = static_cast<float>((ideal.y() + 0.5) * s - 0.5);
    }
  }
}

cv::Mat BoardRenderer::Render(const Rigid3d& cam_from_board) const {
  const Eigen::Matrix3d k = camera_.Scaled(options_.supersample).K();
  const Eigen::Matrix3d r = cam_from_board.rotation.toRotationMatrix();
  Eigen::Matrix3d plane;
  plane << r.col(0), r.col(1), cam_from_board.translation;
  const Eigen::Matrix3d image_from_board = k * plane;
  cv::Matx33d h;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) h(i, j) = image_from_board(i, j);
  }
  const cv::Size size(map_x_.cols, map_x_.rows);
  const cv::Scalar background(options_.background);
  cv::Mat ideal, distorted, out;
  cv::warpPerspective(texture_, ideal, cv::Mat(h * board_from_texture_), size,
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, background);
  cv::remap(ideal, distorted, map_x_, map_y_, cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, background);
  cv::resize(distorted, out, cv::Size(camera_.width, camera_.height), 0, 0,
             cv::INTER_AREA);
  return out;
}

std::vector<Rigid3d> BoardViewPoses(const CalibrationBoard& board, int count,
                                    double distance_m,
                                    const BoardViewOptions& options) {
  options.Check();
  const Eigen::Vector3d centre(board.columns * board.square_m / 2,
                               board.rows * board.square_m / 2, 0);
  std::vector<Rigid3d> poses;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * std::numbers::pi * i / count;
    const bool near = options.near_every > 0 && i % options.near_every == 0;
    const double reach = near ? options.near_reach : options.reach;
    const Eigen::Matrix3d tilt =
        (Eigen::AngleAxisd(options.yaw_rad * std::cos(a),
                           Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(options.pitch_rad * std::sin(a),
                           Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(options.roll_rad * std::sin(3 * a),
                           Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    const Eigen::Vector3d offset(
        reach * std::cos(a + 0.4) * distance_m,
        options.vertical_reach * reach * std::sin(a + 0.4) * distance_m,
        distance_m * (1 + 0.15 * std::sin(2 * a)));
    poses.emplace_back(tilt, offset - tilt * centre);
  }
  return poses;
}

}  // namespace vl::synth
