#include "groundtruth/synth/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Half-width of the window over which the heading is averaged, metres.
constexpr double kHeadingWindowM = 1.5;

}  // namespace

void MotionOptions::Check() const {
  CheckOption(std::isfinite(speed_mps) && speed_mps > 0.0,
              "motion: speed_mps must be positive");
  CheckOption(speed_variation >= 0.0 && speed_variation < 0.5,
              "motion: speed_variation must be in [0, 0.5)");
  CheckOption(std::isfinite(height_m) && height_m > 0.0,
              "motion: height_m must be positive");
  CheckOption(std::isfinite(lateral_offset_m),
              "motion: lateral_offset_m must be finite");
  CheckOption(bob_amplitude_m >= 0.0 && bob_amplitude_m < 0.5,
              "motion: bob_amplitude_m must be in [0, 0.5)");
  CheckOption(step_hz > 0.0, "motion: step_hz must be positive");
  CheckOption(sway_m >= 0.0 && yaw_sway_rad >= 0.0 && roll_sway_rad >= 0.0,
              "motion: sway amplitudes must be non-negative");
  CheckOption(std::abs(pitch_rad) < 1.0, "motion: |pitch_rad| must be < 1");
  CheckOption(start_margin_m >= 0.0,
              "motion: start_margin_m must be non-negative");
}

MotionOptions WalkMotion(uint64_t seed) {
  MotionOptions o;
  o.seed = seed;
  return o;
}

MotionOptions VehicleMotion(uint64_t seed) {
  MotionOptions o;
  o.speed_mps = 10.0;
  o.speed_variation = 0.02;
  o.height_m = 1.5;
  o.bob_amplitude_m = 0.002;
  o.step_hz = 1.2;  // Suspension bounce.
  o.sway_m = 0.0;
  o.yaw_sway_rad = 0.002;
  o.roll_sway_rad = 0.001;
  o.pitch_rad = -0.03;
  o.seed = seed;
  return o;
}

std::vector<double> RouteArcLengths(const std::vector<Eigen::Vector3d>& route) {
  std::vector<double> s(route.size(), 0.0);
  for (std::size_t i = 1; i < route.size(); ++i) {
    s[i] = s[i - 1] + (route[i] - route[i - 1]).norm();
  }
  return s;
}

Eigen::Vector3d RoutePoint(const std::vector<Eigen::Vector3d>& route,
                           const std::vector<double>& arc_length, double s) {
  if (s <= arc_length.front()) return route.front();
  if (s >= arc_length.back()) return route.back();
  const auto it = std::upper_bound(arc_length.begin(), arc_length.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - arc_length.begin());
  const double len = arc_length[i] - arc_length[i - 1];
  const double f = len > 0.0 ? (s - arc_length[i - 1]) / len : 0.0;
  return route[i - 1] + f * (route[i] - route[i - 1]);
}

double ProjectOntoRoute(const std::vector<Eigen::Vector3d>& route,
                        const std::vector<double>& arc_length,
                        const Eigen::Vector3d& p) {
  double best_s = 0.0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d a = route[i - 1].head<2>();
    const Eigen::Vector2d ab = route[i].head<2>() - a;
    const double len2 = ab.squaredNorm();
    const double f =
        len2 > 0.0 ? std::clamp((p.head<2>() - a).dot(ab) / len2, 0.0, 1.0)
                   : 0.0;
    const double d = (a + f * ab - p.head<2>()).norm();
    if (d < best_d) {
      best_d = d;
      best_s = arc_length[i - 1] + f * std::sqrt(len2);
    }
  }
  return best_s;
}

Eigen::Vector3d RouteHeading(const std::vector<Eigen::Vector3d>& route,
                             const std::vector<double>& arc_length, double s) {
  const double lo = std::max(arc_length.front(), s - kHeadingWindowM);
  const double hi = std::min(arc_length.back(), s + kHeadingWindowM);
  Eigen::Vector3d d =
      RoutePoint(route, arc_length, hi) - RoutePoint(route, arc_length, lo);
  d.z() = 0.0;
  if (d.norm() < 1e-9) return Eigen::Vector3d::UnitY();
  return d.normalized();
}

Eigen::Quaterniond LookAlong(const Eigen::Vector3d& forward, double yaw,
                             double pitch, double roll) {
  Eigen::Vector3d h(forward.x(), forward.y(), 0.0);
  h = h.norm() > 1e-12 ? h.normalized() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Yaw is positive to the left (counter-clockwise seen from above).
  h = Eigen::AngleAxisd(yaw, up) * h;
  const Eigen::Vector3d z = std::cos(pitch) * h + std::sin(pitch) * up;
  const Eigen::Vector3d x0 = z.cross(up).normalized();
  const Eigen::Vector3d y0 = z.cross(x0);
  Eigen::Matrix3d r;
  r.col(0) = x0;
  r.col(1) = y0;
  r.col(2) = z;
  return Eigen::Quaterniond(r *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ())
                                .toRotationMatrix())
      .normalized();
}

Motion MakeMotion(const std::vector<Eigen::Vector3d>& route,
                  const MotionOptions& options) {
  options.Check();
  CheckOption(route.size() >= 2, "motion: the route needs at least 2 points");
  Motion m;
  m.options = options;
  m.route = route;
  m.arc_length = RouteArcLengths(route);
  m.start_s = options.start_margin_m;
  m.end_s = m.arc_length.back() - options.start_margin_m;
  CheckOption(m.end_s - m.start_s > 1.0,
              "motion: the route (" + std::to_string(m.arc_length.back()) +
                  " m) is too short for the margins");
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  m.phase_pace = phase(rng);
  m.phase_step = phase(rng);
  m.phase_yaw = phase(rng);
  m.pace_hz = std::uniform_real_distribution<double>(0.05, 0.15)(rng);
  // s(t) is increasing, so bisection finds the end time.
  double lo = 0.0;
  double hi = 2.0 * (m.end_s - m.start_s) /
                  (options.speed_mps * (1.0 - options.speed_variation)) +
              1.0;
  m.duration_s = hi;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ArcLengthAt(m, mid) < m.end_s ? lo : hi) = mid;
  }
  m.duration_s = hi;
  return m;
}

double ArcLengthAt(const Motion& m, double t) {
  t = std::clamp(t, 0.0, m.duration_s);
  const double v = m.options.speed_mps;
  const double w = kTwoPi * m.pace_hz;
  // ds/dt = v (1 + variation cos(w t + phase)) > 0.
  const double a = m.options.speed_variation * v / w;
  return m.start_s + v * t +
         a * (std::sin(w * t + m.phase_pace) - std::sin(m.phase_pace));
}

double TimeAtArcLength(const Motion& m, double s) {
  double lo = 0.0;
  double hi = m.duration_s;
  if (s <= ArcLengthAt(m, lo)) return lo;
  if (s >= ArcLengthAt(m, hi)) return hi;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ArcLengthAt(m, mid) < s ? lo : hi) = mid;
  }
  return hi;
}

Rigid3d PoseAt(const Motion& m, double t) {
  const MotionOptions& o = m.options;
  const double s = ArcLengthAt(m, t);
  const Eigen::Vector3d heading = RouteHeading(m.route, m.arc_length, s);
  const Eigen::Vector3d right = heading.cross(Eigen::Vector3d::UnitZ());
  const double step = kTwoPi * o.step_hz * t + m.phase_step;
  // Bob at the step rate; sway, yaw and roll at the stride rate (half).
  const double stride = 0.5 * step;
  Eigen::Vector3d c = RoutePoint(m.route, m.arc_length, s);
  c += (o.lateral_offset_m + o.sway_m * std::sin(stride)) * right;
  c.z() += o.height_m + o.bob_amplitude_m * std::cos(step);
  const double yaw = o.yaw_sway_rad * std::sin(stride + m.phase_yaw);
  const double pitch = o.pitch_rad + 0.25 * o.yaw_sway_rad * std::cos(step);
  const double roll = o.roll_sway_rad * std::sin(stride);
  return Rigid3d(LookAlong(heading, yaw, pitch, roll), c);
}

Trajectory SampleMotion(const Motion& motion, double fps) {
  CheckOption(fps > 0.0, "motion: fps must be positive");
  Trajectory out;
  const long n = static_cast<long>(std::floor(motion.duration_s * fps)) + 1;
  out.reserve(n);
  for (long i = 0; i < n; ++i) {
    StampedPose p;
    p.t = static_cast<double>(i) / fps;
    p.world_from_cam = PoseAt(motion, p.t);
    out.push_back(p);
  }
  return out;
}

}  // namespace vl::synth
