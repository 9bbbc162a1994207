#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "localizer/geometry/camera.h"
#include "localizer/geometry/rigid3.h"

namespace vl::synth {

// What a hand-held phone adds to a recording (`vl-synth --phone`,
// docs/dataset.md): variable frame rate, portrait video, a distorted lens, a
// rolling shutter, auto-exposure, a phone's bit rate and a GPS logger whose
// clock is not the video's.
struct PhoneOptions {
  // Std dev of a frame interval about the nominal one, fraction of it.
  double interval_jitter = 0.06;
  double drop_probability = 0.015;  // Chance a frame is not recorded.
  int timescale = 90000;            // Container timestamp ticks per second.
  int rotation_deg = 90;  // Display matrix: stored landscape, shown portrait.
  // Lens: radial distortion of the sensor (stored) frames and the principal
  // point's offset from the centre, fraction of the width / height.
  double k1 = -0.09, k2 = 0.025;
  double cx_offset = 0.006, cy_offset = -0.008;
  // The nominal camera.yaml's focal length over the true one (metadata).
  double nominal_focal_ratio = 1.04;
  double readout_s = 0.030;  // Rolling shutter: first to last sensor row, s.
  int shutter_bands = 12;    // Row bands rendered each at its own time.
  // Shutter open for this fraction of the nominal frame interval (blur).
  double exposure_fraction = 0.45;
  // Auto-exposure: the gain drifts by up to this fraction, slowly.
  double exposure_drift = 0.12;
  double exposure_period_s = 7.0;  // Period of that drift, seconds.
  // H.264 rate cap, bits per pixel and frame (a phone's 17 Mbit/s at
  // 1080p30 is 0.27).
  double bits_per_pixel = 0.25;
  // The GPS log starts this long before the video (the clock offset vl-build
  // finds: seconds the video started after the first fix).
  double gps_offset_s = 6.4;
  double gps_horizontal_rms_m = 3.0;  // Consumer-grade error, metres.
  // The phone's clock against GPS time when it stamps the survey video's
  // creation time (seconds; an NTP-synced phone is within about a second).
  // MP4 keeps whole seconds, so a clock offset taken from the creation time
  // is off by up to a second more.
  double clock_error_s = -0.4;
  double gps_vertical_sigma_m = 5.0;  // Metres.
  // Calibration video: views of the board, each held still for hold_s.
  int calibration_views = 24;
  double calibration_hold_s = 0.5;
  double calibration_distance_m = 0.45;  // Camera to board, metres.
  void Check() const;                    // Throws ConfigError.
};

// The printed checkerboard of the calibration video, as vl-calibrate's
// --board names it.
inline constexpr char kPhoneBoard[] = "checkerboard:9x7:0.025";

// The phone's camera of the stored (landscape, width x height) frames:
// hfov_deg across the width, the options' distortion and principal point, its
// rows read out top to bottom over readout_s.
Camera PhoneSensorCamera(int width, int height, double hfov_deg,
                         const PhoneOptions& options);
// The upright frames' camera as the phone's metadata gives it: PINHOLE, the
// focal length off by nominal_focal_ratio, the principal point centred,
// source "nominal".
Camera NominalCamera(const Camera& upright_truth, const PhoneOptions& options);
// The stored frames' camera in the upright one's axes (the turn of
// rotation_deg): world_from_sensor = world_from_upright * this.
Rigid3d UprightFromSensor(int rotation_deg);

// Frame times of a recording of duration_s seconds at nominal fps: jittered
// intervals, a few dropped frames, from 0, on the timescale's grid.
std::vector<double> PhoneFrameTimes(double duration_s, double fps,
                                    const PhoneOptions& options, uint64_t seed);

// Auto-exposure's gain factor at time t (seconds), about 1.
double ExposureGain(double t, const PhoneOptions& options, double phase);

// Writes the calibration video of kPhoneBoard seen by `sensor` (stored
// frames; the rotation tag and the frame times as the phone's other videos).
// Returns the number of frames.
long WriteCalibrationVideo(const std::filesystem::path& path,
                           const Camera& sensor, double fps,
                           const PhoneOptions& options, uint64_t seed);

}  // namespace vl::synth
