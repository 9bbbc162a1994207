#pragma once

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vl {

// Intrinsics per docs/camera.md (camera.yaml). Pixel (0,0) is the centre of
// the top-left pixel. Camera axes: x right, y down, z forward.
struct Camera {
  // PINHOLE, OPENCV (radial-tangential, optionally rational) or
  // OPENCV_FISHEYE (OpenCV's fisheye model, cv::fisheye).
  enum class Model { kPinhole, kOpenCV, kFisheye };

  Model model = Model::kPinhole;
  int width = 0;              // Pixels.
  int height = 0;             // Pixels.
  double fx = 0.0, fy = 0.0;  // Focal lengths, pixels.
  double cx = 0.0, cy = 0.0;  // Principal point, pixels.
  // OPENCV radial (k1, k2, k3) and tangential (p1, p2) distortion, and the
  // rational model's denominator (k4, k5, k6; OpenCV's CALIB_RATIONAL_MODEL,
  // COLMAP's FULL_OPENCV); unitless. OPENCV_FISHEYE uses k1 k2 k3 k4 as
  // cv::fisheye does (the others stay 0).
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  double k4 = 0.0, k5 = 0.0, k6 = 0.0;
  // How the intrinsics were found: "calibration", "self-calibration",
  // "nominal", "dataset", or empty when not said (docs/camera.md).
  std::string source;
  double rms_px = 0.0;  // Calibration reprojection RMS, pixels; 0 if unknown.
  // Rolling shutter: the time from the first row's read-out to the last's,
  // seconds (0: a global shutter), and the image direction the read-out
  // sweeps in these (upright) frames. A frame's time is its middle row's.
  enum class Readout { kTopToBottom, kRightToLeft, kBottomToTop, kLeftToRight };
  double readout_s = 0.0;
  Readout readout = Readout::kTopToBottom;

  static Camera Pinhole(int width, int height, double fx, double fy, double cx,
                        double cy);

  // False (with the reason in *why) for non-positive sizes or focal lengths,
  // non-finite values or a principal point outside the image.
  bool IsValid(std::string* why = nullptr) const;

  Eigen::Matrix3d K() const;

  // Camera coordinates to pixel coordinates (with distortion). nullopt for
  // points at or behind the camera (z <= 1e-9).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const;
  // Normalised image coordinates (x/z, y/z) to pixels, with distortion.
  Eigen::Vector2d ImageFromNormalized(const Eigen::Vector2d& xy) const;
  // Pixels to normalised image coordinates, removing distortion (iterative).
  Eigen::Vector2d NormalizedFromImage(const Eigen::Vector2d& uv) const;
  // Pixels to a unit ray in camera coordinates.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv) const;
  // The pixel where `uv` would be seen by the same camera without distortion
  // (Pinhole with the same K).
  Eigen::Vector2d UndistortPoint(const Eigen::Vector2d& uv) const;

  bool InImage(const Eigen::Vector2d& uv, double margin = 0.0) const;
  // When pixel `uv` was read out, seconds after the frame's time (its middle
  // row's): within +-readout_s / 2; 0 for a global shutter.
  double ReadoutOffset(const Eigen::Vector2d& uv) const;

  // A copy for images scaled by `factor` (intrinsics scaled with the
  // pixel-centre convention: c' = (c + 0.5) * factor - 0.5).
  Camera Scaled(double factor) const;

  // A copy for the image turned clockwise by `degrees` (a multiple of 90):
  // the camera of a video's upright frames from that of its stored ones.
  Camera RotatedClockwise(int degrees) const;

  // "PINHOLE", "OPENCV" or "OPENCV_FISHEYE".
  std::string ModelName() const;

  // True for OPENCV or OPENCV_FISHEYE with any coefficient non-zero.
  bool HasDistortion() const;
  // True for OPENCV with the rational terms (k4, k5, k6) in use.
  bool HasRationalTerms() const {
    return model == Model::kOpenCV && (k4 != 0.0 || k5 != 0.0 || k6 != 0.0);
  }
  // OpenCV's distCoeffs: empty for PINHOLE; for OPENCV (cv::undistortPoints)
  // k1 k2 p1 p2 k3, and k4 k5 k6 after them when the rational terms are in
  // use; for OPENCV_FISHEYE (cv::fisheye::undistortPoints) k1 k2 k3 k4.
  std::vector<double> DistortionCoefficients() const;
};

// OpenCV's distortion of normalised coordinates (x, y) -> (*xd, *yd) for the
// camera's model (identity for PINHOLE); a template so that Ceres cost
// functions share it.
template <typename T>
void DistortNormalized(const Camera& c, const T& x, const T& y, T* xd, T* yd) {
  using std::atan;
  using std::sqrt;
  const T r2 = x * x + y * y;
  if (c.model == Camera::Model::kFisheye && r2 > T(1e-18)) {
    // theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
    // with theta = atan(r), along the same ray.
    const T r = sqrt(r2);
    const T theta = atan(r);
    const T t2 = theta * theta;
    const T theta_d =
        theta *
        (T(1.0) +
         t2 * (T(c.k1) + t2 * (T(c.k2) + t2 * (T(c.k3) + t2 * T(c.k4)))));
    *xd = x * (theta_d / r);
    *yd = y * (theta_d / r);
    return;
  }
  if (c.model != Camera::Model::kOpenCV) {
    *xd = x;
    *yd = y;
    return;
  }
  T radial = T(1.0) + r2 * (T(c.k1) + r2 * (T(c.k2) + r2 * T(c.k3)));
  if (c.HasRationalTerms()) {
    radial = radial / (T(1.0) + r2 * (T(c.k4) + r2 * (T(c.k5) + r2 * T(c.k6))));
  }
  *xd = x * radial + T(2.0 * c.p1) * x * y + T(c.p2) * (r2 + T(2.0) * x * x);
  *yd = y * radial + T(c.p1) * (r2 + T(2.0) * y * y) + T(2.0 * c.p2) * x * y;
}

// Whether `seconds` can be a rolling shutter's read-out time: in [0, 1) (0:
// a global shutter); false for NaN.
inline bool IsReadoutTime(double seconds) {
  return seconds >= 0.0 && seconds < 1.0;
}

// camera.yaml's names of the read-out directions ("top-to-bottom",
// "right-to-left", "bottom-to-top", "left-to-right"), and back (nullopt for
// any other name).
std::string ReadoutName(Camera::Readout readout);
// The read-out direction, in frames turned clockwise by `degrees` (a video's
// rotation tag), of a sensor that reads its stored rows top to bottom.
Camera::Readout ReadoutTurnedClockwise(int degrees);
std::optional<Camera::Readout> ReadoutFromName(const std::string& name);

// The model named as camera.yaml names it ("PINHOLE", "OPENCV",
// "OPENCV_FISHEYE"); nullopt for any other name.
std::optional<Camera::Model> CameraModelFromName(const std::string& name);

// The camera as a JSON object with camera.yaml's keys (k1..k3 for OPENCV,
// k4..k6 too when in use; source and rms_px always), as text: for the
// tools' reports.
std::string CameraJson(const Camera& camera);

// camera.yaml I/O (docs/camera.md). Errors name the file and the key.
Camera ReadCameraYaml(const std::filesystem::path& path);
void WriteCameraYaml(const std::filesystem::path& path, const Camera& camera);

}  // namespace vl
