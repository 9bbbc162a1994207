#include "groundtruth/annotate/clicks.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl::annotate {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A walk's soundtrack: rumble and hiss, loud footsteps every 0.55 s, and
// clicks (a 1.5 ms decaying 3.8 kHz ring plus noise) at `clicks`.
AudioTrack MakeSoundtrack(double duration_s, const std::vector<double>& clicks,
                          int rate = 48000, double click_level = 0.3,
                          double footstep_level = 0.15, uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  AudioTrack track;
  track.sample_rate = rate;
  track.samples.resize(static_cast<std::size_t>(duration_s * rate));
  double lp = 0.0;
  for (float& s : track.samples) {
    lp += 0.02 * (normal(rng) - lp);
    s = static_cast<float>(0.01 * (4.0 * lp + 0.3 * normal(rng)));
  }
  for (double t = 0.2; t < duration_s; t += 0.55) {
    const long start = std::lround(t * rate);
    double scuff = 0.0;
    for (long i = 0; i < rate * 8 / 100 &&
                     start + i < static_cast<long>(track.samples.size());
         ++i) {
      const double tau = static_cast<double>(i) / rate;
      scuff += 0.1 * (normal(rng) - scuff);
      track.samples[start + i] += static_cast<float>(
          footstep_level * std::exp(-tau / 0.02) *
          (0.7 * std::sin(kTwoPi * 70.0 * tau) + 0.3 * scuff));
    }
  }
  for (double t : clicks) {
    const long start = std::lround(t * rate);
    for (long i = 0;
         i < rate / 100 && start + i < static_cast<long>(track.samples.size());
         ++i) {
      const double tau = static_cast<double>(i) / rate;
      track.samples[start + i] += static_cast<float>(
          click_level * std::exp(-tau / 0.0015) *
          (0.6 * std::sin(kTwoPi * 3800.0 * tau) + 0.4 * normal(rng)));
    }
  }
  return track;
}

TEST(ClickDetectorOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(ClickDetectorOptions{}.Check());
}

TEST(ClickDetectorOptions, RejectsBadValues) {
  ClickDetectorOptions options;
  options.highpass_hz = 0;
  EXPECT_THROW(options.Check(), ConfigError);
}

TEST(DetectClicks, FindsClicksAmongFootstepsAndMergesDoublePresses) {
  const std::vector<double> truth = {1.013, 3.5021, 6.2507, 8.9, 11.377, 14.0};
  std::vector<double> presses = truth;
  presses.push_back(3.5021 + 0.17);  // Double presses.
  presses.push_back(11.377 + 0.22);
  std::sort(presses.begin(), presses.end());
  const AudioTrack audio = MakeSoundtrack(15.0, presses);
  const ClickDetection result = DetectClicks(audio, {});
  ASSERT_EQ(result.status, ClickStatus::kOk);
  ASSERT_EQ(result.clicks.size(), truth.size());
  EXPECT_EQ(result.merged_presses, 2);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(result.clicks[i].t, truth[i], 0.020) << "click " << i;
    // The onset is refined to well within a millisecond.
    EXPECT_NEAR(result.clicks[i].t, truth[i], 0.001) << "click " << i;
    EXPECT_GT(result.clicks[i].confidence, 0.0);
    EXPECT_LE(result.clicks[i].confidence, 1.0);
  }
  EXPECT_EQ(result.clicks[1].presses, 2);
}

TEST(DetectClicks, HonoursTheTrackStartAndOtherSampleRates) {
  AudioTrack audio = MakeSoundtrack(6.0, {2.0, 4.0}, 44100, 0.2, 0.3, 11);
  audio.start_s = 0.5;
  const ClickDetection result = DetectClicks(audio, {});
  ASSERT_EQ(result.clicks.size(), 2u);
  EXPECT_NEAR(result.clicks[0].t, 2.5, 0.002);
  EXPECT_NEAR(result.clicks[1].t, 4.5, 0.002);
}

TEST(DetectClicks, InventsNothingInFootstepsAndNoise) {
  const ClickDetection result = DetectClicks(MakeSoundtrack(20.0, {}), {});
  EXPECT_EQ(result.status, ClickStatus::kNoClicks);
  EXPECT_TRUE(result.clicks.empty());
}

TEST(DetectClicks, ReportsSilence) {
  AudioTrack audio;
  audio.sample_rate = 48000;
  audio.samples.assign(48000, 0.0f);
  EXPECT_EQ(DetectClicks(audio, {}).status, ClickStatus::kSilent);
}

TEST(MergeDoublePresses, KeepsTheFirstPress) {
  int merged = 0;
  const auto out = MergeDoublePresses(
      {{1.0, 0.5, 1}, {1.2, 0.9, 1}, {2.0, 0.4, 1}}, 0.3, &merged);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].t, 1.0);
  EXPECT_DOUBLE_EQ(out[0].confidence, 0.9);
  EXPECT_EQ(merged, 1);
}

class ClicksFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vl_clicks_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path Write(const std::string& name,
                              const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::filesystem::path dir_;
};

TEST_F(ClicksFiles, CsvRoundTrips) {
  const std::vector<Click> clicks = {{1.25, 0.5, 1}, {2.5000208, 1.0, 1}};
  WriteClicksCsv(dir_ / "c.csv", clicks);
  const auto back = ReadClicksCsv(dir_ / "c.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[1].t, 2.5000208, 1e-6);
  EXPECT_NEAR(back[0].confidence, 0.5, 1e-3);
  // A hand list in either form.
  EXPECT_EQ(ReadClickTimes(dir_ / "c.csv").size(), 2u);
  EXPECT_EQ(ReadClickTimes(Write("t.txt", "# hand made\n1.0\n\n2.5\n")).size(),
            2u);
}

TEST_F(ClicksFiles, MalformedListsNameFileAndLine) {
  try {
    ReadClickTimes(Write("bad.txt", "1.0\nabc\n"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadClickTimes(Write("dec.txt", "2.0\n1.0\n")), FileError);
  EXPECT_THROW(ReadClickTimes(Write("empty.txt", "")), FileError);
  EXPECT_THROW(
      ReadClicksCsv(Write("badcsv.csv", "index,t,confidence\n0,x,1\n")),
      FileError);
}

}  // namespace
}  // namespace vl::annotate
