#include "localizer/mapping/model_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "localizer/base/error.h"

namespace vl {

void RepairOptions::Check() const {
  CheckOption(max_rounds >= 0, "repair max_rounds must be >= 0");
}

std::string RepairPlan::ActionName() const {
  switch (action) {
    case Action::kDropPairs:
      return "drop_pairs";
    case Action::kNarrowWindow:
      return "narrow_window";
    case Action::kNone:
      break;
  }
  return "none";
}

WindowSchedule NarrowWindow(const WindowSchedule& schedule, double reach) {
  // Just short of `reach`, so that a gap at it lies beyond the window; a
  // pair beyond the window (kept by the neighbour floor) narrows the floor
  // alone.
  const double factor = std::min(reach, 1.0) * (1.0 - 1e-9);
  WindowSchedule narrowed = schedule;
  narrowed.min_neighbours = narrowed.min_full_neighbours;
  if (narrowed.window > 0) {
    narrowed.window =
        std::max(1, static_cast<int>(std::floor(narrowed.window * factor)));
  }
  narrowed.window_s *= factor;
  narrowed.window_m *= factor;
  narrowed.FitToWindow();
  return narrowed;
}

namespace {

// Whether every disagreeing pair lies beyond the full-match gap, and the
// reach of the nearest.
struct DistantPairs {
  bool all_distant = true;
  double nearest_reach = std::numeric_limits<double>::infinity();
};

DistantPairs MeasureDistance(const std::vector<PairResult>& pairs,
                             const std::vector<int>& disagreeing,
                             const std::vector<SurveyPlace>& places,
                             const WindowSchedule& schedule) {
  DistantPairs distant;
  for (const int i : disagreeing) {
    const SurveyPlace& a = places.at(pairs.at(i).image1);
    const SurveyPlace& b = places.at(pairs.at(i).image2);
    if (MatchBudget(schedule, a, b) < 0) distant.all_distant = false;
    distant.nearest_reach =
        std::min(distant.nearest_reach, WindowReach(schedule, a, b));
  }
  return distant;
}

// "the window narrowed to 143 video frames, 14.3 s, 20 m (reach 0.48)".
std::string WindowText(const WindowSchedule& w, double reach) {
  std::string text = "the window narrowed to";
  char item[64];
  const char* separator = " ";
  if (w.window > 0) {
    std::snprintf(item, sizeof(item), "%s%d video frames", separator, w.window);
    text += item;
    separator = ", ";
  }
  if (w.window_s > 0.0) {
    std::snprintf(item, sizeof(item), "%s%.3g s", separator, w.window_s);
    text += item;
    separator = ", ";
  }
  if (w.window_m > 0.0) {
    std::snprintf(item, sizeof(item), "%s%.3g m", separator, w.window_m);
    text += item;
  }
  std::snprintf(item, sizeof(item), " (%.2f of it)", reach);
  return text + item;
}

// No pair disagrees, yet the model fails (its alignment, its scale): the
// distant pairs, whose matches are the least accurate, are dropped; without
// any (or without a window) there is nothing to drop.
RepairPlan PlanWithoutDisagreement(const std::vector<PairResult>& pairs,
                                   const std::vector<SurveyPlace>& places,
                                   const WindowSchedule& schedule,
                                   bool ordered) {
  RepairPlan plan;
  plan.keep.assign(pairs.size(), true);
  double nearest_distant = std::numeric_limits<double>::infinity();
  for (const PairResult& pair : pairs) {
    const SurveyPlace& a = places.at(pair.image1);
    const SurveyPlace& b = places.at(pair.image2);
    if (MatchBudget(schedule, a, b) > 0) {
      nearest_distant = std::min(nearest_distant, WindowReach(schedule, a, b));
    }
  }
  if (!ordered || !std::isfinite(nearest_distant)) {
    plan.detail =
        "no pair disagrees with the model and none lies beyond the "
        "full-match gap: nothing to drop";
    return plan;
  }
  plan.action = RepairPlan::Action::kNarrowWindow;
  plan.window = NarrowWindow(schedule, nearest_distant);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    plan.keep[i] = MatchBudget(plan.window, places.at(pairs[i].image1),
                               places.at(pairs[i].image2)) != 0;
  }
  plan.dropped_pairs =
      static_cast<int>(std::count(plan.keep.begin(), plan.keep.end(), false));
  plan.detail =
      "no pair disagrees with the model: the pairs beyond the "
      "full-match gap dropped, " +
      WindowText(plan.window, nearest_distant) + ", " +
      std::to_string(plan.dropped_pairs) + " of " +
      std::to_string(pairs.size()) + " pairs dropped";
  return plan;
}

}  // namespace

RepairPlan PlanRepair(const std::vector<PairResult>& pairs,
                      const std::vector<int>& disagreeing,
                      const std::vector<SurveyPlace>& places,
                      const WindowSchedule& schedule, bool ordered) {
  RepairPlan plan;
  plan.keep.assign(pairs.size(), true);
  plan.disagreeing_pairs = static_cast<int>(disagreeing.size());
  if (disagreeing.empty())
    return PlanWithoutDisagreement(pairs, places, schedule, ordered);
  const DistantPairs distant =
      MeasureDistance(pairs, disagreeing, places, schedule);
  if (ordered && distant.all_distant && distant.nearest_reach > 0.0) {
    plan.action = RepairPlan::Action::kNarrowWindow;
    plan.window = NarrowWindow(schedule, distant.nearest_reach);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      plan.keep[i] = MatchBudget(plan.window, places.at(pairs[i].image1),
                                 places.at(pairs[i].image2)) != 0;
    }
  } else {
    plan.action = RepairPlan::Action::kDropPairs;
    for (const int i : disagreeing) plan.keep.at(i) = false;
  }
  plan.dropped_pairs =
      static_cast<int>(std::count(plan.keep.begin(), plan.keep.end(), false));
  int nearest = std::numeric_limits<int>::max(), farthest = 0;
  for (const int i : disagreeing) {
    const int gap = std::abs(places.at(pairs.at(i).image2).frame -
                             places.at(pairs.at(i).image1).frame);
    nearest = std::min(nearest, gap);
    farthest = std::max(farthest, gap);
  }
  const std::string apart = " (" + std::to_string(nearest) + "-" +
                            std::to_string(farthest) + " video frames apart)";
  const std::string dropped = std::to_string(plan.dropped_pairs) + " of " +
                              std::to_string(pairs.size()) + " pairs dropped";
  plan.detail =
      plan.action == RepairPlan::Action::kNarrowWindow
          ? "every disagreeing pair" + apart +
                " lies beyond the full-match gap: " +
                WindowText(plan.window, distant.nearest_reach) + ", " + dropped
          : "the " + std::to_string(plan.disagreeing_pairs) +
                " disagreeing pairs" + apart + " dropped (" + dropped + ")";
  return plan;
}

std::vector<PairResult> KeptPairs(const std::vector<PairResult>& pairs,
                                  const RepairPlan& plan) {
  std::vector<PairResult> kept;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (plan.keep.at(i)) kept.push_back(pairs[i]);
  }
  return kept;
}

}  // namespace vl
