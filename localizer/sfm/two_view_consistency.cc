#include "localizer/sfm/two_view_consistency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "localizer/base/error.h"
#include "localizer/base/stats.h"

namespace vl {

void TwoViewConsistencyOptions::Check() const {
  CheckOption(max_rotation_deg > 0.0 && max_rotation_deg < 180.0,
              "consistency.max_rotation_deg must be in (0, 180) degrees");
  CheckOption(max_direction_deg > 0.0 && max_direction_deg < 180.0,
              "consistency.max_direction_deg must be in (0, 180) degrees");
  CheckOption(
      max_disagreeing_fraction >= 0.0 && max_disagreeing_fraction <= 1.0,
      "consistency.max_disagreeing_fraction must be in [0, 1]");
  CheckOption(min_inliers >= 0, "consistency.min_inliers must be >= 0");
}

std::string TwoViewConsistency::Summary() const {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer),
                "%d/%d pairs disagree (rotation p90 %.1f deg, direction p90 "
                "%.1f deg)",
                disagreeing_pairs, pairs, rotation_p90_deg, direction_p90_deg);
  return buffer;
}

TwoViewConsistency MeasureTwoViewConsistency(
    const Reconstruction& reconstruction, const std::vector<int>& frame_indices,
    const std::vector<PairResult>& pairs,
    const TwoViewConsistencyOptions& options) {
  options.Check();
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto has_inliers = [](const PairResult& pair, int min_inliers) {
    return pair.geometry.verified &&
           static_cast<int>(pair.geometry.inliers.size()) >= min_inliers;
  };
  // With no pair that large (sparse texture, small tests), all are compared.
  const int min_inliers =
      std::any_of(pairs.begin(), pairs.end(),
                  [&](const PairResult& pair) {
                    return has_inliers(pair, options.min_inliers);
                  })
          ? options.min_inliers
          : 0;
  std::vector<double> rotations, directions;
  TwoViewConsistency result;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PairResult& pair = pairs[i];
    if (!has_inliers(pair, min_inliers)) continue;
    const auto image1 =
        reconstruction.images.find(frame_indices.at(pair.image1));
    const auto image2 =
        reconstruction.images.find(frame_indices.at(pair.image2));
    if (image1 == reconstruction.images.end() ||
        image2 == reconstruction.images.end()) {
      continue;
    }
    const Rigid3d model_cam2_from_cam1 =
        image2->second.cam_from_world * image1->second.cam_from_world.Inverse();
    const Rigid3d& two_view = pair.geometry.cam2_from_cam1;
    const double rotation =
        RotationAngle(model_cam2_from_cam1.rotation, two_view.rotation) * kDeg;
    // Unit baselines; a pair without one (no motion) has no direction to
    // compare and counts as agreeing on it.
    double direction = 0.0;
    const double n1 = model_cam2_from_cam1.translation.norm();
    const double n2 = two_view.translation.norm();
    if (n1 > 0.0 && n2 > 0.0) {
      const double c =
          model_cam2_from_cam1.translation.dot(two_view.translation) /
          (n1 * n2);
      direction = std::acos(std::clamp(c, -1.0, 1.0)) * kDeg;
    }
    rotations.push_back(rotation);
    directions.push_back(direction);
    if (rotation > options.max_rotation_deg ||
        direction > options.max_direction_deg) {
      ++result.disagreeing_pairs;
      result.disagreeing.push_back(static_cast<int>(i));
    }
  }
  result.pairs = static_cast<int>(rotations.size());
  result.rotation_median_deg = Percentile(rotations, 0.5);
  result.rotation_p90_deg = Percentile(rotations, 0.9);
  result.direction_median_deg = Percentile(directions, 0.5);
  result.direction_p90_deg = Percentile(directions, 0.9);
  result.consistent = result.pairs > 0 && result.DisagreeingFraction() <=
                                              options.max_disagreeing_fraction;
  return result;
}

}  // namespace vl
