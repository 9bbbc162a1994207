#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

namespace vl::testing_util {

// A small H.264 MP4 (no frame reordering) whose container timestamps and
// rotation tag are given exactly, including broken ones.
struct TestVideo {
  std::vector<cv::Mat> frames;  // BGR, all one even size; decode order.
  std::vector<int64_t> pts;     // Per frame, in 1/time_base_hz units.
  std::vector<int64_t> dts;     // Empty: equal to pts.
  int time_base_hz = 90000;     // Ticks per second.
  int rotation_deg = 0;         // Clockwise turn that shows frames upright.
};

void WriteTestVideo(const std::filesystem::path& path, const TestVideo& video);

}  // namespace vl::testing_util
