#include "localizer/calibration/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/base/stats.h"

namespace vl {
namespace {

constexpr std::pair<const char*, cv::aruco::PREDEFINED_DICTIONARY_NAME>
    kDictionaries[] = {
        {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
        {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
        {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
        {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
        {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
        {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
        {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
        {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
        {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
        {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
        {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
        {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
        {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
        {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
        {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
        {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
        {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
};

std::optional<cv::aruco::PREDEFINED_DICTIONARY_NAME> DictionaryOf(
    const std::string& name) {
  for (const auto& [n, id] : kDictionaries) {
    if (name == n) return id;
  }
  return std::nullopt;
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

double PositiveNumber(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0.0) || !std::isfinite(value)) {
    throw UsageError("--board: " + what + " must be a positive number, not '" +
                     text + "'");
  }
  return value;
}

// The corners of one view: image points and their board points.
struct ViewPoints {
  int frame = 0;
  std::vector<cv::Point2f> image;
  std::vector<cv::Point3f> board;
};

// Inner corners, found on a copy at most ~1000 px wide (fast) and refined
// at full resolution.
std::optional<ViewPoints> DetectCheckerboard(const cv::Mat& grey,
                                             const CalibrationBoard& board) {
  const cv::Size pattern(board.columns - 1, board.rows - 1);
  const double scale = std::min(1.0, 1000.0 / std::max(grey.cols, grey.rows));
  cv::Mat small = grey;
  if (scale < 1.0)
    cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH |
                    cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(small, pattern, corners, flags)) {
    return std::nullopt;
  }
  double spacing = 1e9;  // Smallest corner spacing, full-size pixels.
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    if ((i + 1) % pattern.width == 0) continue;
    spacing = std::min(
        spacing, static_cast<double>(cv::norm(corners[i + 1] - corners[i])));
  }
  for (cv::Point2f& c : corners) c *= static_cast<float>(1.0 / scale);
  spacing /= scale;
  // The search window stays inside the corner's own four squares.
  const int half = std::clamp(static_cast<int>(0.4 * spacing), 2, 12);
  cv::cornerSubPix(
      grey, corners, cv::Size(half, half), cv::Size(-1, -1),
      cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50,
                       1e-3));
  ViewPoints view;
  view.image = corners;
  for (const Eigen::Vector3d& p : board.Corners())
    view.board.emplace_back(p.x(), p.y(), 0.0f);
  return view;
}

struct Charuco {
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::CharucoBoard> board;
};

Charuco MakeCharuco(const CalibrationBoard& board) {
  Charuco c;
  c.dictionary =
      cv::aruco::getPredefinedDictionary(*DictionaryOf(board.dictionary));
  c.board = cv::aruco::CharucoBoard::create(
      board.columns, board.rows, static_cast<float>(board.square_m),
      static_cast<float>(board.marker_m), c.dictionary);
  return c;
}

// ChArUco corners between the markers found; a partial board is a view as
// long as it has enough corners to fix a pose.
std::optional<ViewPoints> DetectCharuco(const cv::Mat& grey,
                                        const Charuco& charuco) {
  std::vector<std::vector<cv::Point2f>> markers;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, charuco.dictionary, markers, marker_ids);
  if (marker_ids.size() < 2) return std::nullopt;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(markers, marker_ids, grey, charuco.board,
                                       corners, ids);
  if (ids.size() < 6) return std::nullopt;
  ViewPoints view;
  view.image = corners;
  for (int id : ids) view.board.push_back(charuco.board->chessboardCorners[id]);
  return view;
}

// Views of the board in frames sampled evenly over the source.
std::vector<ViewPoints> FindViews(FrameSource& source,
                                  const CalibrationBoard& board,
                                  const CalibrationOptions& options,
                                  const ProgressCallback& progress,
                                  int* examined) {
  const int frames = source.frame_count();
  const int wanted = options.max_views * options.frames_per_view;
  const int step = frames > wanted ? frames / wanted : 1;
  std::optional<Charuco> charuco;
  if (board.type == CalibrationBoard::Type::kCharuco)
    charuco = MakeCharuco(board);
  std::vector<ViewPoints> views;
  ProgressMeter meter("find board", frames > 0 ? (frames + step - 1) / step : 0,
                      progress);
  *examined = 0;
  while (std::optional<Frame> frame = source.Next()) {
    if (frame->index % step != 0) continue;
    ++*examined;
    meter.Update(*examined);
    cv::Mat grey = AsMat(frame->image);
    if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
    std::optional<ViewPoints> view = charuco ? DetectCharuco(grey, *charuco)
                                             : DetectCheckerboard(grey, board);
    if (!view) continue;
    view->frame = frame->index;
    views.push_back(std::move(*view));
  }
  return views;
}

// At most `count` views, evenly spread over those found.
std::vector<ViewPoints> Spread(std::vector<ViewPoints> views, int count) {
  if (static_cast<int>(views.size()) <= count) return views;
  std::vector<ViewPoints> kept;
  for (int i = 0; i < count; ++i) {
    kept.push_back(std::move(views[static_cast<std::size_t>(
        std::llround(i * (views.size() - 1.0) / (count - 1.0)))]));
  }
  return kept;
}

struct Fit {
  Camera camera;
  std::vector<cv::Vec3d> rvecs, tvecs;
};

Fit SolveOpenCv(const std::vector<ViewPoints>& views, const cv::Size& size,
                const CalibrationOptions& options) {
  std::vector<std::vector<cv::Point3f>> board;
  std::vector<std::vector<cv::Point2f>> image;
  for (const ViewPoints& v : views) {
    board.push_back(v.board);
    image.push_back(v.image);
  }
  int flags = 0;
  if (options.model == Camera::Model::kPinhole) {
    flags = cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 |
            cv::CALIB_ZERO_TANGENT_DIST;
  } else if (!options.estimate_k3) {
    flags = cv::CALIB_FIX_K3;
  }
  Fit fit;
  cv::Mat K, dist;
  cv::calibrateCamera(
      board, image, size, K, dist, fit.rvecs, fit.tvecs, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200,
                       1e-12));
  Camera& c = fit.camera;
  c.model = options.model;
  c.width = size.width;
  c.height = size.height;
  c.fx = K.at<double>(0, 0);
  c.fy = K.at<double>(1, 1);
  c.cx = K.at<double>(0, 2);
  c.cy = K.at<double>(1, 2);
  const auto d = [&dist](int i) {
    return i < static_cast<int>(dist.total()) ? dist.at<double>(i) : 0.0;
  };
  if (options.model == Camera::Model::kOpenCV) {
    c.k1 = d(0), c.k2 = d(1), c.p1 = d(2), c.p2 = d(3), c.k3 = d(4);
  }
  return fit;
}

// Squared reprojection errors of one view, through vl's own camera model.
std::vector<double> SquaredErrors(const Fit& fit, std::size_t i,
                                  const ViewPoints& view) {
  cv::Matx33d R;
  cv::Rodrigues(fit.rvecs[i], R);
  std::vector<double> errors;
  for (std::size_t k = 0; k < view.board.size(); ++k) {
    const cv::Vec3d p =
        R * cv::Vec3d(view.board[k].x, view.board[k].y, view.board[k].z) +
        fit.tvecs[i];
    const auto uv = fit.camera.Project({p[0], p[1], p[2]});
    const Eigen::Vector2d seen(view.image[k].x, view.image[k].y);
    errors.push_back(uv ? (*uv - seen).squaredNorm() : 1e6);
  }
  return errors;
}

// The error for too few views of the board, naming the source.
struct TooFew {
  std::string source, board;
  int examined = 0, needed = 0;
  FileError operator()(int n, const std::string& why) const {
    return FileError(source, "the board (" + board + ") is " + why + " in " +
                                 std::to_string(n) + " of " +
                                 std::to_string(examined) +
                                 " frames examined; at least " +
                                 std::to_string(needed) + " are needed");
  }
};

// The final fit and which views it uses.
struct Selection {
  Fit fit;
  std::vector<bool> used;
  std::vector<double> view_rms;  // Pixels, from the last fit that used it.
};

// Fits, drops the views that disagree with the rest, fits again.
Selection FitConsistentViews(const std::vector<ViewPoints>& views,
                             const cv::Size& size,
                             const CalibrationOptions& options,
                             const TooFew& too_few) {
  Selection s;
  s.used.assign(views.size(), true);
  s.view_rms.assign(views.size(), 0.0);
  for (int round = 0; round < 4; ++round) {
    std::vector<ViewPoints> kept;
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (s.used[i]) kept.push_back(views[i]);
    }
    if (static_cast<int>(kept.size()) < options.min_views)
      throw too_few(static_cast<int>(kept.size()), "consistent");
    try {
      s.fit = SolveOpenCv(kept, size, options);
    } catch (const cv::Exception& e) {
      throw FileError(too_few.source, "calibration failed: " + e.err);
    }
    std::vector<double> rms_of_kept;
    for (std::size_t i = 0, k = 0; i < views.size(); ++i) {
      if (!s.used[i]) continue;
      s.view_rms[i] =
          std::sqrt(Summarize(SquaredErrors(s.fit, k++, views[i])).mean);
      rms_of_kept.push_back(s.view_rms[i]);
    }
    const double limit =
        std::max(options.max_view_rms_px, 3.0 * Percentile(rms_of_kept, 0.5));
    bool dropped = false;
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (s.used[i] && s.view_rms[i] > limit) {
        s.used[i] = false;
        dropped = true;
      }
    }
    if (!dropped) break;
  }
  return s;
}

}  // namespace

CalibrationBoard CalibrationBoard::Parse(const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  CalibrationBoard board;
  const bool checker = !parts.empty() && parts[0] == "checkerboard";
  const bool charuco = !parts.empty() && parts[0] == "charuco";
  if (!(checker && parts.size() == 3) && !(charuco && parts.size() == 4)) {
    throw UsageError(
        "--board must be checkerboard:COLSxROWS:SQUARE_M or "
        "charuco:COLSxROWS:SQUARE_M:MARKER_M, not '" +
        text + "'");
  }
  board.type = checker ? Type::kCheckerboard : Type::kCharuco;
  const std::vector<std::string> size = Split(parts[1], 'x');
  const auto count = [](const std::string& digits) {
    const bool ok = !digits.empty() && digits.size() < 6 &&
                    digits.find_first_not_of("0123456789") == std::string::npos;
    return ok ? std::stoi(digits) : 0;
  };
  if (size.size() == 2) {
    board.columns = count(size[0]);
    board.rows = count(size[1]);
  }
  if (board.columns < 3 || board.rows < 3) {
    throw UsageError(
        "--board: COLSxROWS must count at least 3x3 squares, not '" + parts[1] +
        "'");
  }
  board.square_m = PositiveNumber(parts[2], "the square side");
  if (charuco) {
    board.marker_m = PositiveNumber(parts[3], "the marker side");
    if (!(board.marker_m < board.square_m))
      throw UsageError(
          "--board: a ChArUco marker must be smaller than its square");
  }
  return board;
}

std::vector<Eigen::Vector3d> CalibrationBoard::Corners() const {
  std::vector<Eigen::Vector3d> corners;
  for (int r = 1; r < rows; ++r) {
    for (int c = 1; c < columns; ++c)
      corners.emplace_back(c * square_m, r * square_m, 0.0);
  }
  return corners;
}

std::string CalibrationBoard::Name() const {
  char text[128];
  if (type == Type::kCheckerboard) {
    std::snprintf(text, sizeof(text), "checkerboard:%dx%d:%g", columns, rows,
                  square_m);
  } else {
    std::snprintf(text, sizeof(text), "charuco:%dx%d:%g:%g", columns, rows,
                  square_m, marker_m);
  }
  return text;
}

void CalibrationOptions::Check() const {
  CheckOption(max_views >= min_views,
              "calibration: max_views must be >= min_views");
  CheckOption(min_views >= 3, "calibration: min_views must be >= 3");
  CheckOption(model != Camera::Model::kFisheye,
              "calibration: the fisheye model is not calibrated (PINHOLE or "
              "OPENCV)");
  CheckOption(frames_per_view >= 1,
              "calibration: frames_per_view must be >= 1");
  CheckOption(max_view_rms_px > 0.0,
              "calibration: max_view_rms_px must be > 0");
}

CalibrationResult Calibrate(FrameSource& source, const CalibrationBoard& board,
                            const CalibrationOptions& options,
                            const ProgressCallback& progress) {
  options.Check();
  if (board.type == CalibrationBoard::Type::kCharuco &&
      !DictionaryOf(board.dictionary)) {
    throw ConfigError("calibration: unknown ArUco dictionary " +
                      board.dictionary);
  }
  CalibrationResult result;
  std::vector<ViewPoints> views =
      FindViews(source, board, options, progress, &result.views_examined);
  const TooFew too_few{source.name(), board.Name(), result.views_examined,
                       options.min_views};
  if (static_cast<int>(views.size()) < options.min_views)
    throw too_few(static_cast<int>(views.size()), "seen");
  views = Spread(std::move(views), options.max_views);
  const Selection selection = FitConsistentViews(
      views, cv::Size(source.width(), source.height()), options, too_few);
  double sum = 0.0;
  long points = 0;
  for (std::size_t i = 0, k = 0; i < views.size(); ++i) {
    const bool used = selection.used[i];
    result.views.push_back({views[i].frame,
                            static_cast<int>(views[i].image.size()),
                            selection.view_rms[i], used});
    if (!used) continue;
    for (double e : SquaredErrors(selection.fit, k++, views[i])) {
      sum += e;
      ++points;
    }
    ++result.views_used;
  }
  result.rms_px = std::sqrt(sum / std::max(1L, points));
  result.views_rejected = result.views_examined - result.views_used;
  result.camera = selection.fit.camera;
  result.camera.source = "calibration";
  result.camera.rms_px = result.rms_px;
  std::string why;
  if (!result.camera.IsValid(&why))
    throw FileError(source.name(),
                    "calibration gave an invalid camera: " + why);
  spdlog::info("{}: calibrated from {} views ({} examined), rms {:.3f} px",
               source.name(), result.views_used, result.views_examined,
               result.rms_px);
  return result;
}

std::string CalibrationReportJson(const CalibrationResult& result,
                                  const CalibrationBoard& board) {
  const nlohmann::json camera =
      nlohmann::json::parse(CameraJson(result.camera));
  nlohmann::json views = nlohmann::json::array();
  for (const CalibrationView& v : result.views) {
    views.push_back({{"frame", v.frame},
                     {"corners", v.corners},
                     {"rms_px", v.rms_px},
                     {"used", v.used}});
  }
  const nlohmann::json j = {{"rms_px", result.rms_px},
                            {"views_used", result.views_used},
                            {"views_rejected", result.views_rejected},
                            {"views_examined", result.views_examined},
                            {"board", board.Name()},
                            {"camera", camera},
                            {"views", views}};
  return j.dump(2) + "\n";
}

}  // namespace vl
