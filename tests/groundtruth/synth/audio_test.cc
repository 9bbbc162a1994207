#include "groundtruth/synth/audio.h"

#include <cmath>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

TEST(AudioOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(AudioOptions{}.Check());
  AudioOptions bad;
  bad.sample_rate = 100;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(Soundtrack, ClicksFollowPassTimesWithHumanJitter) {
  std::vector<double> pass;
  for (int i = 0; i < 400; ++i) pass.push_back(1.0 + 2.0 * i);
  AudioOptions o;
  o.sample_rate = 8000;
  const Soundtrack s = SynthesizeSoundtrack(802.0, pass, o);
  EXPECT_EQ(s.samples.size(), 802u * 8000u);
  int firsts = 0, repeats = 0;
  double sum2 = 0.0;
  for (const Click& c : s.clicks) {
    if (c.repeat) {
      ++repeats;
      continue;
    }
    ++firsts;
    const double dt = c.t - pass[c.index];
    sum2 += dt * dt;
    EXPECT_LT(std::abs(dt), 0.6);
  }
  EXPECT_GT(firsts, 390);
  const double sd = std::sqrt(sum2 / firsts);
  EXPECT_NEAR(sd, 0.1, 0.02);
  // About 15% double presses.
  EXPECT_GT(repeats, 30);
  EXPECT_LT(repeats, 90);
  for (std::size_t i = 1; i < s.clicks.size(); ++i) {
    EXPECT_LE(s.clicks[i - 1].t, s.clicks[i].t);
  }
}

TEST(Soundtrack, ClickIsAudibleAboveTheBackground) {
  AudioOptions o;
  o.double_press_probability = 0.0;
  o.click_jitter_s = 0.0;
  const Soundtrack s = SynthesizeSoundtrack(4.0, {2.0}, o);
  ASSERT_EQ(s.clicks.size(), 1u);
  auto peak = [&](double t0, double t1) {
    float p = 0.0f;
    for (long i = std::lround(t0 * s.sample_rate);
         i < std::lround(t1 * s.sample_rate); ++i) {
      p = std::max(p, std::abs(s.samples[i]));
    }
    return p;
  };
  EXPECT_GT(peak(2.0, 2.005), 3.0f * peak(0.5, 1.5));
  for (float v : s.samples) ASSERT_LE(std::abs(v), 1.0f);
}

TEST(Soundtrack, DeterministicAndDropsPressesOutsideTheVideo) {
  AudioOptions o;
  const Soundtrack a = SynthesizeSoundtrack(5.0, {-10.0, 2.5, 50.0}, o);
  const Soundtrack b = SynthesizeSoundtrack(5.0, {-10.0, 2.5, 50.0}, o);
  EXPECT_EQ(a.samples, b.samples);
  ASSERT_FALSE(a.clicks.empty());
  for (const Click& c : a.clicks) EXPECT_EQ(c.index, 1);
}

}  // namespace
}  // namespace vl::synth
