#include "localizer/mapping/model_repair.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

// A drive as the bent KITTI model's: every 2nd video frame of 160 at 10 fps
// selected, all pairs matched in a 300-frame window whose first 20 frames
// keep every match.
struct Drive {
  std::vector<SurveyPlace> places;
  std::vector<PairResult> pairs;
  WindowSchedule schedule;

  Drive() {
    std::vector<int> frames;
    for (int f = 0; f < 160; f += 2) frames.push_back(f);
    places = PlacesAtFrameRate(frames, 10.0);
    schedule.window = 300;
    schedule.full_gap_frames = 20;
    schedule.UseOnly(true, false, false);
    for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
      for (int j = i + 1; j < static_cast<int>(frames.size()); ++j) {
        PairResult pair;
        pair.image1 = i;
        pair.image2 = j;
        pairs.push_back(pair);
      }
    }
  }
  // Indices of the pairs `gap` or more video frames apart, every `every`-th.
  std::vector<int> PairsAtLeast(int gap, int every = 1) const {
    std::vector<int> found;
    int n = 0;
    for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
      const int g =
          places[pairs[i].image2].frame - places[pairs[i].image1].frame;
      if (g >= gap && n++ % every == 0) found.push_back(i);
    }
    return found;
  }
  int Gap(const PairResult& pair) const {
    return places[pair.image2].frame - places[pair.image1].frame;
  }
};

TEST(ModelRepairTest, OptionsAreChecked) {
  EXPECT_NO_THROW(RepairOptions{}.Check());
  RepairOptions o;
  o.max_rounds = -1;
  EXPECT_THROW(o.Check(), ConfigError);
}

// Only distant pairs disagree: the window is narrowed just short of the
// nearest, so every pair that far or farther goes, judged or not, and every
// nearer pair stays.
TEST(ModelRepairTest, DistantDisagreementNarrowsTheWindow) {
  const Drive drive;
  const std::vector<int> disagreeing = drive.PairsAtLeast(100, 7);
  ASSERT_FALSE(disagreeing.empty());
  const int nearest = drive.Gap(drive.pairs[disagreeing.front()]);
  ASSERT_GE(nearest, 100);
  const RepairPlan plan =
      PlanRepair(drive.pairs, disagreeing, drive.places, drive.schedule, true);
  EXPECT_EQ(plan.action, RepairPlan::Action::kNarrowWindow);
  EXPECT_EQ(plan.ActionName(), "narrow_window");
  EXPECT_EQ(plan.window.window, nearest - 1);
  EXPECT_EQ(plan.window.window_s, 0.0);
  int dropped = 0;
  for (std::size_t i = 0; i < drive.pairs.size(); ++i) {
    EXPECT_EQ(plan.keep[i], drive.Gap(drive.pairs[i]) < nearest) << i;
    dropped += plan.keep[i] ? 0 : 1;
  }
  EXPECT_EQ(plan.dropped_pairs, dropped);
  EXPECT_GT(dropped, static_cast<int>(disagreeing.size()));
  EXPECT_EQ(plan.disagreeing_pairs, static_cast<int>(disagreeing.size()));
  EXPECT_EQ(KeptPairs(drive.pairs, plan).size(), drive.pairs.size() - dropped);
  EXPECT_NE(plan.detail.find("narrowed to " + std::to_string(nearest - 1) +
                             " video frames"),
            std::string::npos)
      << plan.detail;
}

// A near pair (within the full-match gap) disagrees too: the window is not
// to blame, and only the disagreeing pairs go.
TEST(ModelRepairTest, NearDisagreementDropsThePairs) {
  const Drive drive;
  std::vector<int> disagreeing = drive.PairsAtLeast(100, 7);
  disagreeing.insert(disagreeing.begin(), 0);  // Frames 0 and 2.
  ASSERT_EQ(drive.Gap(drive.pairs[0]), 2);
  const RepairPlan plan =
      PlanRepair(drive.pairs, disagreeing, drive.places, drive.schedule, true);
  EXPECT_EQ(plan.action, RepairPlan::Action::kDropPairs);
  EXPECT_EQ(plan.dropped_pairs, static_cast<int>(disagreeing.size()));
  const std::vector<PairResult> kept = KeptPairs(drive.pairs, plan);
  EXPECT_EQ(kept.size(), drive.pairs.size() - disagreeing.size());
  EXPECT_FALSE(plan.keep[0]);
  EXPECT_TRUE(plan.keep[1]);
  EXPECT_FALSE(plan.keep[disagreeing.back()]);
}

// An image set without video order has no window to narrow.
TEST(ModelRepairTest, UnorderedSetsDropThePairs) {
  const Drive drive;
  const std::vector<int> disagreeing = drive.PairsAtLeast(100, 7);
  const RepairPlan plan =
      PlanRepair(drive.pairs, disagreeing, drive.places, drive.schedule, false);
  EXPECT_EQ(plan.action, RepairPlan::Action::kDropPairs);
  EXPECT_EQ(plan.dropped_pairs, static_cast<int>(disagreeing.size()));
}

// No pair disagrees, yet the model failed: the distant pairs go, the window
// narrowed to the full-match gap; with no distant pair (or no window) there
// is nothing to repair.
TEST(ModelRepairTest, WithoutDisagreementTheDistantPairsGo) {
  const Drive drive;
  const RepairPlan plan =
      PlanRepair(drive.pairs, {}, drive.places, drive.schedule, true);
  EXPECT_EQ(plan.action, RepairPlan::Action::kNarrowWindow);
  // Short of the nearest distant pair, 22 video frames apart.
  EXPECT_EQ(plan.window.window, 21);
  for (std::size_t i = 0; i < drive.pairs.size(); ++i) {
    EXPECT_EQ(plan.keep[i],
              drive.Gap(drive.pairs[i]) <= drive.schedule.full_gap_frames)
        << i;
  }
  EXPECT_GT(plan.dropped_pairs, 0);

  const RepairPlan unordered =
      PlanRepair(drive.pairs, {}, drive.places, drive.schedule, false);
  EXPECT_EQ(unordered.action, RepairPlan::Action::kNone);
  EXPECT_EQ(unordered.dropped_pairs, 0);
  EXPECT_EQ(KeptPairs(drive.pairs, unordered).size(), drive.pairs.size());
  EXPECT_FALSE(unordered.detail.empty());

  WindowSchedule all_full = drive.schedule;
  all_full.full_gap_frames = all_full.window;
  EXPECT_EQ(PlanRepair(drive.pairs, {}, drive.places, all_full, true).action,
            RepairPlan::Action::kNone);
}

// Seconds and metres scale with the reach; a pair at it is beyond the
// narrowed window, and the full gaps are fitted to it.
TEST(ModelRepairTest, NarrowedWindowExcludesThePairAtItsReach) {
  WindowSchedule schedule;  // 10 s and 14 m, full gaps 3 s and 4.2 m.
  const WindowSchedule narrowed = NarrowWindow(schedule, 0.25);
  EXPECT_NEAR(narrowed.window_s, 2.5, 1e-6);
  EXPECT_NEAR(narrowed.window_m, 3.5, 1e-6);
  EXPECT_LE(narrowed.full_gap_s, narrowed.window_s);
  EXPECT_LE(narrowed.full_gap_m, narrowed.window_m);
  EXPECT_NO_THROW(narrowed.Check());
  SurveyPlace a, b;
  b.frame = 75;
  b.t_s = 2.5;  // A quarter of the 10 s window.
  b.travelled_m = 1.0;
  EXPECT_NEAR(WindowReach(schedule, a, b), 0.25, 1e-12);
  EXPECT_NE(MatchBudget(schedule, a, b), 0);
  EXPECT_EQ(MatchBudget(narrowed, a, b), 0);
  b.t_s = 2.4;
  EXPECT_NE(MatchBudget(narrowed, a, b), 0);
  // A pair beyond the window (kept by the neighbour floor) narrows the
  // floor alone: the limits stay, and only the full neighbours are kept.
  const WindowSchedule floor_only = NarrowWindow(schedule, 1.5);
  EXPECT_NEAR(floor_only.window_m, schedule.window_m, 1e-6);
  EXPECT_NEAR(floor_only.window_s, schedule.window_s, 1e-6);
  EXPECT_EQ(floor_only.min_neighbours, schedule.min_full_neighbours);
  SurveyPlace near, far;
  near.rank = 0;
  near.travelled_m = 0.0;
  far.rank = schedule.min_neighbours;
  far.t_s = 0.5;
  far.travelled_m = 30.0;  // Beyond the 14 m window.
  EXPECT_GT(MatchBudget(schedule, near, far), 0);
  EXPECT_EQ(MatchBudget(floor_only, near, far), 0);
  // A frames limit stays at least one frame.
  WindowSchedule frames;
  frames.window = 10;
  frames.full_gap_frames = 5;
  EXPECT_EQ(NarrowWindow(frames, 0.01).window, 1);
}

}  // namespace
}  // namespace vl
