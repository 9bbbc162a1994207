#include "groundtruth/synth/jpeg_exif.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace vl::synth {
namespace {

TEST(JpegExif, WritesDateTimeOriginalInApp1AndStaysDecodable) {
  Image img(64, 48, 3);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64 * 3; ++x)
      img.row(y)[x] = static_cast<uint8_t>(x + y);
  }
  PhotoExif exif;
  exif.date_time_original = ExifDateTime(1718460000.25);
  exif.subsec_time_original = ExifSubsec(1718460000.25);
  EXPECT_EQ(exif.date_time_original, "2024:06:15 14:00:00");
  EXPECT_EQ(exif.subsec_time_original, "250");
  const std::string jpeg = EncodeJpegWithExif(img, 90, exif);
  ASSERT_GT(jpeg.size(), 10u);
  EXPECT_EQ(static_cast<uint8_t>(jpeg[0]), 0xFF);
  EXPECT_EQ(static_cast<uint8_t>(jpeg[1]), 0xD8);
  EXPECT_EQ(static_cast<uint8_t>(jpeg[2]), 0xFF);
  EXPECT_EQ(static_cast<uint8_t>(jpeg[3]), 0xE1);
  EXPECT_EQ(jpeg.substr(6, 4), "Exif");
  EXPECT_EQ(ReadExifDateTimeOriginal(jpeg), "2024:06:15 14:00:00");

  const std::vector<uint8_t> bytes(jpeg.begin(), jpeg.end());
  const cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
  EXPECT_EQ(decoded.cols, 64);
  EXPECT_EQ(decoded.rows, 48);
}

TEST(JpegExif, NoExifInAPlainJpeg) {
  Image img(16, 16, 1);
  std::fill(img.data(), img.data() + img.size_bytes(), 100);
  std::vector<uint8_t> plain;
  ASSERT_TRUE(
      cv::imencode(".jpg", cv::Mat(16, 16, CV_8UC1, img.data()), plain));
  EXPECT_FALSE(ReadExifDateTimeOriginal(std::string(plain.begin(), plain.end()))
                   .has_value());
}

}  // namespace
}  // namespace vl::synth
