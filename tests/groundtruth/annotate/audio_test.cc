#include "groundtruth/annotate/audio.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "groundtruth/annotate/clicks.h"
#include "localizer/base/error.h"
#include "localizer/base/process.h"
#include "localizer/dataset/video_file.h"

namespace vl::annotate {
namespace {
namespace fs = std::filesystem;

// Encodes small test media with the ffmpeg command-line tool (Debian's
// ffmpeg package, installed by vl.sh).
class AudioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!RunProcess(Quietly({"ffmpeg", "-version"})).ok()) {
      GTEST_SKIP() << "the ffmpeg command-line tool is not installed";
    }
    dir_ =
        fs::temp_directory_path() /
        ("vl_audio_test_" +
         std::string(
             ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  // 4 s of 48 kHz mono: hiss plus clicks at `clicks` (seconds).
  fs::path WriteRaw(const std::vector<double>& clicks, double level = 1.0) {
    const int rate = 48000;
    std::vector<float> samples(4 * rate);
    std::mt19937 rng(5);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (float& s : samples)
      s = static_cast<float>(level * 0.005 * normal(rng));
    for (double t : clicks) {
      const long start = std::lround(t * rate);
      for (long i = 0; i < 480; ++i) {
        const double tau = static_cast<double>(i) / rate;
        samples[start + i] +=
            static_cast<float>(level * 0.4 * std::exp(-tau / 0.0015) *
                               std::sin(2 * std::numbers::pi * 3800.0 * tau));
      }
    }
    const fs::path raw = dir_ / "audio.f32";
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(samples.data()),
               static_cast<std::streamsize>(samples.size() * sizeof(float)));
    return raw;
  }

  // Options running `argv` with its output captured (and dropped).
  static ProcessOptions Quietly(const std::vector<std::string>& argv) {
    ProcessOptions po;
    po.argv = argv;
    po.capture_stdout = po.capture_stderr = true;
    return po;
  }

  void Run(const std::vector<std::string>& command) {
    const ProcessResult r = RunProcess(Quietly(command));
    ASSERT_TRUE(r.ok()) << command.front() << ": " << r.Describe() << "\n"
                        << r.stderr_text;
  }

  fs::path dir_;
};

TEST_F(AudioTest, DecodesWavToTheSample) {
  const fs::path raw = WriteRaw({1.0, 2.5});
  const fs::path wav = dir_ / "clicks.wav";
  Run({"ffmpeg", "-y", "-f", "f32le", "-ar", "48000", "-ac", "1", "-i",
       raw.string(), "-ac", "2", "-c:a", "pcm_s16le", wav.string()});
  const AudioTrack audio = DecodeAudio(wav);
  EXPECT_EQ(audio.sample_rate, 48000);
  EXPECT_EQ(audio.samples.size(), 4u * 48000u);
  EXPECT_NEAR(audio.start_s, 0.0, 1e-9);
  const ClickDetection d = DetectClicks(audio, {});
  ASSERT_EQ(d.clicks.size(), 2u);
  EXPECT_NEAR(d.clicks[0].t, 1.0, 2.0 / 48000);
  EXPECT_NEAR(d.clicks[1].t, 2.5, 2.0 / 48000);
}

TEST_F(AudioTest, DecodesAVideosAacTrackAndItsFrames) {
  const fs::path raw = WriteRaw({1.0, 3.0});
  const fs::path mp4 = dir_ / "walk.mp4";
  Run({"ffmpeg",    "-y",         "-f",
       "lavfi",     "-i",         "color=c=gray:s=64x48:r=10:d=4",
       "-f",        "f32le",      "-ar",
       "48000",     "-ac",        "1",
       "-i",        raw.string(), "-c:v",
       "mpeg4",     "-c:a",       "aac",
       "-b:a",      "128k",       "-shortest",
       mp4.string()});
  const VideoFileInfo info = ProbeVideoFile(mp4);
  EXPECT_NEAR(info.nominal_fps, 10.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(info.frame_times.size()), 40.0, 1.0);
  EXPECT_NEAR(info.frame_times[10], 1.0, 1e-9);
  EXPECT_TRUE(info.has_audio);
  const AudioTrack audio = DecodeAudio(mp4);
  const ClickDetection d = DetectClicks(audio, {});
  ASSERT_EQ(d.clicks.size(), 2u);
  // AAC's priming delay is in the container's edit list; within 2 ms here.
  EXPECT_NEAR(d.clicks[0].t, 1.0, 0.002);
  EXPECT_NEAR(d.clicks[1].t, 3.0, 0.002);
}

TEST_F(AudioTest, VideoWithoutAudioOrNotMediaIsAFileError) {
  const fs::path mp4 = dir_ / "silent_film.mp4";
  Run({"ffmpeg", "-y", "-f", "lavfi", "-i", "color=c=gray:s=64x48:r=10:d=1",
       "-c:v", "mpeg4", mp4.string()});
  EXPECT_FALSE(ProbeVideoFile(mp4).has_audio);
  try {
    DecodeAudio(mp4);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("no audio"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("silent_film.mp4"), std::string::npos);
  }
  std::ofstream(dir_ / "junk.mp4") << "junk";
  EXPECT_THROW(DecodeAudio(dir_ / "junk.mp4"), FileError);
  EXPECT_THROW(ProbeVideoFile(dir_ / "missing.mp4"), FileError);
}

TEST_F(AudioTest, SilentTrackIsReportedAsSilent) {
  const fs::path wav = dir_ / "quiet.wav";
  Run({"ffmpeg", "-y", "-f", "lavfi", "-i", "anullsrc=r=44100:cl=mono", "-t",
       "1", "-c:a", "pcm_s16le", wav.string()});
  const AudioTrack audio = DecodeAudio(wav);
  EXPECT_EQ(audio.sample_rate, 44100);
  EXPECT_EQ(DetectClicks(audio, {}).status, ClickStatus::kSilent);
}

}  // namespace
}  // namespace vl::annotate
