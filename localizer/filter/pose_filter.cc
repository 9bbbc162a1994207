#include "localizer/filter/pose_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "localizer/base/error.h"

namespace vl {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kPos = 0;     // Position block.
constexpr int kAngles = 9;  // Roll/pitch/yaw block.

// Columns: the camera's x (right), y (down), z (forward) axes in the body frame
// (x forward, y left, z up).
Eigen::Matrix3d BodyFromCam() {
  Eigen::Matrix3d m;
  m << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return m;
}

}  // namespace

double WrapAngle(double radians) {
  double a = std::remainder(radians, 2.0 * kPi);  // In [-pi, pi].
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Eigen::Vector3d RollPitchYawFromWorldFromCam(
    const Eigen::Quaterniond& world_from_cam) {
  const Eigen::Matrix3d r = world_from_cam.normalized().toRotationMatrix() *
                            BodyFromCam().transpose();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(WrapAngle(roll), pitch, WrapAngle(yaw));
}

Eigen::Quaterniond WorldFromCamFromRollPitchYaw(const Eigen::Vector3d& rpy) {
  const Eigen::Matrix3d body =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return Eigen::Quaterniond(body * BodyFromCam()).normalized();
}

void FilterOptions::Check() const {
  CheckOption(position_jerk_psd > 0.0,
              "filter position_jerk_psd must be positive");
  CheckOption(angle_jerk_psd > 0.0, "filter angle_jerk_psd must be positive");
  CheckOption(position_sd_m > 0.0, "filter position_sd_m must be positive");
  CheckOption(angle_sd_rad > 0.0, "filter angle_sd_rad must be positive");
  CheckOption(initial_velocity_sd > 0.0 && initial_acceleration_sd > 0.0 &&
                  initial_angular_rate_sd > 0.0 &&
                  initial_angular_accel_sd > 0.0,
              "filter initial_*_sd must be positive");
  CheckOption(gate_sigma > 0.0, "filter gate_sigma must be positive");
  CheckOption(max_consecutive_rejections >= 1,
              "filter max_consecutive_rejections must be >= 1");
  CheckOption(max_coast_s > 0.0, "filter max_coast_s must be positive");
  CheckOption(max_world_pitch_rad > 0.0 && max_world_pitch_rad < 1.5,
              "filter max_world_pitch_rad must be in (0, 1.5)");
}

std::string ToString(FilterGate gate) {
  return gate == FilterGate::kJoint ? "joint" : "per-component";
}

FilterGate ParseFilterGate(const std::string& text) {
  if (text == "joint") return FilterGate::kJoint;
  if (text == "per-component") return FilterGate::kPerComponent;
  throw ConfigError("filter gate '" + text +
                    "': expected joint or per-component");
}

std::string ToString(FilterOutcome outcome) {
  switch (outcome) {
    case FilterOutcome::kInitialised:
      return "initialised";
    case FilterOutcome::kAccepted:
      return "accepted";
    case FilterOutcome::kRejected:
      return "rejected";
    case FilterOutcome::kReinitialised:
      return "reinitialised";
  }
  return "unknown";
}

PoseFilter::PoseFilter(const FilterOptions& options) : options_(options) {
  options_.Check();
}

void PoseFilter::Reset() {
  initialized_ = false;
  rejections_ = 0;
  coast_s_ = 0.0;
}

Eigen::Matrix<double, 6, 1> PoseFilter::Measure(
    const Rigid3d& world_from_cam) const {
  Eigen::Matrix<double, 6, 1> z;
  z.head<3>() = world_from_cam.translation;
  z.tail<3>() =
      RollPitchYawFromWorldFromCam(frame_from_world_ * world_from_cam.rotation);
  return z;
}

Rigid3d PoseFilter::PoseFromState(const State& x) const {
  return Rigid3d(frame_from_world_.conjugate() *
                     WorldFromCamFromRollPitchYaw(x.segment<3>(kAngles)),
                 Eigen::Vector3d(x.segment<3>(kPos)));
}

void PoseFilter::Initialise(const Rigid3d& world_from_cam) {
  frame_from_world_ = Eigen::Quaterniond::Identity();
  const double world_pitch =
      RollPitchYawFromWorldFromCam(world_from_cam.rotation).y();
  if (std::abs(world_pitch) > options_.max_world_pitch_rad) {
    // Level the initialising camera: frame_from_world * world_from_cam =
    // body_from_cam.
    frame_from_world_ = (Eigen::Quaterniond(BodyFromCam()) *
                         world_from_cam.rotation.conjugate())
                            .normalized();
  }
  const Eigen::Matrix<double, 6, 1> z = Measure(world_from_cam);
  x_.setZero();
  x_.segment<3>(kPos) = z.head<3>();
  x_.segment<3>(kAngles) = z.tail<3>();
  p_.setZero();
  const double sds[6] = {
      options_.position_sd_m,           options_.initial_velocity_sd,
      options_.initial_acceleration_sd, options_.angle_sd_rad,
      options_.initial_angular_rate_sd, options_.initial_angular_accel_sd};
  for (int block = 0; block < 6; ++block) {
    for (int axis = 0; axis < 3; ++axis) {
      p_(3 * block + axis, 3 * block + axis) = sds[block] * sds[block];
    }
  }
  initialized_ = true;
  rejections_ = 0;
  coast_s_ = 0.0;
}

void PoseFilter::Transition(double dt, State* x, Covariance* p) const {
  Covariance f = Covariance::Identity();
  Covariance q = Covariance::Zero();
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  for (int group = 0; group < 2; ++group) {
    const int base = group == 0 ? kPos : kAngles;
    const double psd =
        group == 0 ? options_.position_jerk_psd : options_.angle_jerk_psd;
    // Discretised white-jerk noise of one axis: rows/cols (value, rate, accel).
    const double qb[3][3] = {{dt5 / 20, dt4 / 8, dt3 / 6},
                             {dt4 / 8, dt3 / 3, dt2 / 2},
                             {dt3 / 6, dt2 / 2, dt}};
    for (int axis = 0; axis < 3; ++axis) {
      const int v = base + axis, r = base + 3 + axis, a = base + 6 + axis;
      f(v, r) = dt;
      f(v, a) = 0.5 * dt2;
      f(r, a) = dt;
      const int idx[3] = {v, r, a};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) q(idx[i], idx[j]) = psd * qb[i][j];
      }
    }
  }
  *x = f * (*x);
  *p = f * (*p) * f.transpose() + q;
  for (int axis = 0; axis < 3; ++axis) {
    (*x)(kAngles + axis) = WrapAngle((*x)(kAngles + axis));
  }
}

void PoseFilter::Predict(double dt) {
  CheckOption(dt >= 0.0 && std::isfinite(dt),
              "PoseFilter::Predict: dt must be >= 0");
  if (!initialized_) return;
  coast_s_ += dt;
  if (coast_s_ > options_.max_coast_s) {
    Reset();
    return;
  }
  Transition(dt, &x_, &p_);
}

std::optional<Rigid3d> PoseFilter::PredictedPose(double dt) const {
  if (!initialized_) return std::nullopt;
  State x = x_;
  Covariance p = p_;
  Transition(std::max(dt, 0.0), &x, &p);
  return PoseFromState(x);
}

std::optional<Rigid3d> PoseFilter::Pose() const {
  if (!initialized_) return std::nullopt;
  return PoseFromState(x_);
}

FilterUpdate PoseFilter::Update(const Rigid3d& world_from_cam) {
  FilterUpdate update;
  if (!world_from_cam.translation.allFinite() ||
      !world_from_cam.rotation.coeffs().allFinite()) {
    // A NaN pose never enters the state.
    update.outcome = FilterOutcome::kRejected;
    update.mahalanobis = std::numeric_limits<double>::infinity();
    update.max_component_sd = update.mahalanobis;
    return update;
  }
  if (!initialized_) {
    Initialise(world_from_cam);
    update.outcome = FilterOutcome::kInitialised;
    return update;
  }
  const Eigen::Matrix<double, 6, 1> z = Measure(world_from_cam);
  Eigen::Matrix<double, 6, kStates> h =
      Eigen::Matrix<double, 6, kStates>::Zero();
  for (int i = 0; i < 3; ++i) {
    h(i, kPos + i) = 1.0;
    h(3 + i, kAngles + i) = 1.0;
  }
  Eigen::Matrix<double, 6, 1> y = z - h * x_;
  for (int i = 3; i < 6; ++i) y(i) = WrapAngle(y(i));  // Across +-pi.
  Eigen::Matrix<double, 6, 6> r = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    r(i, i) = options_.position_sd_m * options_.position_sd_m;
    r(3 + i, 3 + i) = options_.angle_sd_rad * options_.angle_sd_rad;
  }
  const Eigen::Matrix<double, 6, 6> s = h * p_ * h.transpose() + r;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> s_ldlt(s);
  update.mahalanobis = std::sqrt(std::max(0.0, y.dot(s_ldlt.solve(y))));
  update.max_component_sd =
      (y.array().abs() / s.diagonal().array().sqrt()).maxCoeff();
  const double gated = options_.gate == FilterGate::kJoint
                           ? update.mahalanobis
                           : update.max_component_sd;
  if (!(gated <= options_.gate_sigma)) {
    if (++rejections_ >= options_.max_consecutive_rejections) {
      Initialise(world_from_cam);
      update.outcome = FilterOutcome::kReinitialised;
    } else {
      update.outcome = FilterOutcome::kRejected;
    }
    return update;
  }
  const Eigen::Matrix<double, kStates, 6> k =
      s_ldlt.solve(h * p_.transpose()).transpose();
  x_ += k * y;
  for (int axis = 0; axis < 3; ++axis) {
    x_(kAngles + axis) = WrapAngle(x_(kAngles + axis));
  }
  // Joseph form keeps the covariance symmetric positive semi-definite.
  const Covariance ikh = Covariance::Identity() - k * h;
  p_ = ikh * p_ * ikh.transpose() + k * r * k.transpose();
  rejections_ = 0;
  coast_s_ = 0.0;
  update.outcome = FilterOutcome::kAccepted;
  return update;
}

}  // namespace vl
