#pragma once

#include <string>
#include <vector>

#include "localizer/matching/matching.h"
#include "localizer/sfm/reconstruction.h"

namespace vl {

// A check of a reconstruction that needs no ground truth: each verified frame
// pair's relative pose in the model against the pair's own two-view pose (the
// essential matrix's). Incremental SfM on forward motion can start from a poor
// initial pair and register every frame into a bent model. Its pairs then
// disagree by tens of degrees on a third of the pairs, while in a sound model
// fewer than 4% of pairs disagree by over 5 degrees (the default street and
// cafe; localizer/tools/builder/README.md).
struct TwoViewConsistencyOptions {
  // A pair disagrees when its model rotation differs from its two-view
  // rotation by more than this, degrees.
  double max_rotation_deg = 5.0;
  // ... or its model baseline direction from the two-view one, degrees.
  double max_direction_deg = 20.0;
  // The model is consistent when at most this fraction of the compared pairs
  // disagree, in [0, 1].
  double max_disagreeing_fraction = 0.1;
  // Only pairs with at least this many verified inliers are compared: the
  // two-view pose of a distant pair holding its 20-100 budgeted matches is
  // too noisy to judge the model by (count, >= 0). When no pair has that
  // many, every verified pair is compared.
  int min_inliers = 100;

  void Check() const;
};

struct TwoViewConsistency {
  int pairs = 0;  // Compared pairs (see min_inliers), both frames registered.
  int disagreeing_pairs = 0;          // Of those, beyond either angle limit.
  double rotation_median_deg = 0.0;   // Model vs two-view rotation, degrees.
  double rotation_p90_deg = 0.0;      // Degrees.
  double direction_median_deg = 0.0;  // Baseline direction, degrees.
  double direction_p90_deg = 0.0;     // Degrees.
  // At most max_disagreeing_fraction of the pairs disagree (and at least one
  // pair was compared).
  bool consistent = false;
  // The disagreeing pairs, as indices into the measured pairs, ascending.
  std::vector<int> disagreeing;

  double DisagreeingFraction() const {
    return pairs > 0 ? static_cast<double>(disagreeing_pairs) / pairs : 0.0;
  }
  // "312/3165 pairs disagree (rotation p90 25.4 deg, direction p90 84.6 deg)".
  std::string Summary() const;
};

// `pairs` index `frame_indices` (PairResult::image1/2 are positions in it);
// unverified pairs and pairs with a frame the model lacks are skipped. Pure.
TwoViewConsistency MeasureTwoViewConsistency(
    const Reconstruction& reconstruction, const std::vector<int>& frame_indices,
    const std::vector<PairResult>& pairs,
    const TwoViewConsistencyOptions& options);

}  // namespace vl
