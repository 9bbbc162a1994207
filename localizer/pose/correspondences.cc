#include "localizer/pose/correspondences.h"

#include <algorithm>
#include <numeric>

#include "localizer/base/error.h"

namespace vl {

void SelectionOptions::Check() const {
  CheckOption(gate_px > 0.0, "selection gate_px must be positive");
  CheckOption(top_k >= 4, "selection top_k must be at least 4");
}

std::optional<Eigen::Vector2d> ProjectPoint(const Camera& camera,
                                            const Rigid3d& cam_from_world,
                                            const Eigen::Vector3d& xyz) {
  const Eigen::Vector3d p = cam_from_world * xyz;
  if (!(p.z() > 1e-9)) return std::nullopt;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  double xd = x, yd = y;
  DistortNormalized(camera, x, y, &xd, &yd);
  return Eigen::Vector2d(camera.fx * xd + camera.cx,
                         camera.fy * yd + camera.cy);
}

std::vector<int> SelectCorrespondences(
    const std::vector<Correspondence>& correspondences, const Camera& camera,
    const std::optional<Rigid3d>& predicted_cam_from_world,
    const SelectionOptions& options) {
  options.Check();
  std::vector<int> kept;
  kept.reserve(correspondences.size());
  const double gate2 = options.gate_px * options.gate_px;
  for (int i = 0; i < static_cast<int>(correspondences.size()); ++i) {
    const Correspondence& c = correspondences[i];
    if (predicted_cam_from_world) {
      const auto uv = ProjectPoint(camera, *predicted_cam_from_world, c.xyz);
      if (!uv || (*uv - c.xy).squaredNorm() > gate2) continue;
    }
    kept.push_back(i);
  }
  std::stable_sort(kept.begin(), kept.end(), [&](int a, int b) {
    return correspondences[a].descriptor_distance <
           correspondences[b].descriptor_distance;
  });
  if (static_cast<int>(kept.size()) > options.top_k) kept.resize(options.top_k);
  return kept;
}

}  // namespace vl
