#pragma once

#include <random>

#include <opencv2/imgproc.hpp>

#include "localizer/base/image.h"
#include "localizer/base/opencv_interop.h"

namespace vl::testing {

// A grey frame full of SIFT-friendly structure: blurred noise at two scales
// plus random filled circles and rectangles. Deterministic for a seed.
inline Image TexturedImage(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat coarse(height / 8 + 1, width / 8 + 1, CV_8UC1);
  cv::Mat fine(height, width, CV_8UC1);
  cv::theRNG().state = seed + 1;
  cv::randu(coarse, 0, 255);
  cv::randu(fine, 0, 255);
  cv::Mat image;
  cv::resize(coarse, image, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(fine, fine, cv::Size(0, 0), 1.5);
  cv::addWeighted(image, 0.6, fine, 0.4, 0, image);
  std::uniform_int_distribution<int> x(0, width - 1), y(0, height - 1),
      r(3, 25), c(0, 255);
  for (int i = 0; i < width * height / 2000; ++i) {
    if (i % 2 == 0) {
      cv::circle(image, cv::Point(x(rng), y(rng)), r(rng), cv::Scalar(c(rng)),
                 cv::FILLED, cv::LINE_AA);
    } else {
      const cv::Point p(x(rng), y(rng));
      cv::rectangle(image, p, p + cv::Point(r(rng), r(rng)), cv::Scalar(c(rng)),
                    cv::FILLED);
    }
  }
  return ToImage(image);
}

}  // namespace vl::testing
