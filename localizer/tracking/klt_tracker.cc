#include "localizer/tracking/klt_tracker.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {

void TrackerOptions::Check() const {
  CheckOption(window_px >= 5 && window_px % 2 == 1,
              "tracker window_px must be odd and >= 5");
  CheckOption(pyramid_levels >= 0 && pyramid_levels <= 8,
              "tracker pyramid_levels must be in [0, 8]");
  CheckOption(max_iterations > 0, "tracker max_iterations must be positive");
  CheckOption(epsilon > 0.0, "tracker epsilon must be positive");
  CheckOption(forward_backward_px > 0.0,
              "tracker forward_backward_px must be positive");
  CheckOption(min_eigenvalue > 0.0, "tracker min_eigenvalue must be positive");
  CheckOption(border_px >= 0.0, "tracker border_px must be >= 0");
}

namespace {

cv::Mat Grey(const Image& image) {
  const cv::Mat mat = AsMat(image);
  if (mat.channels() == 1) return mat;
  cv::Mat grey;
  cv::cvtColor(mat, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

bool Inside(const cv::Point2f& p, const cv::Size& size, double border) {
  return p.x >= border && p.y >= border && p.x <= size.width - 1 - border &&
         p.y <= size.height - 1 - border;
}

}  // namespace

struct TrackingFrame::Impl {
  cv::Size size;
  int levels = 0;                // Pyramid levels above the base image.
  std::vector<cv::Mat> pyramid;  // cv::buildOpticalFlowPyramid's layout.
};

TrackingFrame::TrackingFrame(const Image& image,
                             const TrackerOptions& options) {
  options.Check();
  auto impl = std::make_shared<Impl>();
  const cv::Mat grey = Grey(image);
  impl->size = grey.size();
  // Not reusing the input: the pyramid owns its pixels, whoever owns the
  // image's.
  impl->levels = cv::buildOpticalFlowPyramid(
      grey, impl->pyramid, cv::Size(options.window_px, options.window_px),
      options.pyramid_levels, /*withDerivatives=*/true, cv::BORDER_REFLECT_101,
      cv::BORDER_CONSTANT, /*tryReuseInputImage=*/false);
  impl_ = std::move(impl);
}

int TrackingFrame::width() const { return impl_ ? impl_->size.width : 0; }
int TrackingFrame::height() const { return impl_ ? impl_->size.height : 0; }

namespace {

// Forward (from `guesses`, when given) and backward LK with the
// forward-backward check.
TrackResult Track(const TrackingFrame& previous, const TrackingFrame& next,
                  const std::vector<TrackedPoint>& points,
                  const TrackerOptions& options,
                  const std::vector<Eigen::Vector2d>* guesses) {
  options.Check();
  TrackResult result;
  if (points.empty()) return result;
  CheckOption(!previous.empty() && !next.empty(),
              "TrackPoints: empty tracking frame");
  CheckOption(
      previous.width() == next.width() && previous.height() == next.height(),
      "TrackPoints: images differ in size");
  CheckOption(!guesses || guesses->size() == points.size(),
              "TrackPoints: one guess per point");
  const cv::Size size = next.impl().size;

  std::vector<cv::Point2f> start, forward, backward;
  start.reserve(points.size());
  for (const TrackedPoint& p : points) {
    start.emplace_back(static_cast<float>(p.xy.x()),
                       static_cast<float>(p.xy.y()));
  }
  if (guesses) {
    for (const Eigen::Vector2d& g : *guesses) {
      forward.emplace_back(static_cast<float>(g.x()),
                           static_cast<float>(g.y()));
    }
  }
  const cv::Size window(options.window_px, options.window_px);
  const cv::TermCriteria criteria(
      cv::TermCriteria::COUNT | cv::TermCriteria::EPS, options.max_iterations,
      options.epsilon);
  const std::vector<cv::Mat>& pyramid_a = previous.impl().pyramid;
  const std::vector<cv::Mat>& pyramid_b = next.impl().pyramid;
  const int levels = std::min(previous.impl().levels, next.impl().levels);

  std::vector<uchar> status_f, status_b;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(pyramid_a, pyramid_b, start, forward, status_f, err,
                           window, levels, criteria,
                           guesses ? cv::OPTFLOW_USE_INITIAL_FLOW : 0,
                           options.min_eigenvalue);
  backward = start;  // Initial guess for the backward pass.
  cv::calcOpticalFlowPyrLK(
      pyramid_b, pyramid_a, forward, backward, status_b, err, window, levels,
      criteria, cv::OPTFLOW_USE_INITIAL_FLOW, options.min_eigenvalue);

  const double fb2 = options.forward_backward_px * options.forward_backward_px;
  result.points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Point2f d = backward[i] - start[i];
    const bool ok = status_f[i] && status_b[i] && std::isfinite(forward[i].x) &&
                    std::isfinite(forward[i].y) && d.dot(d) <= fb2 &&
                    Inside(forward[i], size, options.border_px) &&
                    Inside(start[i], size, 0.0);
    if (!ok) {
      ++result.lost;
      continue;
    }
    TrackedPoint moved = points[i];
    moved.xy = Eigen::Vector2d(forward[i].x, forward[i].y);
    moved.last_step = moved.xy - points[i].xy;
    result.points.push_back(moved);
  }
  return result;
}

}  // namespace

TrackResult TrackPoints(const TrackingFrame& previous,
                        const TrackingFrame& next,
                        const std::vector<TrackedPoint>& points,
                        const TrackerOptions& options) {
  return Track(previous, next, points, options, nullptr);
}

TrackResult TrackPoints(const TrackingFrame& previous,
                        const TrackingFrame& next,
                        const std::vector<TrackedPoint>& points,
                        const TrackerOptions& options,
                        const std::vector<Eigen::Vector2d>& guesses) {
  return Track(previous, next, points, options, &guesses);
}

TrackResult TrackPoints(const Image& previous, const Image& next,
                        const std::vector<TrackedPoint>& points,
                        const TrackerOptions& options) {
  options.Check();
  if (points.empty()) return {};
  CheckOption(
      previous.width() == next.width() && previous.height() == next.height(),
      "TrackPoints: images differ in size");
  return TrackPoints(TrackingFrame(previous, options),
                     TrackingFrame(next, options), points, options);
}

}  // namespace vl
