#include "localizer/pipeline/overlay.h"

#include <cstdio>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/pose/correspondences.h"

namespace vl {

struct OverlayWriter::Impl {
  std::filesystem::path path;
  std::filesystem::path temp;
  Camera camera;
  cv::VideoWriter writer;
  bool committed = false;
};

OverlayWriter::OverlayWriter(const std::filesystem::path& path,
                             const Camera& camera, double fps)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  // Same extension as the target: VideoWriter picks the container by it.
  impl_->temp = path;
  impl_->temp += ".tmp" + path.extension().string();
  impl_->camera = camera;
  const int fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  if (!impl_->writer.open(impl_->temp.string(), fourcc, fps > 0 ? fps : 30.0,
                          cv::Size(camera.width, camera.height), true)) {
    throw FileError(path.string(), "cannot open overlay video for writing");
  }
}

OverlayWriter::~OverlayWriter() {
  if (!impl_->committed) {
    impl_->writer.release();
    std::error_code ignored;
    std::filesystem::remove(impl_->temp, ignored);
  }
}

void OverlayWriter::Add(const Frame& frame, const FrameResult& result,
                        const Localizer& localizer) {
  cv::Mat canvas;
  const cv::Mat image = AsMat(frame.image);
  if (image.channels() == 1) {
    cv::cvtColor(image, canvas, cv::COLOR_GRAY2BGR);
  } else {
    canvas = image.clone();
  }
  const auto& set = localizer.tracking_set();
  for (const TrackedPoint& p : set) {
    cv::circle(canvas, cv::Point2d(p.xy.x(), p.xy.y()), 3,
               cv::Scalar(0, 255, 255), 1);
  }
  const std::optional<Rigid3d> cam_from_world =
      result.raw_world_from_cam
          ? std::optional<Rigid3d>(result.raw_world_from_cam->Inverse())
          : std::nullopt;
  for (int i : localizer.last_inliers()) {
    const TrackedPoint& p = set[i];
    cv::circle(canvas, cv::Point2d(p.xy.x(), p.xy.y()), 4,
               cv::Scalar(0, 255, 0), 2);
    if (cam_from_world) {
      if (const auto uv = ProjectPoint(impl_->camera, *cam_from_world, p.xyz)) {
        cv::drawMarker(canvas, cv::Point2d(uv->x(), uv->y()),
                       cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 8, 1);
      }
    }
  }
  char text[160];
  std::snprintf(text, sizeof(text), "frame %d  %s  tracked %d  inliers %d",
                result.index, result.status.c_str(), result.tracked,
                result.inliers);
  cv::putText(canvas, text, cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.7,
              cv::Scalar(255, 255, 255), 2);
  impl_->writer.write(canvas);
}

void OverlayWriter::Commit() {
  impl_->writer.release();
  std::error_code error;
  std::filesystem::rename(impl_->temp, impl_->path, error);
  if (error)
    throw FileError(impl_->path.string(), "cannot write: " + error.message());
  impl_->committed = true;
}

}  // namespace vl
