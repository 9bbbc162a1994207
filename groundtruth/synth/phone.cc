#include "groundtruth/synth/phone.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "groundtruth/synth/board_render.h"
#include "groundtruth/synth/video_writer.h"
#include "localizer/base/error.h"
#include "localizer/base/image.h"

namespace vl::synth {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The printed board on a table top under indoor light.
constexpr BoardRenderOptions kPrintedBoard{
    .texture_px = 96, .white = 235, .black = 25, .background = 120};

// Held views: tilted up to about 35 degrees, the board's centre pushed
// towards the image's edges and corners (every third view near the centre),
// at varied distance.
constexpr BoardViewOptions kHeldViews{.yaw_rad = 0.55,
                                      .pitch_rad = 0.45,
                                      .roll_rad = 0.2,
                                      .reach = 0.3,
                                      .vertical_reach = 0.6,
                                      .near_every = 3,
                                      .near_reach = 0.08};

// A grey view as a BGR frame with sensor noise (2 DN).
Image NoisyFrame(const cv::Mat& grey, std::mt19937_64* rng) {
  std::normal_distribution<float> noise(0.0f, 2.0f);
  Image frame(grey.cols, grey.rows, 3);
  for (int y = 0; y < grey.rows; ++y) {
    const uint8_t* in = grey.ptr<uint8_t>(y);
    uint8_t* out = frame.row(y);
    for (int x = 0; x < grey.cols; ++x) {
      const float v = in[x] + noise(*rng);
      const uint8_t dn =
          static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
      out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = dn;
    }
  }
  return frame;
}

}  // namespace

void PhoneOptions::Check() const {
  CheckOption(interval_jitter >= 0 && interval_jitter < 0.3,
              "phone: interval_jitter must be in [0, 0.3)");
  CheckOption(drop_probability >= 0 && drop_probability < 0.5,
              "phone: drop_probability must be in [0, 0.5)");
  CheckOption(timescale >= 1000, "phone: timescale must be >= 1000");
  CheckOption(rotation_deg % 90 == 0 && rotation_deg >= 0 && rotation_deg < 360,
              "phone: rotation_deg must be 0, 90, 180 or 270");
  CheckOption(std::abs(k1) < 0.5 && std::abs(k2) < 0.5,
              "phone: |k1| and |k2| must be < 0.5");
  CheckOption(nominal_focal_ratio > 0.5 && nominal_focal_ratio < 2,
              "phone: nominal_focal_ratio must be in (0.5, 2)");
  CheckOption(readout_s >= 0 && readout_s < 0.1,
              "phone: readout_s must be in [0, 0.1) s");
  CheckOption(shutter_bands >= 1 && shutter_bands <= 64,
              "phone: shutter_bands must be in [1, 64]");
  CheckOption(exposure_fraction >= 0 && exposure_fraction <= 1,
              "phone: exposure_fraction must be in [0, 1]");
  CheckOption(
      exposure_drift >= 0 && exposure_drift < 0.5 && exposure_period_s > 0,
      "phone: exposure_drift must be in [0, 0.5), its period > 0");
  CheckOption(bits_per_pixel > 0.01, "phone: bits_per_pixel must be > 0.01");
  CheckOption(gps_offset_s >= 0 && gps_offset_s < 60,
              "phone: gps_offset_s must be in [0, 60) s");
  CheckOption(std::abs(clock_error_s) < 60,
              "phone: clock_error_s must be within 60 s of GPS time");
  CheckOption(gps_horizontal_rms_m > 0 && gps_vertical_sigma_m > 0,
              "phone: GPS errors must be positive");
  CheckOption(calibration_views >= 8 && calibration_hold_s > 0 &&
                  calibration_distance_m > 0.1,
              "phone: calibration needs >= 8 views, a hold time and a "
              "distance over 0.1 m");
}

Camera PhoneSensorCamera(int width, int height, double hfov_deg,
                         const PhoneOptions& options) {
  const double f = 0.5 * width / std::tan(0.5 * hfov_deg * kDegToRad);
  Camera c = Camera::Pinhole(width, height, f, f,
                             0.5 * (width - 1) + options.cx_offset * width,
                             0.5 * (height - 1) + options.cy_offset * height);
  c.model = Camera::Model::kOpenCV;
  c.k1 = options.k1;
  c.k2 = options.k2;
  c.readout_s = options.readout_s;  // The stored rows, top to bottom.
  c.source = "dataset";
  return c;
}

Camera NominalCamera(const Camera& upright_truth, const PhoneOptions& options) {
  const double f = options.nominal_focal_ratio *
                   std::sqrt(upright_truth.fx * upright_truth.fy);
  Camera c = Camera::Pinhole(upright_truth.width, upright_truth.height, f, f,
                             0.5 * (upright_truth.width - 1),
                             0.5 * (upright_truth.height - 1));
  c.source = "nominal";
  return c;
}

Rigid3d UprightFromSensor(int rotation_deg) {
  // Camera::RotatedClockwise: each clockwise turn maps x' = -y, y' = x.
  const Eigen::AngleAxisd turn(rotation_deg * kDegToRad,
                               Eigen::Vector3d::UnitZ());
  return Rigid3d(Eigen::Quaterniond(turn), Eigen::Vector3d::Zero());
}

std::vector<double> PhoneFrameTimes(double duration_s, double fps,
                                    const PhoneOptions& options,
                                    uint64_t seed) {
  CheckOption(fps > 0 && duration_s >= 0, "phone: bad frame times");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> jitter(0.0, options.interval_jitter);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double interval = 1.0 / fps;
  const auto on_grid = [&](double t) {
    return std::round(t * options.timescale) / options.timescale;
  };
  std::vector<double> times = {0.0};
  double t = 0.0;
  for (;;) {
    // A dropped frame leaves a gap of two intervals.
    const int skipped = uniform(rng) < options.drop_probability ? 2 : 1;
    const double step =
        interval * (skipped + std::clamp(jitter(rng), -0.5, 0.5));
    t += step;
    if (t > duration_s) break;
    const double stamped = on_grid(t);
    if (stamped > times.back()) times.push_back(stamped);
  }
  return times;
}

double ExposureGain(double t, const PhoneOptions& options, double phase) {
  const double w = 2 * std::numbers::pi / options.exposure_period_s;
  // Two incommensurate waves: slow, not periodic over a walk.
  return 1.0 +
         options.exposure_drift * (0.7 * std::sin(w * t + phase) +
                                   0.3 * std::sin(2.37 * w * t + 1.3 * phase));
}

long WriteCalibrationVideo(const std::filesystem::path& path,
                           const Camera& sensor, double fps,
                           const PhoneOptions& options, uint64_t seed) {
  const CalibrationBoard board = CalibrationBoard::Parse(kPhoneBoard);
  const BoardRenderer renderer(sensor, board, kPrintedBoard);
  const std::vector<Rigid3d> views =
      BoardViewPoses(board, options.calibration_views,
                     options.calibration_distance_m, kHeldViews);
  const std::vector<double> times = PhoneFrameTimes(
      views.size() * options.calibration_hold_s, fps, options, seed);
  VideoWriterOptions vo;
  vo.width = sensor.width;
  vo.height = sensor.height;
  vo.fps = fps;
  vo.crf = 18;
  vo.max_bitrate_kbps =
      std::max(100, static_cast<int>(options.bits_per_pixel * sensor.width *
                                     sensor.height * fps / 1000.0));
  vo.gop_frames = std::max(1, static_cast<int>(std::lround(fps)));
  vo.timescale = options.timescale;
  vo.rotation_deg = options.rotation_deg;
  VideoWriter writer(path, vo);
  std::mt19937_64 rng(seed ^ 0x5bd1e995ull);
  int rendered = -1;
  cv::Mat view;
  for (const double t : times) {
    const int v = std::min(static_cast<int>(t / options.calibration_hold_s),
                           static_cast<int>(views.size()) - 1);
    if (v != rendered) {
      view = renderer.Render(views[v]);
      rendered = v;
    }
    writer.WriteFrame(NoisyFrame(view, &rng), t);
  }
  writer.Finish();
  return static_cast<long>(times.size());
}

}  // namespace vl::synth
