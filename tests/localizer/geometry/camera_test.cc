#include "localizer/geometry/camera.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

Camera OpenCvCamera() {
  Camera c = Camera::Pinhole(640, 480, 500.0, 505.0, 320.5, 239.5);
  c.model = Camera::Model::kOpenCV;
  c.k1 = -0.28;
  c.k2 = 0.07;
  c.p1 = 0.001;
  c.p2 = -0.0005;
  c.k3 = 0.01;
  return c;
}

// OPENCV with the rational model's denominator (k4 k5 k6) as well.
Camera RationalCamera() {
  Camera c = OpenCvCamera();
  c.k4 = 0.05;
  c.k5 = -0.01;
  c.k6 = 0.002;
  return c;
}

// OpenCV's fisheye model (cv::fisheye): k1 k2 k3 k4.
Camera FisheyeCamera() {
  Camera c = Camera::Pinhole(640, 480, 300.0, 301.0, 320.5, 239.5);
  c.model = Camera::Model::kFisheye;
  c.k1 = 0.05;
  c.k2 = -0.01;
  c.k3 = 0.003;
  c.k4 = -0.0005;
  return c;
}

void ExpectThrowsWith(const std::function<void()>& f,
                      const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << e.what();
  }
}

TEST(Camera, PinholeProjectsByK) {
  const Camera c = Camera::Pinhole(640, 480, 500, 400, 320, 240);
  const auto uv = c.Project({1.0, -0.5, 2.0});
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 320 + 500 * 0.5, 1e-12);
  EXPECT_NEAR(uv->y(), 240 - 400 * 0.25, 1e-12);
  EXPECT_FALSE(c.Project({0, 0, 0}).has_value());
  EXPECT_FALSE(c.Project({1, 1, -1}).has_value());
  EXPECT_LT((c.K() * Eigen::Vector3d(0.5, -0.25, 1) -
             Eigen::Vector3d(uv->x(), uv->y(), 1))
                .norm(),
            1e-12);
}

TEST(Camera, RoundTripBothModels) {
  for (const Camera& c : {Camera::Pinhole(640, 480, 500, 505, 320.5, 239.5),
                          OpenCvCamera(), RationalCamera(), FisheyeCamera()}) {
    for (double u = 0; u < 640; u += 80) {
      for (double v = 0; v < 480; v += 60) {
        const Eigen::Vector2d uv(u, v);
        const Eigen::Vector3d ray = c.Unproject(uv);
        EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
        const auto back = c.Project(3.7 * ray);
        ASSERT_TRUE(back.has_value());
        EXPECT_LT((*back - uv).norm(), 1e-8)
            << c.ModelName() << " at " << u << "," << v;
        const Eigen::Vector2d xy = c.NormalizedFromImage(uv);
        EXPECT_LT((c.ImageFromNormalized(xy) - uv).norm(), 1e-8);
      }
    }
  }
}

TEST(Camera, DistortionMovesPointsAndUndistortInverts) {
  const Camera c = OpenCvCamera();
  Camera pinhole = c;
  pinhole.model = Camera::Model::kPinhole;
  const Eigen::Vector3d p(0.4, 0.3, 1.0);
  const Eigen::Vector2d distorted = *c.Project(p);
  const Eigen::Vector2d ideal = *pinhole.Project(p);
  EXPECT_GT((distorted - ideal).norm(), 5.0);  // Barrel distortion is visible.
  EXPECT_LT((c.UndistortPoint(distorted) - ideal).norm(), 1e-8);
}

// The rational terms divide the radial factor, as OpenCV's model does:
// (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6).
TEST(Camera, RationalTermsDivideTheRadialFactor) {
  const Camera c = RationalCamera();
  const double x = 0.3, y = -0.2, r2 = x * x + y * y;
  const double radial = (1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3))) /
                        (1 + r2 * (c.k4 + r2 * (c.k5 + r2 * c.k6)));
  const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
  const Eigen::Vector2d uv = c.ImageFromNormalized({x, y});
  EXPECT_NEAR(uv.x(), c.fx * xd + c.cx, 1e-9);
  EXPECT_NEAR(uv.y(), c.fy * yd + c.cy, 1e-9);
  EXPECT_TRUE(c.HasRationalTerms());
  EXPECT_EQ(
      c.DistortionCoefficients(),
      (std::vector<double>{c.k1, c.k2, c.p1, c.p2, c.k3, c.k4, c.k5, c.k6}));
  EXPECT_EQ(OpenCvCamera().DistortionCoefficients().size(), 5u);
  EXPECT_TRUE(Camera::Pinhole(64, 48, 50, 50, 31.5, 23.5)
                  .DistortionCoefficients()
                  .empty());
}

// theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
// theta = atan(r), along the ray: cv::fisheye's model.
TEST(Camera, FisheyeFollowsOpenCvsModel) {
  const Camera c = FisheyeCamera();
  const double x = 0.8, y = -0.6, r = std::hypot(x, y), t = std::atan(r);
  const double t2 = t * t;
  const double td =
      t * (1 + t2 * (c.k1 + t2 * (c.k2 + t2 * (c.k3 + t2 * c.k4))));
  const Eigen::Vector2d uv = c.ImageFromNormalized({x, y});
  EXPECT_NEAR(uv.x(), c.fx * x * td / r + c.cx, 1e-9);
  EXPECT_NEAR(uv.y(), c.fy * y * td / r + c.cy, 1e-9);
  EXPECT_EQ(c.ImageFromNormalized({0, 0}), Eigen::Vector2d(c.cx, c.cy));
  EXPECT_EQ(c.ModelName(), "OPENCV_FISHEYE");
  EXPECT_EQ(c.DistortionCoefficients(),
            (std::vector<double>{c.k1, c.k2, c.k3, c.k4}));
  EXPECT_FALSE(c.HasRationalTerms());  // k4 is the fisheye's own.
}

TEST(Camera, ScaledFollowsPixelCentres) {
  const Camera c =
      Camera::Pinhole(3072, 2048, 2759.48, 2764.16, 1520.69, 1006.81);
  const Camera half = c.Scaled(0.25);
  EXPECT_EQ(half.width, 768);
  EXPECT_EQ(half.height, 512);
  EXPECT_NEAR(half.fx, 2759.48 / 4, 1e-12);
  EXPECT_NEAR(half.cx, (1520.69 + 0.5) / 4 - 0.5, 1e-12);
  // The same ray lands on the corresponding pixel.
  const Eigen::Vector3d p(0.3, -0.2, 1.0);
  const Eigen::Vector2d full = *c.Project(p);
  EXPECT_LT(((full.array() + 0.5) / 4 - 0.5 - half.Project(p)->array())
                .matrix()
                .norm(),
            1e-9);
}

TEST(Camera, RotatedClockwiseSeesTheTurnedImage) {
  const Camera stored = OpenCvCamera();
  const Camera turned = stored.RotatedClockwise(90);
  EXPECT_EQ(turned.width, 480);
  EXPECT_EQ(turned.height, 640);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-0.4, 0.35, 1.2)}) {
    const auto uv = stored.Project(p);
    // The same point in the turned camera's axes: x' = -y, y' = x.
    const auto turned_uv = turned.Project({-p.y(), p.x(), p.z()});
    ASSERT_TRUE(uv && turned_uv);
    EXPECT_NEAR(turned_uv->x(), stored.height - 1 - uv->y(), 1e-9);
    EXPECT_NEAR(turned_uv->y(), uv->x(), 1e-9);
  }
  const Camera round = stored.RotatedClockwise(360 + 90).RotatedClockwise(270);
  EXPECT_DOUBLE_EQ(round.cx, stored.cx);
  EXPECT_DOUBLE_EQ(round.p1, stored.p1);
  EXPECT_DOUBLE_EQ(round.p2, stored.p2);
  EXPECT_EQ(stored.RotatedClockwise(180).width, 640);
  EXPECT_DOUBLE_EQ(stored.RotatedClockwise(180).cx, 640 - 1 - stored.cx);
  EXPECT_THROW(stored.RotatedClockwise(45), ConfigError);
}

TEST(Camera, IsValid) {
  std::string why;
  EXPECT_TRUE(OpenCvCamera().IsValid(&why)) << why;
  Camera c = OpenCvCamera();
  c.fx = 0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("focal"), std::string::npos);
  c = OpenCvCamera();
  c.cx = 1000;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("principal"), std::string::npos);
  c = OpenCvCamera();
  c.width = 0;
  EXPECT_FALSE(c.IsValid());
  c = OpenCvCamera();
  c.k1 = std::nan("");
  EXPECT_FALSE(c.IsValid());
}

TEST(Camera, YamlRoundTrip) {
  const fs::path dir = testing_util::TempDir("vl_camera");
  for (const Camera& c :
       {Camera::Pinhole(1226, 370, 707.0912, 707.0912, 601.8873, 183.1104),
        OpenCvCamera(), RationalCamera(), FisheyeCamera()}) {
    WriteCameraYaml(dir / "camera.yaml", c);
    // k4 k5 k6 are written only when in use.
    std::ifstream in(dir / "camera.yaml");
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("k5") != std::string::npos, c.HasRationalTerms());
    const Camera back = ReadCameraYaml(dir / "camera.yaml");
    EXPECT_EQ(back.model, c.model);
    EXPECT_EQ(back.width, c.width);
    EXPECT_EQ(back.height, c.height);
    EXPECT_DOUBLE_EQ(back.fx, c.fx);
    EXPECT_DOUBLE_EQ(back.fy, c.fy);
    EXPECT_DOUBLE_EQ(back.cx, c.cx);
    EXPECT_DOUBLE_EQ(back.cy, c.cy);
    EXPECT_DOUBLE_EQ(back.k1, c.k1);
    EXPECT_DOUBLE_EQ(back.k2, c.k2);
    EXPECT_DOUBLE_EQ(back.p1, c.p1);
    EXPECT_DOUBLE_EQ(back.p2, c.p2);
    EXPECT_DOUBLE_EQ(back.k3, c.k3);
    EXPECT_DOUBLE_EQ(back.k4, c.k4);
    EXPECT_DOUBLE_EQ(back.k5, c.k5);
    EXPECT_DOUBLE_EQ(back.k6, c.k6);
    EXPECT_EQ(back.source, "");
    EXPECT_EQ(back.rms_px, 0.0);
  }
}

TEST(Camera, YamlKeepsSourceAndCalibrationRms) {
  const fs::path dir = testing_util::TempDir("vl_camera");
  Camera c = OpenCvCamera();
  c.source = "calibration";
  c.rms_px = 0.21;
  WriteCameraYaml(dir / "camera.yaml", c);
  const Camera back = ReadCameraYaml(dir / "camera.yaml");
  EXPECT_EQ(back.source, "calibration");
  EXPECT_DOUBLE_EQ(back.rms_px, 0.21);
  EXPECT_EQ(CameraModelFromName("OPENCV"), Camera::Model::kOpenCV);
  EXPECT_EQ(CameraModelFromName("PINHOLE"), Camera::Model::kPinhole);
  EXPECT_FALSE(CameraModelFromName("opencv").has_value());
}

// A rolling shutter's read-out: the middle row at the frame's time, the
// first and last rows half the read-out before and after, in the direction
// the sweep runs; a turn of the frames turns the direction with them.
TEST(Camera, RollingShutterReadoutFollowsRowsAndTurns) {
  Camera stored = OpenCvCamera();                     // 640x480.
  EXPECT_EQ(stored.ReadoutOffset({10.0, 5.0}), 0.0);  // Global shutter.
  stored.readout_s = 0.03;
  EXPECT_NEAR(stored.ReadoutOffset({100.0, 239.5}), 0.0, 1e-12);
  EXPECT_NEAR(stored.ReadoutOffset({100.0, -0.5}), -0.015, 1e-12);
  EXPECT_NEAR(stored.ReadoutOffset({100.0, 479.5}), 0.015, 1e-12);
  // The stored frames' top row (v = 0) is the turned frames' right column.
  const Camera turned = stored.RotatedClockwise(90);
  EXPECT_EQ(turned.readout, Camera::Readout::kRightToLeft);
  EXPECT_EQ(turned.readout, ReadoutTurnedClockwise(90));
  const Eigen::Vector2d top_left(0.0, 0.0);
  const Eigen::Vector2d turned_top_left(turned.width - 1 - top_left.y(),
                                        top_left.x());
  EXPECT_NEAR(turned.ReadoutOffset(turned_top_left),
              stored.ReadoutOffset(top_left), 1e-12);
  EXPECT_EQ(stored.RotatedClockwise(180).readout,
            Camera::Readout::kBottomToTop);
  EXPECT_EQ(stored.RotatedClockwise(-90).readout,
            Camera::Readout::kLeftToRight);
  EXPECT_EQ(ReadoutTurnedClockwise(-90), Camera::Readout::kLeftToRight);
  EXPECT_EQ(stored.RotatedClockwise(360).readout,
            Camera::Readout::kTopToBottom);
  for (int i = 0; i < 4; ++i) {
    const auto r = static_cast<Camera::Readout>(i);
    EXPECT_EQ(ReadoutFromName(ReadoutName(r)), r);
  }
  EXPECT_FALSE(ReadoutFromName("sideways").has_value());

  const fs::path dir = testing_util::TempDir("vl_camera");
  WriteCameraYaml(dir / "camera.yaml", turned);
  const Camera back = ReadCameraYaml(dir / "camera.yaml");
  EXPECT_DOUBLE_EQ(back.readout_s, 0.03);
  EXPECT_EQ(back.readout, Camera::Readout::kRightToLeft);
  EXPECT_NE(CameraJson(back).find("right-to-left"), std::string::npos);
  stored.readout_s = 0.0;
  WriteCameraYaml(dir / "global.yaml", stored);
  EXPECT_EQ(ReadFile(dir / "global.yaml").find("rolling"), std::string::npos);
}

TEST(Camera, YamlErrorsNameFileAndKey) {
  const fs::path dir = testing_util::TempDir("vl_camera");
  const fs::path file = dir / "camera.yaml";
  auto write = [&](const std::string& text) { std::ofstream(file) << text; };
  const std::string base =
      "width: 640\nheight: 480\nfx: 500\nfy: 500\ncx: 320\ncy: 240\n";

  write("model: PINHOLE\n" + base);
  EXPECT_EQ(ReadCameraYaml(file).fx, 500.0);
  write(base);
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "'model'");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, file.string());
  write("model: FISHEYE\n" + base);
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "FISHEYE");
  write(
      "model: PINHOLE\nwidth: wide\nheight: 480\nfx: 500\nfy: 500\ncx: "
      "320\ncy: 240\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "'width' (line 2)");
  write("model: OPENCV\n" + base + "k1: 0\nk2: 0\np1: 0\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "'p2'");
  write("model: PINHOLE\n" + base + "k1: 0.1\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "unknown key 'k1'");
  write("model: PINHOLE\n" + base + "fx: [\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "YAML");
  write(
      "model: PINHOLE\nwidth: 640\nheight: 480\nfx: -5\nfy: 500\ncx: 320\ncy: "
      "240\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "focal");
  write("model: PINHOLE\n" + base + "source: guess\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "'source' (line 8)");
  write("model: PINHOLE\n" + base + "rms_px: -1\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "'rms_px'");
  write("model: PINHOLE\n" + base + "rolling_shutter_s: -0.01\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); }, "'rolling_shutter_s'");
  write("model: PINHOLE\n" + base + "rolling_shutter_s: 0.02\n" +
        "rolling_shutter_direction: up\n");
  ExpectThrowsWith([&] { ReadCameraYaml(file); },
                   "'rolling_shutter_direction' (line 9)");
  ExpectThrowsWith([&] { ReadCameraYaml(dir / "missing.yaml"); },
                   "missing.yaml");
}

}  // namespace
}  // namespace vl
