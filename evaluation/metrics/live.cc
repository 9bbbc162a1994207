#include "evaluation/metrics/live.h"

#include <algorithm>
#include <cmath>

#include "localizer/base/error.h"

namespace vl {

void LiveOptions::Check() const {
  CheckOption(std::isfinite(max_age_s) && max_age_s > 0.0,
              "live max_age_s must be > 0");
}

LiveMetrics ComputeLiveMetrics(const Trajectory& ground_truth,
                               std::vector<PublishedPose> published,
                               const LiveOptions& options) {
  options.Check();
  std::sort(published.begin(), published.end(),
            [](const PublishedPose& a, const PublishedPose& b) {
              return a.published_t < b.published_t;
            });
  Trajectory gt = ground_truth;
  std::sort(
      gt.begin(), gt.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  LiveMetrics live;
  live.gt_frames = static_cast<int>(gt.size());
  std::vector<double> errors, ages;
  int available = 0;
  std::size_t next = 0;  // First pose not yet published at the current t.
  for (const StampedPose& g : gt) {
    while (next < published.size() && published[next].published_t <= g.t) {
      ++next;
    }
    if (next == 0) continue;  // Nothing shown yet.
    const PublishedPose& shown = published[next - 1];
    const double age_s = g.t - shown.frame_t;
    errors.push_back((shown.position - g.world_from_cam.translation).norm());
    ages.push_back(1000.0 * age_s);
    if (age_s < options.max_age_s) ++available;
  }
  live.with_pose = static_cast<int>(errors.size());
  live.position_m = Summarize(errors);
  live.age_ms = Summarize(ages);
  live.availability =
      gt.empty() ? 0.0 : static_cast<double>(available) / gt.size();
  return live;
}

}  // namespace vl
