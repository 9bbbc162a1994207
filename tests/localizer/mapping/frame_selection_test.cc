#include "localizer/mapping/frame_selection.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {
namespace {

// A textured grey image; `shift` moves the texture (camera motion).
Image Textured(int shift, unsigned seed = 1) {
  cv::Mat big(240, 400, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(big, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(big, big, cv::Size(0, 0), 1.5);
  cv::Mat shifted;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift, 0, 1, 0);
  cv::warpAffine(big, shifted, m, big.size(), cv::INTER_LINEAR,
                 cv::BORDER_REFLECT);
  return ToImage(shifted);
}

Image Blurred(const Image& image) {
  cv::Mat out;
  cv::GaussianBlur(AsMat(image), out, cv::Size(0, 0), 6.0);
  return ToImage(out);
}

Image Black() {
  cv::Mat out(240, 400, CV_8UC1, cv::Scalar(3));
  return ToImage(out);
}

TEST(FrameSelectionTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(FrameSelectionOptions{}.Check());
  FrameSelectionOptions bad;
  bad.frame_step = 0;
  EXPECT_THROW(bad.Check(), ConfigError);
  bad = {};
  bad.blur_ratio = 1.5;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(FrameSelectionTest, RejectsBlackBlurredAndStatic) {
  FrameSelectionOptions options;
  options.frame_step = 1;
  std::vector<FrameMeasure> measures;
  // 0..9: moving, except 3 black, 5 blurred, 7 a repeat of 6 (static).
  for (int i = 0; i < 10; ++i) {
    Image image = Textured(i * 8);
    if (i == 3) image = Black();
    if (i == 5) image = Blurred(image);
    if (i == 7) image = Textured(6 * 8);
    measures.push_back(MeasureFrame(image, i, options));
  }
  const FrameSelection s = SelectFrames(measures, options);
  EXPECT_EQ(s.candidates, 10);
  EXPECT_EQ(s.black, 1);
  EXPECT_EQ(s.blurred, 1);
  EXPECT_EQ(s.static_frames, 1);
  EXPECT_EQ(s.selected, (std::vector<int>{0, 1, 2, 4, 6, 8, 9}));
}

TEST(FrameSelectionTest, UniformlySoftSceneIsKept) {
  FrameSelectionOptions options;
  std::vector<FrameMeasure> measures;
  for (int i = 0; i < 6; ++i) {
    measures.push_back(
        MeasureFrame(Blurred(Textured(i * 20)), i * 10, options));
  }
  const FrameSelection s = SelectFrames(measures, options);
  EXPECT_EQ(s.blurred, 0);
  EXPECT_EQ(s.selected.size(), 6u);
}

TEST(FrameSelectionTest, MeasuresColourFrames) {
  cv::Mat bgr(100, 160, CV_8UC3, cv::Scalar(200, 100, 50));
  const FrameMeasure m = MeasureFrame(ToImage(bgr), 4, FrameSelectionOptions{});
  EXPECT_NEAR(m.mean, 0.114 * 200 + 0.587 * 100 + 0.299 * 50, 1.0);
  EXPECT_EQ(m.sharpness, 0.0);
  EXPECT_EQ(m.thumb_width, 80);
  EXPECT_EQ(m.thumb_height, 50);
  EXPECT_TRUE(IsCandidate(20, FrameSelectionOptions{}));
  EXPECT_FALSE(IsCandidate(21, FrameSelectionOptions{}));
}

}  // namespace
}  // namespace vl
