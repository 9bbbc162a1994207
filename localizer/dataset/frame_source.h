#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "localizer/base/image.h"

namespace vl {

struct Frame {
  int index = 0;  // 0-based frame number in the source.
  // Seconds from the start (index / fps, or the times file).
  double timestamp = 0.0;
  Image image;  // BGR or grey, as stored.
};

// Frames of a video file (OpenCV's FFmpeg backend), an image folder (sorted by
// file name, with an optional times file: one time in seconds per line), or a
// live camera (device number). Construction throws FileError for a missing,
// unreadable, empty or corrupt input, naming it.
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // The next frame, or nullopt at the end. A frame that fails to decode in the
  // middle of a file throws FileError naming the file and frame.
  virtual std::optional<Frame> Next() = 0;
  // Positions so that Next() returns frame `index`. Throws if out of range.
  virtual void Seek(int index) = 0;
  // Number of frames; -1 for a live camera.
  virtual int frame_count() const = 0;
  virtual double fps() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  // The file or folder, for messages.
  virtual const std::string& name() const = 0;
};

struct FrameSourceOptions {
  // Frames per second for an image folder without times file; for a video,
  // overrides the container's rate if > 0.
  double fps = 0.0;
  // Times file for an image folder; empty if none.
  std::filesystem::path times;
  bool grey = false;  // Convert frames to one channel.

  void Check() const;  // Throws ConfigError for a negative or non-finite fps.
};

// Whether an image folder's frame source reads this file (by extension).
bool IsImageFile(const std::filesystem::path& path);

// An image folder's times file: one time in seconds per line, non-decreasing,
// '#' comments. Throws FileError naming the file and line.
std::vector<double> ReadTimesFile(const std::filesystem::path& path);

// A video file, an image folder, or "0", "1", ... for a live camera.
std::unique_ptr<FrameSource> OpenFrameSource(
    const std::string& path_or_device, const FrameSourceOptions& options = {});

}  // namespace vl
