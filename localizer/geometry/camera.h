#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>

namespace vl {

// Intrinsics per docs/camera.md (camera.yaml). Pixel (0,0) is the centre of
// the top-left pixel. Camera axes: x right, y down, z forward.
struct Camera {
  enum class Model { kPinhole, kOpenCV };

  Model model = Model::kPinhole;
  int width = 0;              // Pixels.
  int height = 0;             // Pixels.
  double fx = 0.0, fy = 0.0;  // Focal lengths, pixels.
  double cx = 0.0, cy = 0.0;  // Principal point, pixels.
  // OPENCV radial (k1, k2, k3) and tangential (p1, p2) distortion; unitless.
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  // How the intrinsics were found: "calibration", "self-calibration",
  // "nominal", "dataset", or empty when not said (docs/camera.md).
  std::string source;
  double rms_px = 0.0;  // Calibration reprojection RMS, pixels; 0 if unknown.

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

  // A copy for images scaled by `factor` (intrinsics scaled with the
  // pixel-centre convention: c' = (c + 0.5) * factor - 0.5).
  Camera Scaled(double factor) const;

  // A copy for the image turned clockwise by `degrees` (a multiple of 90):
  // the camera of a video's upright frames from that of its stored ones.
  Camera RotatedClockwise(int degrees) const;

  std::string ModelName() const;  // "PINHOLE" or "OPENCV".
};

// The model named as camera.yaml names it ("PINHOLE", "OPENCV"); nullopt for
// any other name.
std::optional<Camera::Model> CameraModelFromName(const std::string& name);

// camera.yaml I/O (docs/camera.md). Errors name the file and the key.
Camera ReadCameraYaml(const std::filesystem::path& path);
void WriteCameraYaml(const std::filesystem::path& path, const Camera& camera);

}  // namespace vl
