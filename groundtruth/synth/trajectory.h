#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "localizer/geometry/rigid3.h"
#include "localizer/geometry/tum.h"

namespace vl::synth {

// How a camera moves along a route: a hand-held walk (head bob, sway) or a
// vehicle (smooth). All randomness (phases, pace variation) comes from `seed`.
struct MotionOptions {
  double speed_mps = 1.4;         // Mean speed along the route, m/s.
  double speed_variation = 0.05;  // Slow pace variation, fraction of speed.
  double height_m = 1.6;          // Camera height above the route, metres.
  double lateral_offset_m = 0.0;  // Offset to the right of the route, metres.
  double bob_amplitude_m = 0.02;  // Vertical head bob, peak-to-peak/2, metres.
  double step_hz = 1.8;           // Step frequency, Hz (bob at this rate).
  double sway_m = 0.01;           // Lateral sway amplitude, metres (half the
                                  // step rate: left/right foot).
  double yaw_sway_rad = 0.02;     // Yaw sway amplitude, radians.
  double pitch_rad = -0.06;       // Camera pitch, radians (negative: down).
  double roll_sway_rad = 0.005;   // Roll sway amplitude, radians.
  double start_margin_m = 1.0;    // Route length skipped at each end, metres.
  uint64_t seed = 1;              // Phases and pace variation.
  void Check() const;             // Throws ConfigError.
};

// A hand-held survey walk at about 1.4 m/s with head bob and sway.
MotionOptions WalkMotion(uint64_t seed);
// A vehicle at about 10 m/s, 1.5 m high, without bob or sway.
MotionOptions VehicleMotion(uint64_t seed);

// A motion bound to a route: precomputed arc lengths and random phases, so
// that PoseAt is a pure, cheap function of time.
struct Motion {
  MotionOptions options;
  std::vector<Eigen::Vector3d> route;  // World metres.
  std::vector<double> arc_length;      // Metres from the start, per vertex.
  double start_s = 0.0;                // Arc length at t = 0, metres.
  double end_s = 0.0;                  // Arc length at the end, metres.
  double duration_s = 0.0;             // Time to walk from start_s to end_s.
  double phase_pace = 0.0;             // Radians.
  double phase_step = 0.0;             // Radians.
  double phase_yaw = 0.0;              // Radians.
  double pace_hz = 0.0;                // Frequency of the pace variation, Hz.
};

// Throws ConfigError for a route shorter than the margins or bad options.
Motion MakeMotion(const std::vector<Eigen::Vector3d>& route,
                  const MotionOptions& options);

// Arc length reached at time t (seconds; clamped to [0, duration]).
double ArcLengthAt(const Motion& motion, double t);
// First time at which the arc length reaches `s` (clamped to the motion).
double TimeAtArcLength(const Motion& motion, double s);
// Point of the route polyline at arc length s (clamped to its ends).
Eigen::Vector3d RoutePoint(const std::vector<Eigen::Vector3d>& route,
                           const std::vector<double>& arc_length, double s);
// Arc lengths of the route's vertices.
std::vector<double> RouteArcLengths(const std::vector<Eigen::Vector3d>& route);
// Arc length of the route point nearest to p (in the horizontal plane).
double ProjectOntoRoute(const std::vector<Eigen::Vector3d>& route,
                        const std::vector<double>& arc_length,
                        const Eigen::Vector3d& p);
// Unit horizontal direction of travel at arc length s, smoothed over a few
// metres so that corners of the polyline turn the camera gradually.
Eigen::Vector3d RouteHeading(const std::vector<Eigen::Vector3d>& route,
                             const std::vector<double>& arc_length, double s);

// world_from_cam at time t (OpenCV camera axes in the ENU world).
Rigid3d PoseAt(const Motion& motion, double t);

// A camera looking along `forward` (need not be unit) with world z up,
// rotated by yaw (about world up), pitch (positive: up) and roll (about the
// optical axis). Columns of the rotation are the camera's x, y, z in world.
Eigen::Quaterniond LookAlong(const Eigen::Vector3d& forward, double yaw,
                             double pitch, double roll);

// Poses at t = i / fps for every frame of the motion (t <= duration).
Trajectory SampleMotion(const Motion& motion, double fps);

}  // namespace vl::synth
