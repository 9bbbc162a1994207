#pragma once

#include <initializer_list>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vl::testing {

// A grey image of random blobs at several scales, so that every pyramid level
// has texture for LK to lock onto.
// `sigmas` are the blob scales (Gaussian sigma, pixels).
inline cv::Mat TexturedImage(int width, int height, int seed,
                             std::initializer_list<double> sigmas = {1.5, 4.0,
                                                                     10.0}) {
  cv::RNG rng(seed);
  cv::Mat sum = cv::Mat::zeros(height, width, CV_32F);
  for (const double sigma : sigmas) {
    cv::Mat noise(height, width, CV_32F);
    rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), sigma);
    cv::normalize(noise, noise, 0.0, 1.0, cv::NORM_MINMAX);
    sum += noise;
  }
  cv::Mat out;
  cv::normalize(sum, out, 0, 255, cv::NORM_MINMAX, CV_8U);
  return out;
}

// `image` moved by (dx, dy) pixels (sub-pixel, bilinear).
inline cv::Mat Shifted(const cv::Mat& image, double dx, double dy) {
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_LINEAR,
                 cv::BORDER_REFLECT);
  return out;
}

}  // namespace vl::testing
