#include "evaluation/results/run_result.h"

#include <vector>

#include <gtest/gtest.h>

namespace vl {
namespace {

PeerResult Scored(int seed, double median_m) {
  PeerResult p;
  p.seed = seed;
  p.status = RunStatus::kOk;
  p.errors = ErrorSummary();
  p.errors->position_m.median = median_m;
  p.errors->position_m.p95 = 2.0 * median_m;
  p.errors->coverage = 1.0;
  return p;
}

PeerResult Failed(int seed) {
  PeerResult p;
  p.seed = seed;
  p.error = "mapper failed";
  return p;
}

// The run of the median median stands for the peer, with every run's brief
// by seed.
TEST(MedianPeerRunTest, PicksTheRunOfTheMedianMedian) {
  const PeerResult m =
      MedianPeerRun({Scored(0, 0.195), Scored(1, 0.075), Scored(2, 0.090)});
  EXPECT_EQ(m.seed, 2);
  EXPECT_DOUBLE_EQ(m.errors->position_m.median, 0.090);
  EXPECT_DOUBLE_EQ(m.errors->position_m.p95, 0.180);
  ASSERT_EQ(m.repeats.size(), 3u);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(m.repeats[r].seed, r);
  EXPECT_DOUBLE_EQ(*m.repeats[0].median_m, 0.195);
  EXPECT_DOUBLE_EQ(*m.repeats[0].p95_m, 0.390);
  EXPECT_DOUBLE_EQ(*m.repeats[1].coverage, 1.0);
}

// A failed run ranks as the worst: with one failure of three the worse of
// the scored runs is the median; with two the peer's figure is a failure.
TEST(MedianPeerRunTest, AFailedRunCountsAsTheWorst) {
  PeerResult m = MedianPeerRun({Scored(0, 0.1), Failed(1), Scored(2, 0.2)});
  EXPECT_EQ(m.seed, 2);
  EXPECT_EQ(m.status, RunStatus::kOk);
  EXPECT_EQ(m.repeats[1].status, RunStatus::kFailed);
  EXPECT_EQ(m.repeats[1].error, "mapper failed");
  EXPECT_FALSE(m.repeats[1].median_m.has_value());
  m = MedianPeerRun({Failed(0), Scored(1, 0.1), Failed(2)});
  EXPECT_EQ(m.status, RunStatus::kFailed);
  EXPECT_EQ(m.repeats.size(), 3u);
}

// An even count takes the lower middle; a single run is itself, without
// repeats.
TEST(MedianPeerRunTest, EvenCountTakesTheLowerMiddleAndOneRunIsItself) {
  EXPECT_EQ(MedianPeerRun({Scored(0, 0.3), Scored(1, 0.1)}).seed, 1);
  EXPECT_EQ(MedianPeerRun({Scored(0, 0.1), Scored(1, 0.2), Scored(2, 0.4),
                           Scored(3, 0.3)})
                .seed,
            1);
  const PeerResult one = MedianPeerRun({Scored(0, 0.1)});
  EXPECT_TRUE(one.repeats.empty());
  EXPECT_DOUBLE_EQ(one.errors->position_m.median, 0.1);
  EXPECT_EQ(MedianPeerRun({}).status, RunStatus::kFailed);
}

}  // namespace
}  // namespace vl
