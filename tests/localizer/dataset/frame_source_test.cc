#include "localizer/dataset/frame_source.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/dataset/video_file.h"
#include "tests/localizer/base/temp_dir.h"
#include "tests/localizer/dataset/test_video.h"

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

TEST(FrameSource, VideoGreyAndNominalFps) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  FrameSourceOptions options;
  options.grey = true;
  options.fps = 25.0;
  auto source = OpenFrameSource(WriteVideo(dir, 3).string(), options);
  EXPECT_DOUBLE_EQ(source->fps(), 25.0);
  source->Seek(1);  // Seek before the first Next().
  auto frame = source->Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->image.channels(), 1);
  // The container's timestamps win over a nominal rate.
  EXPECT_NEAR(frame->timestamp, 1 / 10.0, 1e-9);
  EXPECT_NEAR(LevelOf(frame->image), 20, 6);
}

testing_util::TestVideo GreyLevels(const std::vector<int64_t>& pts) {
  testing_util::TestVideo video;
  for (std::size_t i = 0; i < pts.size(); ++i)
    video.frames.push_back(MakeFrame(static_cast<int>(i), 3));
  video.pts = pts;
  return video;
}

TEST(FrameSource, VariableFrameRateKeepsTheContainersTimes) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  // A phone's 90 kHz clock: jittered intervals, a dropped frame after the
  // fourth, and a first frame that does not start at zero.
  const std::vector<int64_t> pts = {4500,  7410,  10620, 13500,
                                    19590, 22500, 25410, 28700};
  WriteTestVideo(dir / "vfr.mp4", GreyLevels(pts));
  auto source = OpenFrameSource((dir / "vfr.mp4").string());
  ASSERT_EQ(source->frame_count(), 8);
  for (int i = 0; i < 8; ++i) {
    auto frame = source->Next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->index, i);
    EXPECT_NEAR(frame->timestamp, (pts[i] - pts[0]) / 90000.0, 1e-9);
    EXPECT_NEAR(LevelOf(frame->image), 20 * i, 6);
  }
  EXPECT_FALSE(source->Next().has_value());
  source->Seek(5);
  EXPECT_NEAR(source->Next()->timestamp, (pts[5] - pts[0]) / 90000.0, 1e-9);

  // Another time base (600 Hz, as iPhones write) reads the same way.
  testing_util::TestVideo coarse = GreyLevels({0, 20, 41, 60});
  coarse.time_base_hz = 600;
  WriteTestVideo(dir / "coarse.mp4", coarse);
  const VideoFileInfo info = ProbeVideoFile(dir / "coarse.mp4");
  ASSERT_EQ(info.frame_times.size(), 4u);
  EXPECT_TRUE(info.has_timestamps);
  EXPECT_NEAR(info.frame_times[2], 41 / 600.0, 1e-12);
}

TEST(FrameSource, TimestampsThatGoBackOrRepeatAreErrors) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  testing_util::TestVideo back = GreyLevels({0, 3000, 6000, 12000, 9000});
  back.dts = {0, 3000, 6000, 7000, 8000};
  WriteTestVideo(dir / "back.mp4", back);
  // The container lets frames be reordered, so the decoder is the one to
  // find that a frame comes out at an earlier time than the one before.
  try {
    auto source = OpenFrameSource((dir / "back.mp4").string());
    while (source->Next()) {
    }
    ADD_FAILURE() << "back.mp4 read to the end";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("back.mp4"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("timestamps go back"),
              std::string::npos)
        << e.what();
  }
  testing_util::TestVideo repeat = GreyLevels({0, 3000, 3000, 6000});
  repeat.dts = {0, 1500, 3000, 4500};
  WriteTestVideo(dir / "repeat.mp4", repeat);
  ExpectFileError((dir / "repeat.mp4").string(), "timestamps repeat");
  EXPECT_THROW(ProbeVideoFile(dir / "repeat.mp4"), FileError);
}

// A frame whose top-left corner is white, so that its turn shows.
cv::Mat Corner() {
  cv::Mat frame(48, 64, CV_8UC3, cv::Scalar::all(30));
  frame(cv::Rect(0, 0, 16, 12)).setTo(cv::Scalar::all(230));
  return frame;
}

TEST(FrameSource, RotationTagDeliversUprightFrames) {
  const fs::path dir = testing_util::TempDir("vl_frames");
  testing_util::TestVideo video;
  video.frames = {Corner(), Corner()};
  video.pts = {0, 3000};
  video.rotation_deg = 90;
  WriteTestVideo(dir / "portrait.mp4", video);
  auto source = OpenFrameSource((dir / "portrait.mp4").string());
  EXPECT_EQ(source->rotation_deg(), 90);
  EXPECT_EQ(source->width(), 48);
  EXPECT_EQ(source->height(), 64);
  const auto frame = source->Next();
  ASSERT_TRUE(frame.has_value());
  ASSERT_EQ(frame->image.width(), 48);
  // Turned clockwise, the stored top-left corner is at the top right.
  const cv::Mat upright = AsMat(frame->image);
  EXPECT_GT(upright.at<cv::Vec3b>(4, 44)[0], 180);
  EXPECT_LT(upright.at<cv::Vec3b>(60, 4)[0], 80);
  // Unturned, pixel for pixel what OpenCV's capture delivers (OpenCV 4.6
  // turns FFmpeg 5's display matrices the wrong way, so not the turned one).
  video.rotation_deg = 0;
  WriteTestVideo(dir / "landscape.mp4", video);
  cv::VideoCapture capture((dir / "landscape.mp4").string(), cv::CAP_FFMPEG);
  cv::Mat reference;
  ASSERT_TRUE(capture.read(reference));
  const auto stored = OpenFrameSource((dir / "landscape.mp4").string())->Next();
  ASSERT_TRUE(stored.has_value());
  ASSERT_EQ(reference.size(), AsMat(stored->image).size());
  EXPECT_EQ(cv::norm(reference, AsMat(stored->image), cv::NORM_INF), 0.0);

  // A camera.yaml for the stored landscape frames is turned to match; one
  // of another size is an error naming the camera file.
  const Camera sensor = Camera::Pinhole(64, 48, 50, 52, 30, 20);
  const Camera turned = CameraForFrames(sensor, "camera.yaml", *source);
  EXPECT_EQ(turned.width, 48);
  EXPECT_EQ(turned.height, 64);
  EXPECT_DOUBLE_EQ(turned.fx, 52);
  EXPECT_DOUBLE_EQ(turned.cx, 48 - 1 - 20);
  const Camera upright_camera = Camera::Pinhole(48, 64, 50, 50, 24, 32);
  EXPECT_DOUBLE_EQ(CameraForFrames(upright_camera, "camera.yaml", *source).fx,
                   50);
  try {
    CameraForFrames(Camera::Pinhole(640, 480, 500, 500, 320, 240),
                    "camera.yaml", *source);
    ADD_FAILURE() << "a camera of another size was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rotation tag"), std::string::npos);
  }
}

TEST(FrameSource, NaturalOrderOfImageNames) {
  EXPECT_TRUE(NaturalLess("IMG_2.jpg", "IMG_10.jpg"));
  EXPECT_FALSE(NaturalLess("IMG_10.jpg", "IMG_2.jpg"));
  EXPECT_TRUE(NaturalLess("a9b", "a10a"));
  EXPECT_TRUE(NaturalLess("frame_0009", "frame_0010"));
  EXPECT_TRUE(NaturalLess("img", "img1"));
  EXPECT_FALSE(NaturalLess("x7", "x7"));
  // Leading zeros only break ties, so the order stays strict.
  EXPECT_NE(NaturalLess("x07", "x7"), NaturalLess("x7", "x07"));
  const fs::path dir = testing_util::TempDir("vl_frames");
  for (int i : {10, 2, 1}) {
    cv::imwrite((dir / ("IMG_" + std::to_string(i) + ".png")).string(),
                MakeFrame(i, 1));
  }
  const std::vector<fs::path> files = ListImageFiles(dir);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "IMG_1.png");
  EXPECT_EQ(files[1].filename(), "IMG_2.png");
  EXPECT_EQ(files[2].filename(), "IMG_10.png");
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
  std::ofstream(dir / "repeat.txt") << "0\n1\n1\n2\n";
  options.times = dir / "repeat.txt";
  ExpectFileError((dir / "images").string(), "line 3: time repeats", options);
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
