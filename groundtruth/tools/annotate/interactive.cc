#include "groundtruth/tools/annotate/interactive.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/opencv_interop.h"
#include "localizer/dataset/frame_source.h"

namespace vl::annotate {

std::vector<Click> RecordClicksInteractively(
    const std::filesystem::path& video) {
  // The frame source gives each frame its container time, so clicks on
  // variable-frame-rate video land at the time of the frame on screen.
  const std::unique_ptr<FrameSource> source = OpenFrameSource(video.string());
  const std::string window = "vl-annotate: space/Enter = landmark, q = stop";
  cv::namedWindow(window, cv::WINDOW_AUTOSIZE);
  std::vector<Click> clicks;
  double previous_t = 0.0;
  while (std::optional<Frame> frame = source->Next()) {
    const double t = frame->timestamp;
    cv::Mat shown = AsMat(frame->image).clone();
    char label[64];
    std::snprintf(label, sizeof(label), "t=%.2f s  clicks=%zu", t,
                  clicks.size());
    cv::putText(shown, label, cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                cv::Scalar(0, 255, 255), 2, cv::LINE_AA);
    cv::imshow(window, shown);
    // waitKey paces playback at the frames' own intervals and delivers key
    // presses.
    const int delay_ms =
        std::max(1, static_cast<int>(std::lround(1000.0 * (t - previous_t))));
    previous_t = t;
    const int key = cv::waitKey(delay_ms) & 0xff;
    if (key == 'q' || key == 27) break;
    if (key == ' ' || key == 13 || key == 10) {
      Click c;
      c.t = t;
      clicks.push_back(c);
    }
  }
  cv::destroyWindow(window);
  return clicks;
}

}  // namespace vl::annotate
