#include "localizer/dataset/frame_source.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

constexpr int kCountSlack = 2;  // Frames.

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
      : name_(path.string()), grey_(options.grey) {
    Open();
    fps_ = options.fps > 0 ? options.fps : capture_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0 && std::isfinite(fps_))) {
      throw FileError(name_, "video has no frame rate; give one (fps)");
    }
    frame_count_ = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_COUNT));
    // Decoding the first frame tells a corrupt file from a valid container.
    cv::Mat first;
    if (!capture_.read(first) || first.empty()) {
      throw FileError(name_,
                      "no frame can be decoded (corrupt or empty video)");
    }
    width_ = first.cols;
    height_ = first.rows;
    pending_ = first;
    if (frame_count_ <= 0) frame_count_ = CountFrames();
  }

  std::optional<Frame> Next() override {
    cv::Mat mat;
    if (!pending_.empty()) {
      mat = pending_;
      pending_ = cv::Mat();
    } else if (!capture_.read(mat) || mat.empty()) {
      // Containers' frame counts (from the duration) can overstate by a
      // frame or two; only an earlier failure is a broken file.
      if (next_index_ < frame_count_ - kCountSlack) {
        throw FileError(name_, "frame " + std::to_string(next_index_) + " of " +
                                   std::to_string(frame_count_) +
                                   " cannot be decoded");
      }
      frame_count_ = next_index_;
      return std::nullopt;
    }
    Frame frame;
    frame.index = next_index_++;
    frame.timestamp = frame.index / fps_;
    frame.image = ToFrameImage(mat, grey_);
    return frame;
  }

  // Exact: decodes forward from the start or the current frame, since
  // container seeks land on key frames.
  void Seek(int index) override {
    CheckSeek(index, frame_count_, name_);
    if (index < next_index_) {
      Open();
      pending_ = cv::Mat();
      next_index_ = 0;
    }
    if (!pending_.empty() && index > next_index_) {
      pending_ = cv::Mat();
      ++next_index_;
    }
    while (next_index_ < index) {
      if (!capture_.grab()) {
        throw FileError(name_, "frame " + std::to_string(next_index_) +
                                   " cannot be decoded");
      }
      ++next_index_;
    }
  }

  int frame_count() const override { return frame_count_; }
  double fps() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  const std::string& name() const override { return name_; }

 private:
  void Open() {
    capture_.release();
    if (!capture_.open(name_, cv::CAP_FFMPEG) || !capture_.isOpened()) {
      throw FileError(
          name_, "cannot be opened as a video (corrupt or unsupported format)");
    }
  }

  int CountFrames() {
    int count = 1;  // The pending first frame.
    while (capture_.grab()) ++count;
    Open();
    cv::Mat first;
    capture_.read(first);
    pending_ = first;
    return count;
  }

  std::string name_;
  bool grey_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  int frame_count_ = 0;
  int width_ = 0, height_ = 0;
  int next_index_ = 0;
  cv::Mat pending_;  // A decoded frame not yet returned.
};

class ImageFolderSource : public FrameSource {
 public:
  ImageFolderSource(const fs::path& folder, const FrameSourceOptions& options)
      : name_(folder.string()), grey_(options.grey) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.is_regular_file() && IsImageFile(entry.path()))
        files_.push_back(entry.path());
    }
    std::sort(files_.begin(), files_.end(),
              [](const fs::path& a, const fs::path& b) {
                return a.filename().string() < b.filename().string();
              });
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

std::vector<double> ReadTimesFile(const fs::path& path) {
  std::vector<double> times;
  for (const auto& [number, line] : DataLines(ReadFile(path))) {
    const std::optional<double> t = ParseSingleNumber(line);
    if (!t) {
      throw FileError(path.string(), "line " + std::to_string(number) +
                                         ": expected one time in seconds");
    }
    if (!times.empty() && *t < times.back()) {
      throw FileError(path.string(), "line " + std::to_string(number) +
                                         ": times must not decrease");
    }
    times.push_back(*t);
  }
  return times;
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

}  // namespace vl
