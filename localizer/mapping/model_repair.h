#pragma once

#include <string>
#include <vector>

#include "localizer/matching/matching.h"

namespace vl {

// How a model that fails its checks is repaired before it is refused. Wrong
// matches between distant frames (a street's repeated facades, a drive
// matched over 300 frames) bend a model while most of its pairs still agree
// with it; the pairs that disagree point at them. A repair drops matches and
// maps the survey again with the kept mapper run's initial-pair setting:
//   every disagreeing pair lies beyond the full-match gap: the window is
//       narrowed to just short of the nearest of them, dropping every pair
//       that far or farther (the distant pairs too weak to be judged
//       included);
//   else: the disagreeing pairs are dropped;
//   none disagrees (the alignment or the scale fails): every pair beyond
//       the full-match gap is dropped, the window narrowed to it.
// A repaired model that passes its checks replaces the model; one that
// fails is discarded.
struct RepairOptions {
  // Repairs tried at most, each from the last repaired model (count, >= 0;
  // 0: a failing model is refused without a repair). Each is a mapper run.
  int max_rounds = 1;

  void Check() const;
};

struct RepairPlan {
  enum class Action { kNone, kDropPairs, kNarrowWindow };
  Action action = Action::kNone;
  // One line: why nothing can be dropped, or what is.
  std::string detail;
  // Per pair of the planned list: whether it stays in the database.
  std::vector<bool> keep;
  int disagreeing_pairs = 0;
  int dropped_pairs = 0;
  // kNarrowWindow: the narrowed window (its full gaps fitted to it); the
  // kept pairs keep the matches their original budget gave them.
  WindowSchedule window;

  // "none", "drop_pairs" or "narrow_window", as BUILD.json names it.
  std::string ActionName() const;
};

// The window narrowed to `reach` of itself (WindowReach): every used limit
// scaled by it (by 1 at most), just short, so that a pair at that reach is
// beyond it; a frames limit stays at least one frame. Full gaps are fitted
// to it, and the neighbour floor keeps only its full neighbours.
WindowSchedule NarrowWindow(const WindowSchedule& schedule, double reach);

// The repair for a model whose pairs `disagreeing` (indices into `pairs`,
// as TwoViewConsistency::disagreeing) disagree with it. `pairs` index
// `places`; `schedule` is the window they were matched in; `ordered` is
// false for an unordered image set, which has no window to narrow. Pure.
RepairPlan PlanRepair(const std::vector<PairResult>& pairs,
                      const std::vector<int>& disagreeing,
                      const std::vector<SurveyPlace>& places,
                      const WindowSchedule& schedule, bool ordered);

// The pairs the plan keeps, in order.
std::vector<PairResult> KeptPairs(const std::vector<PairResult>& pairs,
                                  const RepairPlan& plan);

}  // namespace vl
