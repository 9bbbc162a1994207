#include "localizer/mapping/frame_selection.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {

void FrameSelectionOptions::Check() const {
  CheckOption(frame_step >= 1, "frame_step must be >= 1");
  CheckOption(black_mean >= 0.0 && black_mean < 255.0,
              "black_mean must be in [0, 255)");
  CheckOption(blur_ratio >= 0.0 && blur_ratio < 1.0,
              "blur_ratio must be in [0, 1)");
  CheckOption(blur_neighbours >= 1, "blur_neighbours must be >= 1");
  CheckOption(static_diff >= 0.0, "static_diff must be >= 0");
  CheckOption(thumbnail_width >= 8, "thumbnail_width must be >= 8");
}

FrameMeasure MeasureFrame(const Image& image, int frame_index,
                          const FrameSelectionOptions& options) {
  FrameMeasure m;
  m.frame_index = frame_index;
  if (image.empty()) return m;
  cv::Mat grey;
  const cv::Mat mat = AsMat(image);
  if (image.channels() == 3) {
    cv::cvtColor(mat, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = mat;
  }
  m.mean = cv::mean(grey)[0];
  cv::Mat laplacian;
  cv::Laplacian(grey, laplacian, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(laplacian, mean, stddev);
  m.sharpness = stddev[0] * stddev[0];
  m.thumb_width = std::min(options.thumbnail_width, grey.cols);
  m.thumb_height =
      std::max(1, static_cast<int>(std::lround(static_cast<double>(grey.rows) *
                                               m.thumb_width / grey.cols)));
  cv::Mat thumb;
  cv::resize(grey, thumb, cv::Size(m.thumb_width, m.thumb_height), 0, 0,
             cv::INTER_AREA);
  m.thumbnail.assign(thumb.data, thumb.data + thumb.total());
  return m;
}

namespace {

double MeanAbsDiff(const FrameMeasure& a, const FrameMeasure& b) {
  if (a.thumbnail.size() != b.thumbnail.size() || a.thumbnail.empty()) {
    return 255.0;  // Incomparable: never static.
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < a.thumbnail.size(); ++i) {
    sum += std::abs(static_cast<int>(a.thumbnail[i]) -
                    static_cast<int>(b.thumbnail[i]));
  }
  return sum / static_cast<double>(a.thumbnail.size());
}

}  // namespace

FrameSelection SelectFrames(const std::vector<FrameMeasure>& measures,
                            const FrameSelectionOptions& options) {
  options.Check();
  FrameSelection result;
  const int n = static_cast<int>(measures.size());
  result.candidates = n;
  std::vector<bool> black(n);
  for (int i = 0; i < n; ++i) black[i] = measures[i].mean < options.black_mean;

  const FrameMeasure* last = nullptr;
  std::vector<double> window;
  for (int i = 0; i < n; ++i) {
    if (black[i]) {
      ++result.black;
      continue;
    }
    // The median sharpness of the non-black neighbours (itself included), so
    // that a scene that is soft everywhere is not rejected wholesale.
    window.clear();
    for (int j = std::max(0, i - options.blur_neighbours);
         j <= std::min(n - 1, i + options.blur_neighbours); ++j) {
      if (!black[j]) window.push_back(measures[j].sharpness);
    }
    std::nth_element(window.begin(), window.begin() + window.size() / 2,
                     window.end());
    const double median = window[window.size() / 2];
    if (measures[i].sharpness < options.blur_ratio * median) {
      ++result.blurred;
      continue;
    }
    if (last != nullptr &&
        MeanAbsDiff(measures[i], *last) < options.static_diff) {
      ++result.static_frames;
      continue;
    }
    result.selected.push_back(i);
    last = &measures[i];
  }
  return result;
}

}  // namespace vl
