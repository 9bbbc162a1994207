#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "localizer/geometry/tum.h"

namespace vl::synth {

// A consumer GPS receiver: fixes at a fixed rate whose error is a first-order
// Gauss-Markov process (time-correlated, like multipath and atmospheric
// drift), stationary from the first fix.
struct GpsOptions {
  double rate_hz = 1.0;              // Fixes per second, Hz.
  double horizontal_rms_m = 4.0;     // RMS horizontal error, metres.
  double vertical_sigma_m = 6.0;     // Vertical error std dev, metres.
  double correlation_time_s = 20.0;  // Gauss-Markov time constant, seconds.
  uint64_t seed = 1;                 // Error process.
  void Check() const;                // Throws ConfigError.
};

struct GpsFix {
  double t = 0.0;            // Seconds from the start of the trajectory.
  Eigen::Vector3d position;  // Measured, world (ENU) metres.
  Eigen::Vector3d truth;     // True camera centre at t, world metres.
};

// Samples the trajectory's camera centres (linearly interpolated) at
// rate_hz from its first time stamp and adds the error process.
std::vector<GpsFix> SimulateGps(const Trajectory& truth,
                                const GpsOptions& options);

}  // namespace vl::synth
