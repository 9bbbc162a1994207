#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "localizer/geometry/rigid3.h"

namespace vl {

// Euler convention of the filter, stated once:
//
//   world_from_cam.rotation = Rz(yaw) * Ry(pitch) * Rx(roll) * body_from_cam
//
// where body_from_cam is the fixed axis swap from OpenCV camera axes (x right,
// y down, z forward) to a vehicle body (x forward, y left, z up). A level
// camera looking along world +x has roll = pitch = yaw = 0; a forward-looking
// camera keeps pitch near 0, far from the gimbal-lock at +-90 degrees. Angles
// are radians; yaw and roll lie in (-pi, pi], pitch in [-pi/2, pi/2].
//
// The filter applies this convention in the world frame when, at
// (re)initialisation, the camera's world pitch is within max_world_pitch_rad
// (Earth-aligned worlds, z up). Otherwise (e.g. an unaligned SfM model whose z
// is the first camera's forward axis, where pitch would sit at -90 degrees)
// it uses a fixed frame in which the initialising camera is level; poses in
// and out are always world_from_cam.
Eigen::Vector3d RollPitchYawFromWorldFromCam(
    const Eigen::Quaterniond& world_from_cam);
Eigen::Quaterniond WorldFromCamFromRollPitchYaw(
    const Eigen::Vector3d& roll_pitch_yaw);
// Wraps an angle into (-pi, pi].
double WrapAngle(double radians);

// How a measurement is tested against the prediction before it is fused.
enum class FilterGate {
  // One test on the whole 6-D innovation: its Mahalanobis distance (the
  // innovation covariance's full inverse) must be within gate_sigma.
  kJoint,
  // The reference design's test: each of the six components (x, y, z, roll,
  // pitch, yaw) must lie within gate_sigma standard deviations of its own
  // innovation variance (the covariance's diagonal); any one outside rejects.
  kPerComponent,
};
std::string ToString(FilterGate gate);
// "joint" or "per-component"; throws ConfigError listing them otherwise.
FilterGate ParseFilterGate(const std::string& text);

struct FilterOptions {
  // White-jerk process noise (constant-acceleration model), as the spectral
  // density of the third derivative.
  double position_jerk_psd = 4.0;  // (m/s^3)^2 per Hz.
  double angle_jerk_psd = 1.0;     // (rad/s^3)^2 per Hz.
  double position_sd_m = 0.05;  // Measurement noise of a PnP position, metres.
  double angle_sd_rad = 0.01;   // Measurement noise of a PnP angle, radians.
  // Uncertainty of the derivatives when the filter (re)starts from one pose.
  double initial_velocity_sd = 5.0;       // m/s.
  double initial_acceleration_sd = 5.0;   // m/s^2.
  double initial_angular_rate_sd = 1.0;   // rad/s.
  double initial_angular_accel_sd = 2.0;  // rad/s^2.
  FilterGate gate = FilterGate::kJoint;   // Which test gate_sigma bounds.
  double gate_sigma = 4.0;                // Gate on a measurement (std devs).
  int max_consecutive_rejections =
      5;                     // This many rejections in a row re-initialise.
  double max_coast_s = 2.0;  // Seconds without an accepted measurement before
                             // the filter forgets its state (a tracking loss).
  double max_world_pitch_rad = 1.05;  // Above this |pitch| the angles use a
                                      // camera-aligned frame (radians).

  void Check() const;
};

enum class FilterOutcome {
  kInitialised,    // First measurement (or first after Reset / a long coast).
  kAccepted,       // Within the gate; state updated.
  kRejected,       // Outside the gate; state unchanged.
  kReinitialised,  // Outside the gate, but the run of rejections reached
                   // max_consecutive_rejections: restarted from it.
};
std::string ToString(FilterOutcome outcome);

struct FilterUpdate {
  FilterOutcome outcome = FilterOutcome::kInitialised;
  // Std devs of the innovation (0 when initialised): joint Mahalanobis
  // distance, and the largest single component's |innovation| / its sd.
  double mahalanobis = 0.0;
  double max_component_sd = 0.0;
};

// Linear Kalman filter over position and roll/pitch/yaw with their first and
// second derivatives (18 states, constant acceleration), fed with PnP poses.
class PoseFilter {
 public:
  static constexpr int kStates = 18;
  using State = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  explicit PoseFilter(const FilterOptions& options = {});

  bool initialized() const { return initialized_; }
  // Advances the state by dt seconds (>= 0). Coasting longer than
  // max_coast_s without an accepted measurement resets the filter.
  void Predict(double dt);
  // The pose dt seconds ahead without changing the state: the prediction that
  // gates correspondences. nullopt while uninitialised.
  std::optional<Rigid3d> PredictedPose(double dt) const;
  // The current estimate (world_from_cam); nullopt while uninitialised.
  std::optional<Rigid3d> Pose() const;
  // Fuses a measured world_from_cam at the current (predicted) time.
  FilterUpdate Update(const Rigid3d& world_from_cam);
  // Forgets the state (tracking loss); the next Update initialises.
  void Reset();

  // [position, velocity, acceleration, rpy, rpy rates, rpy accelerations].
  // The angles are in the frame of frame_from_world() (see the convention
  // above).
  const State& state() const { return x_; }
  const Eigen::Quaterniond& frame_from_world() const {
    return frame_from_world_;
  }
  const Covariance& covariance() const { return p_; }
  int consecutive_rejections() const { return rejections_; }

 private:
  void Initialise(const Rigid3d& world_from_cam);
  Eigen::Matrix<double, 6, 1> Measure(const Rigid3d& world_from_cam) const;
  Rigid3d PoseFromState(const State& x) const;
  void Transition(double dt, State* x, Covariance* p) const;

  FilterOptions options_;
  bool initialized_ = false;
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
  int rejections_ = 0;
  double coast_s_ = 0.0;
  Eigen::Quaterniond frame_from_world_ = Eigen::Quaterniond::Identity();
};

}  // namespace vl
