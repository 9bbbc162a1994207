#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace vl {

// An 8-bit image with 1 (grey) or 3 (BGR, OpenCV's order) interleaved channels.
// Copies share pixels (like cv::Mat); Clone() copies them. This is the image
// type of every public header, so that OpenCV's headers stay out of them;
// inside .cc files, localizer/base/opencv_interop.h views it as a cv::Mat
// without copying.
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return width_ == 0 || height_ == 0; }
  // Bytes per row; rows are packed.
  int stride() const { return width_ * channels_; }
  std::size_t size_bytes() const {
    return static_cast<std::size_t>(stride()) * height_;
  }

  uint8_t* data() { return pixels_ ? pixels_->data() : nullptr; }
  const uint8_t* data() const { return pixels_ ? pixels_->data() : nullptr; }
  uint8_t* row(int y) {
    return data() + static_cast<std::size_t>(y) * stride();
  }
  const uint8_t* row(int y) const {
    return data() + static_cast<std::size_t>(y) * stride();
  }

  Image Clone() const;

 private:
  int width_ = 0;
  int height_ = 0;
  int channels_ = 0;
  std::shared_ptr<std::vector<uint8_t>> pixels_;
};

}  // namespace vl
