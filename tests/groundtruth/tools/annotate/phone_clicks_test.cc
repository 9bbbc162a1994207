// Clicks on a phone's variable-frame-rate video: vl-annotate clicks on a
// `vl-synth --phone` walk, its click times and ground-truth times checked
// against the synthesizer's exact truth.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/csv.h"
#include "localizer/geometry/tum.h"
#include "tests/localizer/base/run_tool.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

using testing_util::RunTool;

constexpr double kToleranceS = 0.020;  // The target: 20 ms.

// The distance from t to the nearest of `sorted` times.
double NearestGap(const std::vector<double>& sorted, double t) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
  double gap = 1e300;
  if (it != sorted.end()) gap = *it - t;
  if (it != sorted.begin()) gap = std::min(gap, t - *(it - 1));
  return gap;
}

std::vector<double> TimesOf(const Trajectory& trajectory) {
  std::vector<double> times;
  for (const StampedPose& p : trajectory) times.push_back(p.t);
  return times;
}

// The phone's survey walk clicks at the landmarks as its query walks do; a
// 34 m street passes two poles (10 m and 30 m), small frames keep it quick.
// Its frame intervals are jittered and some frames dropped, so that
// index / fps is several frame intervals off the true times by the end.
TEST(PhoneClicks, GroundTruthTimesWithin20MsOfTheTruth) {
  const fs::path dir = testing_util::TempDir("vl_phone_clicks");
  const fs::path synth = dir / "synth";
  ProcessResult r = RunTool(
      "vl-synth", {"--world", "street", "--quick", "--phone", "--survey-only",
                   "--length-m", "34", "--size", "160x96", "--seed", "1",
                   "--threads", "2", "--out", synth.string()});
  ASSERT_TRUE(r.ok()) << r.stderr_text;
  const fs::path clicks = dir / "clicks.csv", gt = dir / "gt.txt";
  r = RunTool("vl-annotate", {"clicks", (synth / "survey.mp4").string(),
                              "--landmarks", (synth / "landmarks.csv").string(),
                              "--path", (synth / "path.csv").string(), "--out",
                              clicks.string(), "--gt-out", gt.string()});
  ASSERT_TRUE(r.ok()) << r.stderr_text;

  // Each click at its landmark pass.
  const std::vector<double> found = ReadCsv(clicks).Values("t");
  const std::vector<double> truth =
      ReadCsv(synth / "survey_clicks.csv").Values("t");
  ASSERT_EQ(found.size(), 2u);
  ASSERT_EQ(found.size(), truth.size());
  double click_error = 0.0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    click_error = std::max(click_error, std::abs(found[i] - truth[i]));
  }

  // Each ground-truth time a frame's true presentation time, and every frame
  // between the clicks given one.
  const std::vector<double> frames = TimesOf(ReadTum(synth / "survey_gt.txt"));
  const std::vector<double> stamped = TimesOf(ReadTum(gt));
  double time_error = 0.0;
  for (const double t : stamped) {
    time_error = std::max(time_error, NearestGap(frames, t));
  }
  const long between = std::count_if(
      frames.begin(), frames.end(),
      [&](double t) { return t >= found.front() && t <= found.back(); });
  std::printf(
      "clicks: largest deviation %.3f ms over %zu clicks; ground truth: "
      "largest deviation from a frame's time %.3f ms over %zu poses (%ld "
      "frames between the clicks)\n",
      1e3 * click_error, found.size(), 1e3 * time_error, stamped.size(),
      between);
  EXPECT_LE(click_error, kToleranceS);
  EXPECT_LE(time_error, kToleranceS);
  EXPECT_EQ(static_cast<long>(stamped.size()), between);
  EXPECT_GT(between, 100);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
