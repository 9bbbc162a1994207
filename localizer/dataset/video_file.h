#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "localizer/base/image.h"

namespace vl {

// What a video file's container says about its frames (demuxed, not decoded).
struct VideoFileInfo {
  int stored_width = 0;   // Pixels, as coded.
  int stored_height = 0;  // Pixels, as coded.
  // Clockwise turn that shows the stored frames upright (the display
  // matrix a phone writes for portrait video): 0, 90, 180 or 270 degrees.
  int rotation_deg = 0;
  int width = 0;   // Pixels, upright.
  int height = 0;  // Pixels, upright.
  // Per frame in presentation order: seconds from the first frame (its
  // presentation timestamp minus the first frame's, in the stream's time
  // base), or index / nominal_fps when the container has no timestamps.
  std::vector<double> frame_times;
  bool has_timestamps = false;
  // The first frame's presentation time on the container's clock, seconds;
  // other streams (the audio track) are timed against it.
  double first_pts_s = 0.0;
  double nominal_fps = 0.0;  // The stream's average rate, frames/s; 0 if none.
  // The container's creation_time tag: seconds since the Unix epoch (UTC).
  std::optional<double> creation_time_s;
  bool has_audio = false;
};

// The display matrix (FFmpeg's layout, 16.16 and 2.30 fixed point) of a
// clockwise turn by `degrees`, as ProbeVideoFile reads it and as FFmpeg's
// own tools turn it upright; for writers of portrait video.
std::array<int32_t, 9> DisplayMatrixForTurn(int degrees);

// Reads the container of a video file. `fallback_fps` (frames/s) times the
// frames of a container without timestamps when > 0. Throws FileError naming
// the file for a missing or unreadable file, no video stream, no frames,
// timestamps that go backwards or repeat, or a rotation that is not a
// multiple of 90 degrees.
VideoFileInfo ProbeVideoFile(const std::filesystem::path& path,
                             double fallback_fps = 0.0);

// Decodes a video file's frames in presentation order, upright (the
// rotation tag applied), as 8-bit BGR. The conversion from the coded format
// is the one OpenCV's FFmpeg capture uses, so frames equal OpenCV's.
class VideoFileDecoder {
 public:
  // Throws FileError naming the file if it cannot be opened for decoding.
  VideoFileDecoder(const std::filesystem::path& path, int rotation_deg);
  ~VideoFileDecoder();
  VideoFileDecoder(const VideoFileDecoder&) = delete;
  VideoFileDecoder& operator=(const VideoFileDecoder&) = delete;

  // The next frame's presentation time on the container's clock (seconds;
  // nullopt if the frame has none) and, when `image` is not null, its
  // pixels. False at the end of the stream. Throws FileError on read errors.
  bool Next(std::optional<double>* pts_s, Image* image);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vl
