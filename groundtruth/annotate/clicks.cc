#include "groundtruth/annotate/clicks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include <spdlog/spdlog.h>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"
#include "localizer/dataset/landmark_passes.h"

namespace vl::annotate {
namespace {

// RBJ cookbook biquad high-pass, Butterworth Q.
void HighPassInPlace(std::vector<float>& x, double rate, double corner_hz) {
  const double w0 = 2.0 * std::numbers::pi * corner_hz / rate;
  const double alpha = std::sin(w0) / std::numbers::sqrt2;  // Q = 1/sqrt(2).
  const double cw = std::cos(w0);
  const double a0 = 1.0 + alpha;
  const double b0 = (1.0 + cw) / 2.0 / a0, b1 = -(1.0 + cw) / a0, b2 = b0;
  const double a1 = -2.0 * cw / a0, a2 = (1.0 - alpha) / a0;
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (float& v : x) {
    const double x0 = v;
    const double y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x0;
    y2 = y1;
    y1 = y0;
    v = static_cast<float>(y0);
  }
}

}  // namespace

void ClickDetectorOptions::Check() const {
  CheckOption(highpass_hz > 0, "clicks: highpass_hz must be > 0");
  CheckOption(envelope_ms > 0 && hop_ms > 0,
              "clicks: envelope_ms and hop_ms must be > 0");
  CheckOption(background_s > 10 * envelope_ms / 1000.0,
              "clicks: background_s must be much longer than envelope_ms");
  CheckOption(threshold_mads > 0 && min_ratio >= 1,
              "clicks: threshold_mads > 0, min_ratio >= 1");
  CheckOption(min_separation_s > 0 && merge_s >= 0 && max_event_s > 0,
              "clicks: min_separation_s and max_event_s > 0, merge_s >= 0");
  CheckOption(silence_rms >= 0, "clicks: silence_rms must be >= 0");
}

std::vector<Click> MergeDoublePresses(const std::vector<Click>& clicks,
                                      double merge_s, int* merged) {
  std::vector<Click> out;
  int count = 0;
  for (const Click& c : clicks) {
    if (!out.empty() && c.t - out.back().t < merge_s) {
      out.back().confidence = std::max(out.back().confidence, c.confidence);
      out.back().presses += c.presses;
      ++count;
      continue;
    }
    out.push_back(c);
  }
  if (merged != nullptr) *merged = count;
  return out;
}

namespace {

bool IsSilent(const AudioTrack& audio, const ClickDetectorOptions& options) {
  if (audio.samples.empty() || audio.sample_rate <= 0) return true;
  double energy = 0.0;
  for (float v : audio.samples) energy += static_cast<double>(v) * v;
  return std::sqrt(energy / audio.samples.size()) < options.silence_rms;
}

// RMS envelope of `hp`, one value per hop, over a centred window of
// 2 * half + 1 samples.
std::vector<double> RmsEnvelope(const std::vector<float>& hp, long hop,
                                long half) {
  const long n = static_cast<long>(hp.size());
  std::vector<double> prefix(static_cast<std::size_t>(n) + 1, 0.0);
  for (long i = 0; i < n; ++i)
    prefix[i + 1] = prefix[i] + static_cast<double>(hp[i]) * hp[i];
  const long frames = (n + hop - 1) / hop;
  std::vector<double> env(static_cast<std::size_t>(frames));
  for (long k = 0; k < frames; ++k) {
    const long c = k * hop;
    const long a = std::max(0L, c - half), b = std::min(n, c + half + 1);
    env[k] = std::sqrt((prefix[b] - prefix[a]) / std::max(1L, b - a));
  }
  return env;
}

// Running median and MAD of the envelope on a coarse grid, interpolated:
// clicks are rare, so they barely move either statistic.
class Background {
 public:
  Background(const std::vector<double>& env,
             const ClickDetectorOptions& options) {
    const long frames = static_cast<long>(env.size());
    const long window = std::max(
        10L, std::lround(options.background_s * 1000.0 / options.hop_ms));
    stride_ = std::max(1L, window / 10);
    for (long g = 0; g * stride_ < frames + stride_; ++g) {
      const long c = std::min(g * stride_, frames - 1);
      const long a = std::max(0L, c - window / 2),
                 b = std::min(frames, c + window / 2 + 1);
      std::vector<double> w(env.begin() + a, env.begin() + b);
      const double med = MiddleValue(w);
      for (double& v : w) v = std::abs(v - med);
      med_.push_back(med);
      mad_.push_back(1.4826 * MiddleValue(std::move(w)));
      if (c == frames - 1) break;
    }
  }

  // Median and MAD at envelope frame k.
  void At(long k, double* med, double* mad) const {
    const double g = static_cast<double>(k) / stride_;
    const long last = static_cast<long>(med_.size()) - 1;
    const long g0 = std::min(static_cast<long>(g), last);
    const long g1 = std::min(g0 + 1, last);
    const double f = std::clamp(g - g0, 0.0, 1.0);
    *med = med_[g0] * (1 - f) + med_[g1] * f;
    *mad = mad_[g0] * (1 - f) + mad_[g1] * f;
  }

 private:
  long stride_ = 1;
  std::vector<double> med_, mad_;
};

std::vector<double> Thresholds(long frames, const Background& background,
                               const ClickDetectorOptions& options) {
  const double floor = 1e-9;
  std::vector<double> threshold(static_cast<std::size_t>(frames));
  for (long k = 0; k < frames; ++k) {
    double med = 0, mad = 0;
    background.At(k, &med, &mad);
    threshold[k] = std::max(
        {med + options.threshold_mads * mad, options.min_ratio * med, floor});
  }
  return threshold;
}

// The filtered signal with its envelope, thresholds and background: what
// the event search reads.
struct ClickSignal {
  std::vector<float> hp;  // High-passed samples.
  std::vector<double> env, threshold;
  long hop = 1, half = 1;  // Samples per envelope frame; half window.
  double rate = 0.0;       // Samples per second.
};

// Onset to the sample: the first sample, from a little before the event,
// whose filtered amplitude rises clearly above the background.
long OnsetSample(const ClickSignal& sig, const Background& background,
                 long start, long peak) {
  const long n = static_cast<long>(sig.hp.size());
  const long peak_sample = peak * sig.hop;
  const long search_from = std::max(0L, start * sig.hop - 2 * sig.half);
  const long search_to = std::min(n - 1, peak_sample + sig.half);
  double peak_abs = 0.0;
  for (long i = search_from; i <= search_to; ++i) {
    peak_abs = std::max(peak_abs, static_cast<double>(std::abs(sig.hp[i])));
  }
  double med = 0, mad = 0;
  background.At(start, &med, &mad);
  const double level = std::max(0.25 * peak_abs, 4.0 * med);
  for (long i = search_from; i <= search_to; ++i) {
    if (std::abs(sig.hp[i]) >= level) return i;
  }
  return peak_sample;
}

// Events: runs of frames above threshold, joined across gaps shorter than
// min_separation_s; events longer than max_event_s are not clicks.
std::vector<Click> FindPresses(const ClickSignal& sig,
                               const Background& background, double start_s,
                               const ClickDetectorOptions& options) {
  const std::vector<double>& env = sig.env;
  const long frames = static_cast<long>(env.size());
  const long join = std::max(
      1L, std::lround(options.min_separation_s * 1000.0 / options.hop_ms));
  std::vector<Click> presses;
  long k = 0;
  while (k < frames) {
    if (env[k] <= sig.threshold[k]) {
      ++k;
      continue;
    }
    const long start = k;
    long last = k, peak = k;
    for (long j = k; j < frames && j - last <= join; ++j) {
      if (env[j] > sig.threshold[j]) {
        last = j;
        if (env[j] > env[peak]) peak = j;
      }
    }
    k = last + 1;
    const double duration_s = (last - start + 1) * options.hop_ms * 1e-3;
    if (duration_s > options.max_event_s) {
      spdlog::debug("clicks: ignoring a {:.0f} ms event at {:.3f} s (too long)",
                    duration_s * 1e3, start_s + start * sig.hop / sig.rate);
      continue;
    }
    Click click;
    click.t = start_s + OnsetSample(sig, background, start, peak) / sig.rate;
    click.confidence =
        std::clamp(1.0 - sig.threshold[peak] / env[peak], 0.0, 1.0);
    presses.push_back(click);
  }
  return presses;
}

}  // namespace

ClickDetection DetectClicks(const AudioTrack& audio,
                            const ClickDetectorOptions& options) {
  options.Check();
  ClickDetection result;
  if (IsSilent(audio, options)) {
    result.status = ClickStatus::kSilent;
    return result;
  }
  ClickSignal sig;
  sig.rate = audio.sample_rate;
  sig.hp = audio.samples;
  const double corner = std::min(options.highpass_hz, 0.45 * sig.rate);
  HighPassInPlace(sig.hp, sig.rate, corner);
  HighPassInPlace(sig.hp, sig.rate, corner);
  sig.hop = std::max(1L, std::lround(options.hop_ms * 1e-3 * sig.rate));
  sig.half =
      std::max(1L, std::lround(options.envelope_ms * 1e-3 * sig.rate / 2));
  sig.env = RmsEnvelope(sig.hp, sig.hop, sig.half);
  const Background background(sig.env, options);
  result.noise_rms = MiddleValue(sig.env);
  sig.threshold =
      Thresholds(static_cast<long>(sig.env.size()), background, options);
  const std::vector<Click> presses =
      FindPresses(sig, background, audio.start_s, options);
  result.clicks =
      MergeDoublePresses(presses, options.merge_s, &result.merged_presses);
  if (result.clicks.empty()) result.status = ClickStatus::kNoClicks;
  spdlog::info(
      "clicks: {} clicks ({} double presses merged), noise envelope {:.2e}",
      result.clicks.size(), result.merged_presses, result.noise_rms);
  return result;
}

std::string ClicksCsv(const std::vector<Click>& clicks) {
  CsvWriter csv({"index", "t", "confidence"});
  for (std::size_t i = 0; i < clicks.size(); ++i) {
    csv.AddRow({std::to_string(i), FormatFixed(clicks[i].t, 6),
                FormatFixed(clicks[i].confidence, 3)});
  }
  return csv.text();
}

void WriteClicksCsv(const std::filesystem::path& path,
                    const std::vector<Click>& clicks) {
  WriteFileAtomic(path, ClicksCsv(clicks));
}

namespace {
void CheckIncreasing(const std::filesystem::path& path,
                     const std::vector<Click>& clicks,
                     const std::vector<int>& lines) {
  for (std::size_t i = 0; i < clicks.size(); ++i) {
    if (clicks[i].t < 0) {
      throw FileError(path.string(),
                      "line " + std::to_string(lines[i]) + ": negative time");
    }
    if (i > 0 && clicks[i].t <= clicks[i - 1].t) {
      throw FileError(path.string(), "line " + std::to_string(lines[i]) +
                                         ": times must increase");
    }
  }
}
}  // namespace

std::vector<Click> ReadClicksCsv(const std::filesystem::path& path) {
  std::vector<Click> clicks;
  for (const ClickRow& row : ReadClickRows(path)) {
    Click c;
    c.t = row.t;
    c.confidence = row.confidence;
    clicks.push_back(c);
  }
  return clicks;
}

std::vector<Click> ReadClickTimes(const std::filesystem::path& path) {
  std::vector<Click> clicks;
  std::vector<int> lines;
  for (const auto& [number, line] : DataLines(ReadFile(path))) {
    const char first = line[line.find_first_not_of(" \t\r")];
    const bool numeric = std::isdigit(static_cast<unsigned char>(first)) ||
                         first == '.' || first == '-' || first == '+';
    if (!numeric && clicks.empty()) {
      return ReadClicksCsv(path);  // A header line: it is a CSV table.
    }
    const std::optional<double> t = ParseSingleNumber(line);
    if (!t) {
      throw FileError(path.string(), "line " + std::to_string(number) +
                                         ": expected one time in seconds");
    }
    Click c;
    c.t = *t;
    clicks.push_back(c);
    lines.push_back(number);
  }
  if (clicks.empty()) throw FileError(path.string(), "no click times");
  CheckIncreasing(path, clicks, lines);
  return clicks;
}

}  // namespace vl::annotate
