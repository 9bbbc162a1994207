#include "groundtruth/synth/phone.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "groundtruth/synth/dataset.h"
#include "localizer/base/file_util.h"
#include "localizer/calibration/calibration.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/dataset/manifest.h"
#include "localizer/dataset/video_file.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/tum.h"
#include "localizer/mapping/build_stages.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl::synth {
namespace {

namespace fs = std::filesystem;

TEST(PhoneFrameTimes, JitteredWithDroppedFramesOnTheTimescale) {
  PhoneOptions o;
  const std::vector<double> t = PhoneFrameTimes(60.0, 30.0, o, 3);
  ASSERT_GT(t.size(), 1500u);
  EXPECT_EQ(t.front(), 0.0);
  double sum = 0, sum2 = 0;
  int drops = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    ASSERT_GT(dt, 0.0);
    EXPECT_NEAR(t[i] * o.timescale, std::round(t[i] * o.timescale), 1e-6);
    if (dt > 1.6 / 30.0) ++drops;
    sum += dt;
    sum2 += dt * dt;
  }
  const double n = t.size() - 1, mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0 / 30.0, 0.003);
  EXPECT_GT(sd, 0.02 / 30.0);
  EXPECT_GE(drops, 5);
  EXPECT_LE(drops, 60);
}

TEST(PhoneCamera, UprightFromSensorMatchesTheCamerasTurn) {
  const Camera sensor = PhoneSensorCamera(640, 360, 64.0, PhoneOptions{});
  const Camera upright = sensor.RotatedClockwise(90);
  const Rigid3d up_from_sensor = UprightFromSensor(90);
  const Eigen::Vector3d p_sensor(0.3, -0.2, 2.0);
  const Eigen::Vector2d uv = sensor.Project(p_sensor).value();
  const Eigen::Vector2d uv_up =
      upright.Project(up_from_sensor * p_sensor).value();
  // A stored pixel (u, v) is upright pixel (h - 1 - v, u).
  EXPECT_NEAR(uv_up.x(), sensor.height - 1 - uv.y(), 1e-6);
  EXPECT_NEAR(uv_up.y(), uv.x(), 1e-6);
}

// The phone's calibration video through vl-calibrate's calibration, at the
// quick preset's size: the targets.
TEST(PhoneCalibration, CheckerboardVideoRecoversTheTrueLens) {
  const fs::path dir = testing_util::TempDir("vl_phone_calibration");
  const PhoneOptions o;
  const Camera sensor = PhoneSensorCamera(640, 360, 64.0, o);
  const fs::path video = dir / "calibration.mp4";
  ASSERT_GT(WriteCalibrationVideo(video, sensor, 10.0, o, 5), 100);
  const auto source = OpenFrameSource(video.string());
  const CalibrationResult r = Calibrate(
      *source, CalibrationBoard::Parse(kPhoneBoard), CalibrationOptions{});
  const Camera truth = sensor.RotatedClockwise(o.rotation_deg);
  EXPECT_EQ(r.camera.width, truth.width);
  EXPECT_EQ(r.camera.height, truth.height);
  EXPECT_NEAR(r.camera.fx / truth.fx, 1.0, 0.005);
  EXPECT_NEAR(r.camera.fy / truth.fy, 1.0, 0.005);
  EXPECT_NEAR(r.camera.k1, truth.k1, 0.01);
  EXPECT_LE(r.rms_px, 0.3);
  EXPECT_GE(r.views_used, 8);
}

DatasetOptions SmallPhone() {
  DatasetOptions o;
  o.seed = 2;
  o.length_m = 12.0;
  o.width = 320;
  o.height = 180;
  o.fps = 10.0;
  o.phone = true;
  o.phone_options.calibration_views = 8;
  return o;
}

class PhoneDatasetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing_util::TempDir("vl_phone_dataset"));
    ThreadPool pool(2);
    GenerateDataset(SmallPhone(), *dir_, &pool);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* PhoneDatasetTest::dir_ = nullptr;

TEST_F(PhoneDatasetTest, VideoTimesAreVariableAndTheGroundTruths) {
  for (const std::string stem : {"survey", "query_same_day"}) {
    const VideoFileInfo info = ProbeVideoFile(*dir_ / (stem + ".mp4"));
    const Trajectory gt = ReadTum(*dir_ / (stem + "_gt.txt"));
    ASSERT_TRUE(info.has_timestamps);
    ASSERT_EQ(info.frame_times.size(), gt.size()) << stem;
    double shortest = 1e9, longest = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      EXPECT_NEAR(info.frame_times[i], gt[i].t, 1e-5) << stem << " " << i;
      if (i == 0) continue;
      const double dt = info.frame_times[i] - info.frame_times[i - 1];
      shortest = std::min(shortest, dt);
      longest = std::max(longest, dt);
    }
    EXPECT_GT(longest / shortest, 1.25) << stem;
  }
}

TEST_F(PhoneDatasetTest, PortraitByItsRotationTag) {
  const VideoFileInfo info = ProbeVideoFile(*dir_ / "survey.mp4");
  EXPECT_EQ(info.rotation_deg, 90);
  EXPECT_EQ(info.stored_width, 320);
  EXPECT_EQ(info.stored_height, 180);
  EXPECT_EQ(info.width, 180);
  EXPECT_EQ(info.height, 320);
  const auto source = OpenFrameSource((*dir_ / "survey.mp4").string());
  const Camera truth = ReadCameraYaml(*dir_ / "camera_true.yaml");
  EXPECT_EQ(CameraForFrames(truth, "camera_true.yaml", *source).width, 180);
  EXPECT_EQ(ProbeVideoFile(*dir_ / "calibration.mp4").rotation_deg, 90);
}

TEST_F(PhoneDatasetTest, TrueLensDistortsAndTheNominalCameraIsOff) {
  const Camera truth = ReadCameraYaml(*dir_ / "camera_true.yaml");
  const Camera nominal = ReadCameraYaml(*dir_ / "camera.yaml");
  EXPECT_EQ(truth.model, Camera::Model::kOpenCV);
  EXPECT_TRUE(truth.HasDistortion());
  EXPECT_LT(truth.k1, -0.02);
  EXPECT_FALSE(nominal.HasDistortion());
  EXPECT_EQ(nominal.source, "nominal");
  EXPECT_EQ(nominal.width, truth.width);
  const double ratio = nominal.fx / truth.fx;
  EXPECT_GT(std::abs(ratio - 1.0), 0.02);
  EXPECT_LT(std::abs(ratio - 1.0), 0.08);
  const DatasetManifest m = ReadDatasetManifest(*dir_ / "dataset.yaml");
  EXPECT_EQ(fs::canonical(m.camera), fs::canonical(*dir_ / "camera.yaml"));
}

// Mean horizontal distance of the fixes to the truth, the video started
// offset_s after the first fix.
double MeanGpsError(const GpxTrack& gpx, const Trajectory& truth,
                    const EnuFrame& enu, double offset_s) {
  double sum = 0;
  int n = 0;
  for (const GpxPoint& p : gpx.points) {
    const double t = p.t - gpx.points.front().t - offset_s;
    if (t < truth.front().t || t > truth.back().t) continue;
    const auto it = std::lower_bound(
        truth.begin(), truth.end(), t,
        [](const StampedPose& s, double v) { return s.t < v; });
    const Eigen::Vector3d d =
        enu.ToEnu(p.position) - it->world_from_cam.translation;
    sum += d.head<2>().norm();
    ++n;
  }
  return n ? sum / n : 1e9;
}

TEST_F(PhoneDatasetTest, GpsLogStartsBeforeTheVideoWithAccuracies) {
  const GpxTrack gpx = ReadGpx(*dir_ / "survey.gpx");
  const Trajectory truth = ReadTum(*dir_ / "survey_gt.txt");
  const PhoneOptions o;
  ASSERT_GT(gpx.points.size(), 5u);
  const double span = gpx.points.back().t - gpx.points.front().t;
  EXPECT_NEAR(span, truth.back().t + o.gps_offset_s, 1.01);
  for (const GpxPoint& p : gpx.points) {
    EXPECT_TRUE(std::isfinite(p.accuracy_m));
    EXPECT_TRUE(std::isfinite(p.hdop));
  }
  const EnuFrame enu(*ReadDatasetManifest(*dir_ / "dataset.yaml").geo_origin);
  EXPECT_LT(MeanGpsError(gpx, truth, enu, o.gps_offset_s),
            MeanGpsError(gpx, truth, enu, 0.0));
  const std::string text = ReadFile(*dir_ / "phone_truth.yaml");
  EXPECT_NE(text.find("gps_offset_s: 6.400"), std::string::npos);
}

// The survey is stamped with its creation time by the phone's clock, in
// whole seconds, and vl-build's GPS clock starts from it: within the phone's
// clock error and a second of the true offset, where the first fix alone is
// gps_offset_s off.
TEST_F(PhoneDatasetTest, SurveyCreationTimeStartsTheGpsClock) {
  const PhoneOptions o;
  const GpxTrack gpx = ReadGpx(*dir_ / "survey.gpx");
  const std::optional<double> created =
      ProbeVideoFile(*dir_ / "survey.mp4").creation_time_s;
  ASSERT_TRUE(created.has_value());
  EXPECT_EQ(*created, std::floor(*created));
  const double video_start = gpx.points.front().t + o.gps_offset_s;
  EXPECT_EQ(*created, std::floor(video_start + o.clock_error_s));
  EXPECT_FALSE(
      ProbeVideoFile(*dir_ / "query_same_day.mp4").creation_time_s.has_value());
  EXPECT_NE(ReadFile(*dir_ / "phone_truth.yaml").find("survey_creation_time: "),
            std::string::npos);

  BuildOptions options;
  options.dataset = *dir_ / "dataset.yaml";
  options.align = "gps";
  const BuildInputs inputs = ReadBuildInputs(options);
  EXPECT_EQ(inputs.gps_start_offset_from, "creation-time");
  EXPECT_NEAR(inputs.gps_start_offset_s, o.gps_offset_s,
              std::abs(o.clock_error_s) + 1.0);
  EXPECT_NEAR(inputs.gps_start_offset_s, *created - gpx.points.front().t, 1e-3);
}

}  // namespace
}  // namespace vl::synth
