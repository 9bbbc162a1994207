#include "localizer/base/image.h"

#include "localizer/base/error.h"

namespace vl {

Image::Image(int width, int height, int channels)
    : width_(width), height_(height), channels_(channels) {
  if (width < 0 || height < 0 || (channels != 1 && channels != 3)) {
    throw Error("Image: invalid shape");
  }
  pixels_ = std::make_shared<std::vector<uint8_t>>(
      static_cast<std::size_t>(width) * height * channels, 0);
}

Image Image::Clone() const {
  Image copy;
  copy.width_ = width_;
  copy.height_ = height_;
  copy.channels_ = channels_;
  if (pixels_) copy.pixels_ = std::make_shared<std::vector<uint8_t>>(*pixels_);
  return copy;
}

}  // namespace vl
