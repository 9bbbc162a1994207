#include "evaluation/metrics/timing.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

TEST(TimingTest, ParsesSpecFields) {
  const TimingSummary s = ParseTiming(R"({
    "frames": 100, "frames_with_pose": 90, "poses_per_s": 12.5,
    "latency_ms": {"median": 40.0, "p95": 80.0},
    "stages": {"extract": {"count": 100, "mean_ms": 10, "median_ms": 9,
                           "p95_ms": 15, "max_ms": 20},
               "pose": {"count": 90, "median_ms": 2.5}},
    "future_field": [1, 2]})",
                                      "t.json");
  EXPECT_EQ(s.frames, 100);
  EXPECT_EQ(s.frames_with_pose, 90);
  EXPECT_DOUBLE_EQ(s.poses_per_s, 12.5);
  EXPECT_DOUBLE_EQ(s.latency_p95_ms, 80.0);
  ASSERT_EQ(s.stages.size(), 2u);
  EXPECT_DOUBLE_EQ(s.stages.at("extract").p95_ms, 15.0);
  EXPECT_DOUBLE_EQ(s.stages.at("pose").median_ms, 2.5);
  EXPECT_DOUBLE_EQ(s.stages.at("pose").max_ms, 0.0);
}

TEST(TimingTest, MalformedJsonNamesTheFile) {
  try {
    ParseTiming("{\"frames\": \"many\"}", "run/timing.json");
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("run/timing.json"), std::string::npos);
  }
  EXPECT_THROW(ParseTiming("{", "x"), FileError);
}

}  // namespace
}  // namespace vl
