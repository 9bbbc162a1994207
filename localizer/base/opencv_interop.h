#pragma once

// Private to .cc files: views between vl::Image and cv::Mat. Never include this
// from a public header (OpenCV's headers are slow to compile).

#include <cstdint>

#include <opencv2/core.hpp>

#include "localizer/base/image.h"

namespace vl {

// A cv::Mat sharing the image's pixels (valid while `image` lives).
inline cv::Mat AsMat(Image& image) {
  return cv::Mat(image.height(), image.width(),
                 image.channels() == 1 ? CV_8UC1 : CV_8UC3, image.data());
}
inline cv::Mat AsMat(const Image& image) {
  return cv::Mat(image.height(), image.width(),
                 image.channels() == 1 ? CV_8UC1 : CV_8UC3,
                 const_cast<uint8_t*>(image.data()));
}

// Copies an 8-bit 1- or 3-channel cv::Mat into a new Image.
inline Image ToImage(const cv::Mat& mat) {
  CV_Assert(mat.depth() == CV_8U &&
            (mat.channels() == 1 || mat.channels() == 3));
  Image image(mat.cols, mat.rows, mat.channels());
  mat.copyTo(AsMat(image));
  return image;
}

// Seeds the calling thread's cv::theRNG() for a scope and restores it on
// exit, so that seeding (e.g. OpenCV's FLANN kd-tree shuffles) leaves no
// trace on other OpenCV calls of this thread.
class ScopedOpenCvRng {
 public:
  explicit ScopedOpenCvRng(uint64_t seed) : saved_(cv::theRNG()) {
    cv::theRNG() = cv::RNG(seed);
  }
  ~ScopedOpenCvRng() { cv::theRNG() = saved_; }
  ScopedOpenCvRng(const ScopedOpenCvRng&) = delete;
  ScopedOpenCvRng& operator=(const ScopedOpenCvRng&) = delete;

 private:
  cv::RNG saved_;
};

}  // namespace vl
