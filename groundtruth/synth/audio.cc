#include "groundtruth/synth/audio.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Adds a sharp mechanical click: a broadband transient with a short ring.
void AddClick(std::vector<float>& out, int rate, double t, double level,
              std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const long start = std::lround(t * rate);
  const long len = rate / 100;  // 10 ms.
  for (long i = 0; i < len; ++i) {
    const long j = start + i;
    if (j < 0 || j >= static_cast<long>(out.size())) continue;
    const double tau = static_cast<double>(i) / rate;
    const double env = std::exp(-tau / 0.0015);
    const double ring = std::sin(kTwoPi * 3800.0 * tau);
    out[j] +=
        static_cast<float>(level * env * (0.6 * ring + 0.4 * normal(rng)));
  }
}

// Adds a footstep: a low thump with some scuff noise.
void AddFootstep(std::vector<float>& out, int rate, double t, double level,
                 std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const long start = std::lround(t * rate);
  const long len = rate * 8 / 100;  // 80 ms.
  double lp = 0.0;
  for (long i = 0; i < len; ++i) {
    const long j = start + i;
    if (j < 0 || j >= static_cast<long>(out.size())) continue;
    const double tau = static_cast<double>(i) / rate;
    const double env = std::exp(-tau / 0.02);
    lp += 0.1 * (normal(rng) - lp);
    out[j] += static_cast<float>(
        level * env * (0.7 * std::sin(kTwoPi * 70.0 * tau) + 0.3 * lp));
  }
}

}  // namespace

void AudioOptions::Check() const {
  CheckOption(sample_rate >= 8000 && sample_rate <= 192000,
              "audio: sample_rate must be in [8000, 192000]");
  CheckOption(click_jitter_s >= 0.0, "audio: click_jitter_s must be >= 0");
  CheckOption(
      double_press_probability >= 0.0 && double_press_probability <= 1.0,
      "audio: double_press_probability must be in [0, 1]");
  CheckOption(double_press_gap_s > 0.05,
              "audio: double_press_gap_s must be > 0.05");
  CheckOption(click_level > 0.0 && click_level <= 1.0,
              "audio: click_level must be in (0, 1]");
  CheckOption(noise_level >= 0.0 && footstep_level >= 0.0,
              "audio: levels must be non-negative");
  CheckOption(step_hz > 0.0, "audio: step_hz must be positive");
}

Soundtrack SynthesizeSoundtrack(double duration_s,
                                const std::vector<double>& pass_times,
                                const AudioOptions& options) {
  options.Check();
  CheckOption(duration_s > 0.0, "audio: duration must be positive");
  Soundtrack track;
  track.sample_rate = options.sample_rate;
  const int rate = options.sample_rate;
  track.samples.assign(static_cast<std::size_t>(std::ceil(duration_s * rate)),
                       0.0f);
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  // Background: low-passed (traffic-like rumble) plus a little hiss.
  double lp = 0.0;
  for (float& s : track.samples) {
    lp += 0.02 * (normal(rng) - lp);
    s = static_cast<float>(options.noise_level *
                           (4.0 * lp + 0.3 * normal(rng)));
  }
  if (options.footstep_level > 0.0) {
    const double period = 1.0 / options.step_hz;
    for (double t = uniform(rng) * period; t < duration_s; t += period) {
      const double level = options.footstep_level * (0.8 + 0.4 * uniform(rng));
      AddFootstep(track.samples, rate, t + 0.01 * normal(rng), level, rng);
    }
  }
  for (std::size_t i = 0; i < pass_times.size(); ++i) {
    const double t = pass_times[i] + options.click_jitter_s * normal(rng);
    const bool twice = uniform(rng) < options.double_press_probability;
    const double gap = options.double_press_gap_s * (0.7 + 0.6 * uniform(rng));
    if (t >= 0.0 && t < duration_s) {
      track.clicks.push_back({static_cast<int>(i), t, false});
    }
    if (twice && t + gap >= 0.0 && t + gap < duration_s) {
      track.clicks.push_back({static_cast<int>(i), t + gap, true});
    }
  }
  std::sort(track.clicks.begin(), track.clicks.end(),
            [](const Click& a, const Click& b) { return a.t < b.t; });
  for (const Click& c : track.clicks) {
    AddClick(track.samples, rate, c.t, options.click_level, rng);
  }
  for (float& s : track.samples) s = std::clamp(s, -1.0f, 1.0f);
  return track;
}

}  // namespace vl::synth
