#include "groundtruth/synth/gps.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

Eigen::Vector3d CentreAt(const Trajectory& traj, double t) {
  const auto it =
      std::lower_bound(traj.begin(), traj.end(), t,
                       [](const StampedPose& p, double v) { return p.t < v; });
  if (it == traj.begin()) return traj.front().world_from_cam.translation;
  if (it == traj.end()) return traj.back().world_from_cam.translation;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return (1.0 - f) * a.world_from_cam.translation +
         f * b.world_from_cam.translation;
}

}  // namespace

void GpsOptions::Check() const {
  CheckOption(rate_hz > 0.0, "gps: rate_hz must be positive");
  CheckOption(horizontal_rms_m >= 0.0 && vertical_sigma_m >= 0.0,
              "gps: error magnitudes must be non-negative");
  CheckOption(correlation_time_s > 0.0,
              "gps: correlation_time_s must be positive");
}

std::vector<GpsFix> SimulateGps(const Trajectory& truth,
                                const GpsOptions& options) {
  options.Check();
  std::vector<GpsFix> fixes;
  if (truth.empty()) return fixes;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double dt = 1.0 / options.rate_hz;
  const double a = std::exp(-dt / options.correlation_time_s);
  const double b = std::sqrt(1.0 - a * a);
  // Per-axis sigma such that the horizontal RMS is horizontal_rms_m.
  const Eigen::Vector3d sigma(options.horizontal_rms_m / std::sqrt(2.0),
                              options.horizontal_rms_m / std::sqrt(2.0),
                              options.vertical_sigma_m);
  Eigen::Vector3d e(normal(rng), normal(rng), normal(rng));
  const double t0 = truth.front().t;
  const double t1 = truth.back().t;
  for (long k = 0;; ++k) {
    const double t = t0 + k * dt;
    if (t > t1 + 1e-9) break;
    if (k > 0) {
      for (int i = 0; i < 3; ++i) e[i] = a * e[i] + b * normal(rng);
    }
    GpsFix fix;
    fix.t = t;
    fix.truth = CentreAt(truth, t);
    fix.position = fix.truth + e.cwiseProduct(sigma);
    fixes.push_back(fix);
  }
  return fixes;
}

}  // namespace vl::synth
