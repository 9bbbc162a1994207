#include "localizer/dataset/frame_source.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "localizer/base/error.h"
#include "tests/localizer/geometry/test_util.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

// Frame i is a flat grey of level 20 * i, so frames can be told apart after
// lossy coding.
cv::Mat MakeFrame(int i, int channels) {
  return cv::Mat(48, 64, channels == 1 ? CV_8UC1 : CV_8UC3,
                 cv::Scalar::all(20 * i));
}

int LevelOf(const Image& image) {
  return image.data()[image.stride() * 24 + 32];
}

fs::path WriteVideo(const fs::path& dir, int frames) {
  const fs::path file = dir / "tiny.avi";
  cv::VideoWriter writer(file.string(), cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                         cv::Size(64, 48));
  EXPECT_TRUE(writer.isOpened());
  for (int i = 0; i < frames; ++i) writer.write(MakeFrame(i, 3));
  writer.release();
  return file;
}

void ExpectFileError(const std::string& input, const std::string& needle,
                     const FrameSourceOptions& options = {}) {
  try {
    OpenFrameSource(input, options);
    ADD_FAILURE() << input << " accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << e.what();
  }
}

TEST(FrameSource, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(FrameSourceOptions().Check());
  FrameSourceOptions options;
  options.fps = -1;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(FrameSource, VideoFile) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  const fs::path file = WriteVideo(dir, 8);
  auto source = OpenFrameSource(file.string());
  EXPECT_EQ(source->frame_count(), 8);
  EXPECT_DOUBLE_EQ(source->fps(), 10.0);
  EXPECT_EQ(source->width(), 64);
  EXPECT_EQ(source->height(), 48);
  EXPECT_EQ(source->name(), file.string());
  int n = 0;
  while (auto frame = source->Next()) {
    EXPECT_EQ(frame->index, n);
    EXPECT_DOUBLE_EQ(frame->timestamp, n / 10.0);
    EXPECT_EQ(frame->image.channels(), 3);
    EXPECT_NEAR(LevelOf(frame->image), 20 * n, 6);
    ++n;
  }
  EXPECT_EQ(n, 8);

  source->Seek(5);
  auto frame = source->Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->index, 5);
  EXPECT_NEAR(LevelOf(frame->image), 100, 6);
  source->Seek(2);
  frame = source->Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_NEAR(LevelOf(frame->image), 40, 6);
  EXPECT_THROW(source->Seek(8), Error);
}

TEST(FrameSource, VideoGreyAndFpsOverride) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  FrameSourceOptions options;
  options.grey = true;
  options.fps = 25.0;
  auto source = OpenFrameSource(WriteVideo(dir, 3).string(), options);
  source->Seek(1);  // Seek before the first Next().
  auto frame = source->Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->image.channels(), 1);
  EXPECT_DOUBLE_EQ(frame->timestamp, 1 / 25.0);
  EXPECT_NEAR(LevelOf(frame->image), 20, 6);
}

TEST(FrameSource, ImageFolderWithTimes) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  fs::create_directories(dir / "images");
  // Written out of order; read back sorted by file name.
  for (int i : {2, 0, 3, 1}) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    cv::imwrite((dir / "images" / name).string(), MakeFrame(i, 1));
  }
  std::ofstream(dir / "images" / "notes.txt") << "not an image\n";
  std::ofstream(dir / "times.txt") << "0.5\n0.75\n# comment\n1.0\n1.5\n";
  FrameSourceOptions options;
  options.times = dir / "times.txt";
  auto source = OpenFrameSource((dir / "images").string(), options);
  EXPECT_EQ(source->frame_count(), 4);
  EXPECT_EQ(source->width(), 64);
  const double expected_t[] = {0.5, 0.75, 1.0, 1.5};
  for (int i = 0; i < 4; ++i) {
    auto frame = source->Next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->index, i);
    EXPECT_DOUBLE_EQ(frame->timestamp, expected_t[i]);
    EXPECT_EQ(LevelOf(frame->image), 20 * i);
    EXPECT_EQ(frame->image.channels(), 1);
  }
  EXPECT_FALSE(source->Next().has_value());
  source->Seek(3);
  EXPECT_EQ(source->Next()->index, 3);

  // Times that do not match the images.
  std::ofstream(dir / "short.txt") << "0\n1\n";
  options.times = dir / "short.txt";
  ExpectFileError((dir / "images").string(), "2 times for 4 images", options);
  std::ofstream(dir / "bad.txt") << "0\nabc\n";
  options.times = dir / "bad.txt";
  ExpectFileError((dir / "images").string(), "line 2", options);
}

TEST(FrameSource, ImageFolderWithFps) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir / ("f" + std::to_string(i) + ".jpg")).string(),
                MakeFrame(i, 3));
  }
  FrameSourceOptions options;
  options.fps = 4.0;
  auto source = OpenFrameSource(dir.string(), options);
  source->Seek(2);
  EXPECT_DOUBLE_EQ(source->Next()->timestamp, 0.5);
}

TEST(FrameSource, RejectsBadInput) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  ExpectFileError((dir / "missing.mp4").string(), "no such file");
  std::ofstream(dir / "empty.mp4").close();
  ExpectFileError((dir / "empty.mp4").string(), "empty");
  std::ofstream(dir / "corrupt.mp4") << std::string(4096, 'z');
  ExpectFileError((dir / "corrupt.mp4").string(), "corrupt.mp4");
  fs::create_directories(dir / "nothing");
  ExpectFileError((dir / "nothing").string(), "no images");
  fs::create_directories(dir / "broken");
  std::ofstream(dir / "broken" / "0.png") << "not a png";
  ExpectFileError((dir / "broken").string(), "0.png");
}

}  // namespace
}  // namespace vl
