#include "groundtruth/tools/annotate/interactive.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "localizer/base/error.h"

namespace vl::annotate {

std::vector<Click> RecordClicksInteractively(
    const std::filesystem::path& video) {
  cv::VideoCapture capture(video.string());
  if (!capture.isOpened())
    throw FileError(video.string(), "cannot open the video");
  const double fps = capture.get(cv::CAP_PROP_FPS);
  if (!(fps > 0)) throw FileError(video.string(), "unknown frame rate");
  const std::string window = "vl-annotate: space/Enter = landmark, q = stop";
  cv::namedWindow(window, cv::WINDOW_AUTOSIZE);
  std::vector<Click> clicks;
  cv::Mat frame;
  for (long index = 0; capture.read(frame); ++index) {
    const double t = index / fps;
    char label[64];
    std::snprintf(label, sizeof(label), "t=%.2f s  clicks=%zu", t,
                  clicks.size());
    cv::putText(frame, label, cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                cv::Scalar(0, 255, 255), 2, cv::LINE_AA);
    cv::imshow(window, frame);
    // waitKey paces playback at the video's rate and delivers key presses.
    const int key =
        cv::waitKey(std::max(1, static_cast<int>(1000.0 / fps))) & 0xff;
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
