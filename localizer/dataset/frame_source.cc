#include "localizer/dataset/frame_source.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string_view>
#include <vector>

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/dataset/video_file.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

// Converts a decoded frame to what the caller asked for (8-bit, grey or BGR).
Image ToFrameImage(const cv::Mat& decoded, bool grey) {
  cv::Mat mat = decoded;
  if (mat.depth() != CV_8U) {
    cv::Mat scaled;
    mat.convertTo(scaled, CV_8U, mat.depth() == CV_16U ? 1.0 / 256.0 : 1.0);
    mat = scaled;
  }
  cv::Mat converted;
  if (mat.channels() == 4) {
    cv::cvtColor(mat, converted,
                 grey ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGRA2BGR);
    mat = converted;
  } else if (grey && mat.channels() == 3) {
    cv::cvtColor(mat, converted, cv::COLOR_BGR2GRAY);
    mat = converted;
  }
  return ToImage(mat);
}

void CheckSeek(int index, int count, const std::string& name) {
  if (index < 0 || index >= count) {
    throw Error(name + ": cannot seek to frame " + std::to_string(index) +
                " of " + std::to_string(count));
  }
}

class VideoFileSource : public FrameSource {
 public:
  VideoFileSource(const fs::path& path, const FrameSourceOptions& options)
      : path_(path), name_(path.string()), grey_(options.grey) {
    info_ = ProbeVideoFile(path, options.fps);
    fps_ = options.fps > 0 ? options.fps : info_.nominal_fps;
    if (!(fps_ > 0)) {
      const double span = info_.frame_times.back();
      fps_ = span > 0 ? (info_.frame_times.size() - 1) / span : 1.0;
    }
    Open();
    // Decoding the first frame tells a corrupt file from a valid container.
    if (!DecodeNext(&pending_)) {
      throw FileError(name_,
                      "no frame can be decoded (corrupt or empty video)");
    }
    has_pending_ = true;
  }

  std::optional<Frame> Next() override {
    Frame frame;
    if (has_pending_) {
      frame = std::move(pending_);
      has_pending_ = false;
    } else if (!DecodeNext(&frame)) {
      return std::nullopt;
    }
    if (grey_) frame.image = ToFrameImage(AsMat(frame.image), true);
    return frame;
  }

  // Exact: decodes forward from the start or the current frame, since
  // container seeks land on key frames.
  void Seek(int index) override {
    CheckSeek(index, frame_count(), name_);
    if (index < next_index_ - (has_pending_ ? 1 : 0)) {
      Open();
    } else if (has_pending_ && index > pending_.index) {
      has_pending_ = false;
    } else if (has_pending_) {
      return;
    }
    while (next_index_ < index) {
      if (!DecodeNext(nullptr)) {
        throw FileError(name_, "frame " + std::to_string(next_index_) +
                                   " cannot be decoded");
      }
    }
  }

  int frame_count() const override {
    return static_cast<int>(info_.frame_times.size());
  }
  double fps() const override { return fps_; }
  int width() const override { return info_.width; }
  int height() const override { return info_.height; }
  int rotation_deg() const override { return info_.rotation_deg; }
  const std::string& name() const override { return name_; }

 private:
  void Open() {
    decoder_ = std::make_unique<VideoFileDecoder>(path_, info_.rotation_deg);
    next_index_ = 0;
    has_pending_ = false;
  }

  // Decodes the frame at next_index_ (pixels only if `frame` is not null);
  // false at the end of the stream.
  bool DecodeNext(Frame* frame) {
    std::optional<double> pts_s;
    Image image;
    if (!decoder_->Next(&pts_s, frame != nullptr ? &image : nullptr)) {
      if (next_index_ < frame_count()) {
        throw FileError(name_, "frame " + std::to_string(next_index_) + " of " +
                                   std::to_string(frame_count()) +
                                   " cannot be decoded");
      }
      return false;
    }
    const int index = next_index_++;
    if (index >= frame_count()) {
      throw FileError(name_, "decodes to more frames than its container's " +
                                 std::to_string(frame_count()));
    }
    if (info_.has_timestamps) CheckFrameTime(index, pts_s);
    if (frame != nullptr) {
      frame->index = index;
      frame->timestamp = info_.frame_times[index];
      frame->image = std::move(image);
    }
    return true;
  }

  // A decoded frame must carry the container's time for its place in
  // presentation order: otherwise a frame was lost or the times go back.
  void CheckFrameTime(int index, const std::optional<double>& pts_s) const {
    if (!pts_s) return;
    const double t = *pts_s - info_.first_pts_s;
    const double expected = info_.frame_times[index];
    if (std::abs(t - expected) <= kTimeTolerance) return;
    throw FileError(name_, "frame " + std::to_string(index) + " decodes at " +
                               std::to_string(t) +
                               " s where the container's "
                               "times put it at " +
                               std::to_string(expected) +
                               " s: its timestamps go back or a frame is "
                               "missing");
  }

  static constexpr double kTimeTolerance = 1e-6;  // Seconds.

  fs::path path_;
  std::string name_;
  bool grey_;
  VideoFileInfo info_;
  std::unique_ptr<VideoFileDecoder> decoder_;
  double fps_ = 0.0;
  int next_index_ = 0;  // Index of the next frame to decode.
  bool has_pending_ = false;
  Frame pending_;  // The first decoded frame, not yet returned.
};

class ImageFolderSource : public FrameSource {
 public:
  ImageFolderSource(const fs::path& folder, const FrameSourceOptions& options)
      : name_(folder.string()), grey_(options.grey) {
    files_ = ListImageFiles(folder);
    if (files_.empty()) throw FileError(name_, "folder holds no images");
    if (!options.times.empty()) {
      times_ = ReadTimesFile(options.times);
      if (times_.size() != files_.size()) {
        throw FileError(options.times.string(),
                        std::to_string(times_.size()) + " times for " +
                            std::to_string(files_.size()) + " images in " +
                            name_);
      }
    }
    if (options.fps > 0) {
      fps_ = options.fps;
    } else if (times_.size() >= 2 && times_.back() > times_.front()) {
      fps_ = (times_.size() - 1) / (times_.back() - times_.front());
    } else {
      fps_ = 1.0;
      spdlog::warn("{}: no times file or fps; assuming 1 frame per second",
                   name_);
    }
    const cv::Mat first = Decode(0);
    width_ = first.cols;
    height_ = first.rows;
  }

  std::optional<Frame> Next() override {
    if (next_index_ >= static_cast<int>(files_.size())) return std::nullopt;
    Frame frame;
    frame.index = next_index_;
    frame.timestamp = times_.empty() ? next_index_ / fps_ : times_[next_index_];
    frame.image = ToFrameImage(Decode(next_index_), grey_);
    ++next_index_;
    return frame;
  }

  void Seek(int index) override {
    CheckSeek(index, frame_count(), name_);
    next_index_ = index;
  }

  int frame_count() const override { return static_cast<int>(files_.size()); }
  double fps() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  const std::string& name() const override { return name_; }

 private:
  cv::Mat Decode(int index) const {
    const fs::path& file = files_[index];
    std::error_code ec;
    if (fs::file_size(file, ec) == 0)
      throw FileError(file.string(), "image file is empty");
    cv::Mat mat = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (mat.empty())
      throw FileError(file.string(), "cannot be decoded as an image");
    return mat;
  }

  std::string name_;
  bool grey_;
  std::vector<fs::path> files_;
  std::vector<double> times_;
  double fps_ = 0.0;
  int width_ = 0, height_ = 0;
  int next_index_ = 0;
};

class CameraSource : public FrameSource {
 public:
  CameraSource(int device, const FrameSourceOptions& options)
      : name_("camera " + std::to_string(device)), grey_(options.grey) {
    if (!capture_.open(device) || !capture_.isOpened()) {
      throw FileError(name_, "cannot be opened");
    }
    if (options.fps > 0) capture_.set(cv::CAP_PROP_FPS, options.fps);
    fps_ = capture_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0)) fps_ = options.fps > 0 ? options.fps : 30.0;
    width_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    height_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    start_ = std::chrono::steady_clock::now();
  }

  // A live camera blocks in read() until the next frame arrives.
  std::optional<Frame> Next() override {
    cv::Mat mat;
    if (!capture_.read(mat) || mat.empty()) return std::nullopt;
    Frame frame;
    frame.index = next_index_++;
    frame.timestamp =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    frame.image = ToFrameImage(mat, grey_);
    return frame;
  }

  void Seek(int /*index*/) override {
    throw Error(name_ + ": a live camera cannot seek");
  }
  int frame_count() const override { return -1; }
  double fps() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  const std::string& name() const override { return name_; }

 private:
  std::string name_;
  bool grey_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  int width_ = 0, height_ = 0;
  int next_index_ = 0;
  std::chrono::steady_clock::time_point start_;
};

bool IsDeviceNumber(const std::string& s) {
  return !s.empty() && s.size() <= 3 &&
         std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

bool IsImageFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  static const std::vector<std::string> kExtensions = {
      ".png",  ".jpg", ".jpeg", ".bmp", ".tif",
      ".tiff", ".pgm", ".ppm",  ".pnm", ".webp"};
  return std::find(kExtensions.begin(), kExtensions.end(), ext) !=
         kExtensions.end();
}

bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < a.size() && j < b.size()) {
    if (!digit(a[i]) || !digit(b[j])) {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
      continue;
    }
    // Digit runs compare by value: without leading zeros, the shorter run
    // is the smaller number, and runs of one length compare as text.
    std::size_t a_end = i, b_end = j;
    while (a_end < a.size() && digit(a[a_end])) ++a_end;
    while (b_end < b.size() && digit(b[b_end])) ++b_end;
    std::size_t a_start = i, b_start = j;
    while (a_start + 1 < a_end && a[a_start] == '0') ++a_start;
    while (b_start + 1 < b_end && b[b_start] == '0') ++b_start;
    const std::string_view a_run(a.data() + a_start, a_end - a_start);
    const std::string_view b_run(b.data() + b_start, b_end - b_start);
    if (a_run.size() != b_run.size()) return a_run.size() < b_run.size();
    if (a_run != b_run) return a_run < b_run;
    i = a_end, j = b_end;
  }
  if (i < a.size() || j < b.size()) return j < b.size();
  return a < b;  // Equal but for leading zeros: a strict order all the same.
}

std::vector<fs::path> ListImageFiles(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && IsImageFile(entry.path()))
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) {
              return NaturalLess(a.filename().string(), b.filename().string());
            });
  return files;
}

void FrameSourceOptions::Check() const {
  CheckOption(
      fps >= 0.0 && std::isfinite(fps),
      "FrameSourceOptions.fps must be >= 0, got " + std::to_string(fps));
}

std::unique_ptr<FrameSource> OpenFrameSource(
    const std::string& path_or_device, const FrameSourceOptions& options) {
  options.Check();
  const fs::path path(path_or_device);
  std::error_code ec;
  if (IsDeviceNumber(path_or_device) && !fs::exists(path, ec)) {
    return std::make_unique<CameraSource>(std::stoi(path_or_device), options);
  }
  if (!fs::exists(path, ec))
    throw FileError(path_or_device, "no such file or folder");
  if (fs::is_directory(path, ec))
    return std::make_unique<ImageFolderSource>(path, options);
  if (fs::file_size(path, ec) == 0)
    throw FileError(path_or_device, "video file is empty");
  return std::make_unique<VideoFileSource>(path, options);
}

Camera CameraForFrames(const Camera& camera, const std::string& camera_file,
                       const FrameSource& source) {
  if (camera.width == source.width() && camera.height == source.height())
    return camera;
  const int rotation = source.rotation_deg();
  if (rotation % 180 != 0 && camera.width == source.height() &&
      camera.height == source.width()) {
    spdlog::info(
        "{}: camera turned {} degrees clockwise for {}'s upright frames",
        camera_file, rotation, source.name());
    return camera.RotatedClockwise(rotation);
  }
  const auto size = [](int w, int h) {
    return std::to_string(w) + "x" + std::to_string(h);
  };
  throw FileError(
      camera_file,
      "camera is " + size(camera.width, camera.height) + " but " +
          source.name() + " delivers " + size(source.width(), source.height()) +
          " frames upright" +
          (rotation != 0 ? " (its rotation tag turns them " +
                               std::to_string(rotation) + " degrees)"
                         : std::string()));
}

}  // namespace vl
