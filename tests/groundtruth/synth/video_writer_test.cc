#include "groundtruth/synth/video_writer.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

extern "C" {
#include <libavformat/avformat.h>
}

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/opencv_interop.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl::synth {
namespace {

namespace fs = std::filesystem;

// A moving gradient with a square, so the encoder has something to code.
Image TestFrame(int w, int h, int i) {
  Image img(w, h, 3);
  for (int y = 0; y < h; ++y) {
    uint8_t* row = img.row(y);
    for (int x = 0; x < w; ++x) {
      const bool square =
          std::abs(x - 20 - 3 * i) < 10 && std::abs(y - h / 2) < 10;
      row[3 * x + 0] = static_cast<uint8_t>(square ? 250 : (x * 255) / w);
      row[3 * x + 1] = static_cast<uint8_t>(square ? 30 : (y * 255) / h);
      row[3 * x + 2] = static_cast<uint8_t>(square ? 30 : 128);
    }
  }
  return img;
}

void WriteClip(const fs::path& path, bool audio, int frames = 15) {
  VideoWriterOptions o;
  o.width = 160;
  o.height = 96;
  o.fps = 15;
  o.audio_sample_rate = audio ? 48000 : 0;
  VideoWriter writer(path, o);
  if (audio) {
    std::vector<float> samples(48000, 0.0f);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i] = 0.2f * std::sin(2.0 * M_PI * 440.0 * i / 48000.0);
    }
    writer.SetAudio(samples);
  }
  for (int i = 0; i < frames; ++i) writer.WriteFrame(TestFrame(160, 96, i));
  writer.Finish();
}

TEST(VideoWriterOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(VideoWriterOptions{}.Check());
  VideoWriterOptions odd;
  odd.width = 641;
  EXPECT_THROW(odd.Check(), ConfigError);
}

TEST(VideoWriter, WritesH264Mp4ThatDecodesCloseToTheInput) {
  const fs::path dir = testing_util::TempDir("vl_video_writer_decode");
  const fs::path path = dir / "clip.mp4";
  WriteClip(path, true);
  cv::VideoCapture cap(path.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened());
  cv::Mat frame;
  int n = 0;
  while (cap.read(frame)) {
    ASSERT_EQ(frame.cols, 160);
    ASSERT_EQ(frame.rows, 96);
    const Image ref = TestFrame(160, 96, n);
    EXPECT_GT(cv::PSNR(frame, AsMat(ref)), 28.0) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, 15);

  AVFormatContext* ctx = nullptr;
  ASSERT_EQ(avformat_open_input(&ctx, path.c_str(), nullptr, nullptr), 0);
  ASSERT_GE(avformat_find_stream_info(ctx, nullptr), 0);
  bool h264 = false, aac = false;
  for (unsigned i = 0; i < ctx->nb_streams; ++i) {
    const AVCodecParameters* p = ctx->streams[i]->codecpar;
    h264 |= p->codec_id == AV_CODEC_ID_H264 && p->format == AV_PIX_FMT_YUV420P;
    aac |= p->codec_id == AV_CODEC_ID_AAC && p->sample_rate == 48000;
  }
  avformat_close_input(&ctx);
  EXPECT_TRUE(h264);
  EXPECT_TRUE(aac);
  fs::remove_all(dir);
}

TEST(VideoWriter, IsDeterministic) {
  const fs::path dir = testing_util::TempDir("vl_video_writer_determinism");
  WriteClip(dir / "a.mp4", true);
  WriteClip(dir / "b.mp4", true);
  EXPECT_EQ(ReadFile(dir / "a.mp4"), ReadFile(dir / "b.mp4"));
  fs::remove_all(dir);
}

TEST(VideoWriter, LeavesNothingWithoutFinish) {
  const fs::path dir = testing_util::TempDir("vl_video_writer_abandon");
  {
    VideoWriterOptions o;
    o.width = 64;
    o.height = 64;
    VideoWriter writer(dir / "x.mp4", o);
    writer.WriteFrame(TestFrame(64, 64, 0));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(VideoWriter, RejectsWrongFrameSizeAndUnwritablePath) {
  const fs::path dir = testing_util::TempDir("vl_video_writer_errors");
  VideoWriterOptions o;
  o.width = 64;
  o.height = 64;
  VideoWriter writer(dir / "x.mp4", o);
  EXPECT_THROW(writer.WriteFrame(TestFrame(32, 32, 0)), ConfigError);
  EXPECT_THROW(VideoWriter(dir / "missing" / "x.mp4", o), FileError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl::synth
