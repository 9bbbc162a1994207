#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "localizer/base/file_util.h"
#include "localizer/base/image.h"
#include "localizer/geometry/camera.h"

namespace vl {

struct Frame {
  int index = 0;  // 0-based frame number in the source.
  // Seconds from the start (docs/trajectory.md): a video frame's presentation
  // timestamp minus the first frame's (index / fps where the container has
  // none), an image's time from the times file (else index / fps).
  double timestamp = 0.0;
  Image image;  // BGR or grey, as stored.
};

// Frames of a video file (FFmpeg's libraries: the container's frame times,
// frames turned upright by its rotation tag), an image folder (in natural
// order of file name, with an optional times file: one time in seconds per
// line), or a live camera (device number). Construction throws FileError for
// a missing, unreadable, empty or corrupt input, or a video whose timestamps
// go back or repeat, naming it.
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
  // Clockwise turn (degrees) applied to the stored frames to deliver them
  // upright; width() and height() are those of the upright frames.
  virtual int rotation_deg() const { return 0; }
  // The file or folder, for messages.
  virtual const std::string& name() const = 0;
};

struct FrameSourceOptions {
  // Frames per second (> 0) for an image folder without times file and for a
  // video whose container has no timestamps; otherwise only the nominal rate
  // that fps() reports.
  double fps = 0.0;
  // Times file for an image folder; empty if none.
  std::filesystem::path times;
  bool grey = false;  // Convert frames to one channel.

  void Check() const;  // Throws ConfigError for a negative or non-finite fps.
};

// Whether an image folder's frame source reads this file (by extension).
bool IsImageFile(const std::filesystem::path& path);

// Whether `a` sorts before `b` with digit runs compared as numbers, so that
// IMG_2 comes before IMG_10.
bool NaturalLess(const std::string& a, const std::string& b);

// The image files of a folder (IsImageFile), in natural order of file name.
std::vector<std::filesystem::path> ListImageFiles(
    const std::filesystem::path& folder);

// ReadTimesFile (an image folder's times file) is in file_util.h.

// A video file, an image folder, or "0", "1", ... for a live camera.
std::unique_ptr<FrameSource> OpenFrameSource(
    const std::string& path_or_device, const FrameSourceOptions& options = {});

// The camera of `source`'s upright frames: `camera` when its size is theirs;
// turned by the source's rotation tag when its size is that of the stored
// frames (a camera.yaml written for the sensor's landscape frames). Throws
// FileError naming `camera_file` and the source when it is neither.
Camera CameraForFrames(const Camera& camera, const std::string& camera_file,
                       const FrameSource& source);

}  // namespace vl
