#include "groundtruth/annotate/marks.h"

#include <libexif/exif-data.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"

namespace vl::annotate {
namespace {
namespace fs = std::filesystem;

// JPEG bytes with an EXIF APP1 segment holding DateTimeOriginal (and
// SubSecTimeOriginal), written with libexif as a phone would.
std::string JpegWithExif(const cv::Mat& image, const std::string& date_time,
                         const std::string& subsec) {
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", image, jpeg);
  ExifData* exif = exif_data_new();
  exif_data_set_byte_order(exif, EXIF_BYTE_ORDER_INTEL);
  auto add = [&](ExifTag tag, const std::string& text) {
    ExifEntry* entry = exif_entry_new();
    exif_content_add_entry(exif->ifd[EXIF_IFD_EXIF], entry);
    exif_entry_initialize(entry, tag);
    // initialize() gives a default value; replace it with ours.
    free(entry->data);
    entry->format = EXIF_FORMAT_ASCII;
    entry->components = text.size() + 1;
    entry->size = static_cast<unsigned int>(text.size() + 1);
    entry->data = static_cast<unsigned char*>(malloc(entry->size));
    std::memcpy(entry->data, text.c_str(), entry->size);
    exif_entry_unref(entry);
  };
  add(EXIF_TAG_DATE_TIME_ORIGINAL, date_time);
  if (!subsec.empty()) add(EXIF_TAG_SUB_SEC_TIME_ORIGINAL, subsec);
  unsigned char* block = nullptr;
  unsigned int block_size = 0;
  exif_data_save_data(exif, &block, &block_size);  // Starts with "Exif\0\0".
  exif_data_unref(exif);
  std::string out(reinterpret_cast<const char*>(jpeg.data()), 2);  // SOI.
  const unsigned int length = block_size + 2;
  out += '\xff';
  out += '\xe1';
  out += static_cast<char>(length >> 8);
  out += static_cast<char>(length & 0xff);
  out.append(reinterpret_cast<const char*>(block), block_size);
  out.append(reinterpret_cast<const char*>(jpeg.data()) + 2, jpeg.size() - 2);
  free(block);
  return out;
}

class MarksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("vl_marks_test_" +
         std::string(
             ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A random scene; each mark's photo is a different window of it.
    std::mt19937 rng(3);
    scene_ = cv::Mat(120, 2000, CV_8UC3);
    cv::randu(scene_, 0, 255);
    cv::GaussianBlur(scene_, scene_, cv::Size(0, 0), 3.0);
    path_ = Polyline({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 0, 0)});
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Photo `name` of mark `view` taken at `second` seconds past 12:00:00.
  void Shoot(const std::string& name, int view, double second,
             bool exif = true) {
    cv::Mat photo = scene_(cv::Rect(view * 60, 0, 160, 120)).clone();
    cv::Mat noise(photo.size(), photo.type());
    cv::randn(noise, 0, 3);
    photo += noise;
    std::string bytes;
    if (exif) {
      char dt[32], sub[8];
      std::snprintf(dt, sizeof(dt), "2024:06:15 12:%02d:%02d",
                    static_cast<int>(second) / 60,
                    static_cast<int>(second) % 60);
      std::snprintf(
          sub, sizeof(sub), "%03d",
          static_cast<int>(std::lround((second - std::floor(second)) * 1000)));
      bytes = JpegWithExif(photo, dt, sub);
    } else {
      std::vector<uchar> jpeg;
      cv::imencode(".jpg", photo, jpeg);
      bytes.assign(jpeg.begin(), jpeg.end());
    }
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }

  fs::path dir_;
  cv::Mat scene_;
  Polyline path_;
};

TEST(MarksOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(MarksOptions{}.Check());
}

TEST_F(MarksTest, ReadsExifTimeWithSubseconds) {
  Shoot("a.jpg", 0, 5.25);
  const auto t = ReadExifTime(dir_ / "a.jpg");
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 1718452805.25, 1e-6);  // The EXIF time, sub-seconds kept.
  Shoot("b.jpg", 0, 5.0, false);
  EXPECT_FALSE(ReadExifTime(dir_ / "b.jpg").has_value());
}

TEST_F(MarksTest, OrdersByExifAndFlagsDuplicatesAndSkips) {
  // File names out of time order; mark 3 skipped (double gap); mark 5 shot
  // twice.
  Shoot("p9.jpg", 0, 0.0);
  Shoot("p8.jpg", 1, 3.1);
  Shoot("p7.jpg", 2, 6.0);
  Shoot("p6.jpg", 4, 12.3);
  Shoot("p5.jpg", 5, 15.2);
  Shoot("p4.jpg", 5, 16.3);  // Duplicate.
  Shoot("p3.jpg", 6, 19.4);
  Shoot("p2.jpg", 7, 22.5);
  MarksOptions options;
  options.spacing_m = 1.5;
  bool by_exif = false;
  const auto photos = LoadPhotos(dir_, options, &by_exif);
  EXPECT_TRUE(by_exif);
  ASSERT_EQ(photos.size(), 8u);
  EXPECT_EQ(photos[0].name, "p9.jpg");
  const MarksResult result = AssignMarks(photos, path_, options);
  std::vector<int> marks;
  for (const auto& r : result.rows) marks.push_back(r.mark);
  EXPECT_EQ(marks, (std::vector<int>{0, 1, 2, 4, 5, 5, 6, 7}));
  EXPECT_EQ(result.duplicates, 1);
  EXPECT_TRUE(result.rows[5].duplicate);
  EXPECT_EQ(result.skipped_marks, std::vector<int>{3});
  EXPECT_NEAR(result.rows[3].distance_m, 6.0, 1e-9);
  EXPECT_NEAR(result.rows[3].position.x(), 6.0, 1e-9);

  // A quick second shot of a different view is a new mark, not a duplicate.
  fs::remove(dir_ / "p4.jpg");
  Shoot("p4.jpg", 6, 16.3);
  Shoot("p3.jpg", 7, 19.4);
  Shoot("p2.jpg", 8, 22.5);
  const MarksResult quick =
      AssignMarks(LoadPhotos(dir_, options, &by_exif), path_, options);
  EXPECT_EQ(quick.duplicates, 0);
  EXPECT_EQ(quick.rows.back().mark, 8);

  // Writes MARKS.csv and a contact sheet.
  WriteMarksCsv(dir_ / "marks.csv", result);
  const auto back = ReadMarksCsv(dir_ / "marks.csv");
  ASSERT_EQ(back.size(), 8u);
  EXPECT_EQ(back[3].photo, "p6.jpg");
  EXPECT_EQ(back[3].mark, 4);
  WriteContactSheet(dir_ / "sheet.png", photos, result, 80);
  const cv::Mat sheet = cv::imread((dir_ / "sheet.png").string());
  EXPECT_EQ(sheet.cols, 6 * 80);
  EXPECT_GT(sheet.rows, 2 * 60);
}

TEST_F(MarksTest, HonoursSkipListAndStartMark) {
  Shoot("a.jpg", 0, 0.0);
  Shoot("b.jpg", 1, 3.0);
  Shoot("c.jpg", 2, 6.0);
  MarksOptions options;
  options.start_mark = 10;
  options.skip = {11};
  bool by_exif = false;
  const MarksResult result =
      AssignMarks(LoadPhotos(dir_, options, &by_exif), path_, options);
  ASSERT_EQ(result.rows.size(), 3u);
  EXPECT_EQ(result.rows[0].mark, 10);
  EXPECT_EQ(result.rows[1].mark, 12);
  EXPECT_EQ(result.rows[2].mark, 13);
  EXPECT_NEAR(result.rows[2].distance_m, 13 * 1.524, 1e-9);
}

TEST_F(MarksTest, FallsBackToFileNameOrderWithoutExif) {
  Shoot("b.jpg", 1, 3.0, false);
  Shoot("a.jpg", 0, 0.0);
  Shoot("c.jpg", 2, 6.0, false);
  bool by_exif = true;
  const auto photos = LoadPhotos(dir_, {}, &by_exif);
  EXPECT_FALSE(by_exif);
  ASSERT_EQ(photos.size(), 3u);
  EXPECT_EQ(photos[0].name, "a.jpg");
  EXPECT_EQ(photos[2].name, "c.jpg");
  const MarksResult result = AssignMarks(photos, path_, {});
  EXPECT_EQ(result.rows[2].mark, 2);
}

TEST_F(MarksTest, CorruptPhotoIsAFileErrorNamingIt) {
  Shoot("a.jpg", 0, 0.0);
  std::ofstream(dir_ / "broken.jpg") << "not a jpeg";
  bool by_exif = false;
  try {
    LoadPhotos(dir_, {}, &by_exif);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.jpg"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadPhotos(dir_ / "missing", {}, &by_exif), FileError);
}

}  // namespace
}  // namespace vl::annotate
