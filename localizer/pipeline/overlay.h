#pragma once

#include <filesystem>
#include <memory>

#include "localizer/dataset/frame_source.h"
#include "localizer/pipeline/localizer.h"

namespace vl {

// Writes an overlay video (MP4 via OpenCV's VideoWriter): tracked points in
// yellow, PnP inliers in green, inlier model points reprojected through the
// raw pose as red crosses, and the frame's status. Atomic: the file appears on
// Commit() only.
class OverlayWriter {
 public:
  // Throws FileError if the video cannot be opened for writing.
  OverlayWriter(const std::filesystem::path& path, const Camera& camera,
                double fps);
  ~OverlayWriter();
  OverlayWriter(const OverlayWriter&) = delete;
  OverlayWriter& operator=(const OverlayWriter&) = delete;

  void Add(const Frame& frame, const FrameResult& result,
           const Localizer& localizer);
  void Commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vl
