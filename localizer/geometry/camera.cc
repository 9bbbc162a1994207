#include "localizer/geometry/camera.h"

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Dense>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

constexpr double kMinDepth = 1e-9;

// Distortion of normalised coordinates (DistortNormalized) and its Jacobian
// (central differences: exact enough for Newton's method, whatever the
// model's terms).
Eigen::Vector2d Distort(const Camera& c, const Eigen::Vector2d& xy,
                        Eigen::Matrix2d* jacobian) {
  const auto at = [&c](double x, double y) {
    Eigen::Vector2d d;
    DistortNormalized(c, x, y, &d.x(), &d.y());
    return d;
  };
  if (jacobian != nullptr) {
    constexpr double kStep = 1e-7;
    jacobian->col(0) =
        (at(xy.x() + kStep, xy.y()) - at(xy.x() - kStep, xy.y())) /
        (2.0 * kStep);
    jacobian->col(1) =
        (at(xy.x(), xy.y() + kStep) - at(xy.x(), xy.y() - kStep)) /
        (2.0 * kStep);
  }
  return at(xy.x(), xy.y());
}

std::string Where(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

template <typename T>
T Get(const YAML::Node& root, const std::string& key, const std::string& file) {
  const YAML::Node node = root[key];
  if (!node) throw FileError(file, "missing key '" + key + "'");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw FileError(file,
                    "key '" + key + "'" + Where(node) + " has the wrong type");
  }
}

// The optional keys saying where the intrinsics come from.
void ReadProvenance(const YAML::Node& root, const std::string& file,
                    Camera* c) {
  if (root["rms_px"]) {
    c->rms_px = Get<double>(root, "rms_px", file);
    if (!(c->rms_px >= 0.0) || !std::isfinite(c->rms_px)) {
      throw FileError(file, "key 'rms_px'" + Where(root["rms_px"]) +
                                " must be a finite number >= 0");
    }
  }
  if (root["source"]) {
    c->source = Get<std::string>(root, "source", file);
    if (c->source != "calibration" && c->source != "self-calibration" &&
        c->source != "nominal" && c->source != "dataset") {
      throw FileError(file, "key 'source'" + Where(root["source"]) + ": '" +
                                c->source +
                                "' is not calibration, self-calibration, "
                                "nominal or dataset");
    }
  }
}

// The optional rolling-shutter keys: the read-out time and its direction
// (top to bottom unless said).
void ReadRollingShutter(const YAML::Node& root, const std::string& file,
                        Camera* c) {
  if (root["rolling_shutter_s"]) {
    c->readout_s = Get<double>(root, "rolling_shutter_s", file);
    if (!IsReadoutTime(c->readout_s)) {
      throw FileError(file, "key 'rolling_shutter_s'" +
                                Where(root["rolling_shutter_s"]) +
                                " must be in [0, 1) seconds");
    }
  }
  if (root["rolling_shutter_direction"]) {
    const std::string name =
        Get<std::string>(root, "rolling_shutter_direction", file);
    const auto readout = ReadoutFromName(name);
    if (!readout) {
      throw FileError(file, "key 'rolling_shutter_direction'" +
                                Where(root["rolling_shutter_direction"]) +
                                ": '" + name +
                                "' is not top-to-bottom, bottom-to-top, "
                                "left-to-right or right-to-left");
    }
    c->readout = *readout;
  }
}

}  // namespace

Camera Camera::Pinhole(int width, int height, double fx, double fy, double cx,
                       double cy) {
  Camera c;
  c.model = Model::kPinhole;
  c.width = width;
  c.height = height;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  return c;
}

bool Camera::IsValid(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (width <= 0 || height <= 0) {
    return fail("image size " + std::to_string(width) + "x" +
                std::to_string(height) + " is not positive");
  }
  for (double v :
       {fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6, rms_px, readout_s}) {
    if (!std::isfinite(v)) return fail("a parameter is not finite");
  }
  if (fx <= 0.0 || fy <= 0.0) return fail("focal lengths must be positive");
  if (!IsReadoutTime(readout_s)) {
    return fail("rolling shutter read-out must be in [0, 1) s");
  }
  if (cx < -0.5 || cx > width - 0.5 || cy < -0.5 || cy > height - 0.5) {
    return fail("principal point lies outside the image");
  }
  return true;
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

std::optional<Eigen::Vector2d> Camera::Project(
    const Eigen::Vector3d& p_cam) const {
  if (!(p_cam.z() > kMinDepth)) return std::nullopt;
  return ImageFromNormalized(p_cam.head<2>() / p_cam.z());
}

Eigen::Vector2d Camera::ImageFromNormalized(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d d = HasDistortion() ? Distort(*this, xy, nullptr) : xy;
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

Eigen::Vector2d Camera::NormalizedFromImage(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d target((uv.x() - cx) / fx, (uv.y() - cy) / fy);
  if (!HasDistortion()) return target;
  // Newton's method on Distort(xy) = target, from the distorted point.
  Eigen::Vector2d xy = target;
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Matrix2d jacobian;
    const Eigen::Vector2d residual = Distort(*this, xy, &jacobian) - target;
    if (residual.norm() < 1e-12) break;
    const Eigen::Vector2d step = jacobian.partialPivLu().solve(residual);
    if (!step.allFinite()) break;
    xy -= step;
    if (step.norm() < 1e-14) break;
  }
  return xy;
}

Eigen::Vector3d Camera::Unproject(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xy = NormalizedFromImage(uv);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

Eigen::Vector2d Camera::UndistortPoint(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xy = NormalizedFromImage(uv);
  return Eigen::Vector2d(fx * xy.x() + cx, fy * xy.y() + cy);
}

bool Camera::InImage(const Eigen::Vector2d& uv, double margin) const {
  return uv.x() >= -0.5 + margin && uv.y() >= -0.5 + margin &&
         uv.x() <= width - 0.5 - margin && uv.y() <= height - 0.5 - margin;
}

Camera Camera::Scaled(double factor) const {
  Camera c = *this;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  c.fx = fx * factor;
  c.fy = fy * factor;
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  return c;
}

Camera Camera::RotatedClockwise(int degrees) const {
  CheckOption(degrees % 90 == 0, "camera: rotation of " +
                                     std::to_string(degrees) +
                                     " degrees is not a multiple of 90");
  Camera c = *this;
  for (int turn = 0; turn < ((degrees / 90) % 4 + 4) % 4; ++turn) {
    // Upright pixel (u', v') = (h - 1 - v, u): x' = -y and y' = x in camera
    // axes, which maps the tangential terms as p1' = p2, p2' = -p1.
    const Camera s = c;
    c.width = s.height;
    c.height = s.width;
    c.fx = s.fy;
    c.fy = s.fx;
    c.cx = s.height - 1 - s.cy;
    c.cy = s.cx;
    c.p1 = s.p2;
    c.p2 = -s.p1;
    // The enum lists the directions in clockwise order.
    c.readout = static_cast<Readout>((static_cast<int>(s.readout) + 1) % 4);
  }
  return c;
}

double Camera::ReadoutOffset(const Eigen::Vector2d& uv) const {
  if (readout_s == 0.0) return 0.0;
  // Fraction of the sweep done at the pixel's row (or column), as vl-synth's
  // row bands: the middle of row v is (v + 0.5) / height of the way down.
  double along = 0.0;
  switch (readout) {
    case Readout::kTopToBottom:
      along = (uv.y() + 0.5) / height;
      break;
    case Readout::kBottomToTop:
      along = 1.0 - (uv.y() + 0.5) / height;
      break;
    case Readout::kLeftToRight:
      along = (uv.x() + 0.5) / width;
      break;
    case Readout::kRightToLeft:
      along = 1.0 - (uv.x() + 0.5) / width;
      break;
  }
  return readout_s * (along - 0.5);
}

std::string ReadoutName(Camera::Readout readout) {
  switch (readout) {
    case Camera::Readout::kRightToLeft:
      return "right-to-left";
    case Camera::Readout::kBottomToTop:
      return "bottom-to-top";
    case Camera::Readout::kLeftToRight:
      return "left-to-right";
    case Camera::Readout::kTopToBottom:
      break;
  }
  return "top-to-bottom";
}

Camera::Readout ReadoutTurnedClockwise(int degrees) {
  CheckOption(degrees % 90 == 0, "camera: rotation of " +
                                     std::to_string(degrees) +
                                     " degrees is not a multiple of 90");
  return static_cast<Camera::Readout>(((degrees / 90) % 4 + 4) % 4);
}

std::optional<Camera::Readout> ReadoutFromName(const std::string& name) {
  for (int i = 0; i < 4; ++i) {
    const auto readout = static_cast<Camera::Readout>(i);
    if (name == ReadoutName(readout)) return readout;
  }
  return std::nullopt;
}

bool Camera::HasDistortion() const {
  if (model == Model::kFisheye) {
    return k1 != 0.0 || k2 != 0.0 || k3 != 0.0 || k4 != 0.0;
  }
  return model == Model::kOpenCV &&
         (k1 != 0.0 || k2 != 0.0 || k3 != 0.0 || p1 != 0.0 || p2 != 0.0 ||
          HasRationalTerms());
}

std::vector<double> Camera::DistortionCoefficients() const {
  if (model == Model::kFisheye) return {k1, k2, k3, k4};
  if (model != Model::kOpenCV) return {};
  std::vector<double> d = {k1, k2, p1, p2, k3};
  if (HasRationalTerms()) d.insert(d.end(), {k4, k5, k6});
  return d;
}

std::string Camera::ModelName() const {
  switch (model) {
    case Model::kOpenCV:
      return "OPENCV";
    case Model::kFisheye:
      return "OPENCV_FISHEYE";
    case Model::kPinhole:
      break;
  }
  return "PINHOLE";
}

std::optional<Camera::Model> CameraModelFromName(const std::string& name) {
  if (name == "PINHOLE") return Camera::Model::kPinhole;
  if (name == "OPENCV") return Camera::Model::kOpenCV;
  if (name == "OPENCV_FISHEYE") return Camera::Model::kFisheye;
  return std::nullopt;
}

std::string CameraJson(const Camera& c) {
  nlohmann::json j = {{"model", c.ModelName()},
                      {"width", c.width},
                      {"height", c.height},
                      {"fx", c.fx},
                      {"fy", c.fy},
                      {"cx", c.cx},
                      {"cy", c.cy},
                      {"source", c.source}};
  if (c.model == Camera::Model::kOpenCV) {
    j.update(
        {{"k1", c.k1}, {"k2", c.k2}, {"p1", c.p1}, {"p2", c.p2}, {"k3", c.k3}});
    if (c.HasRationalTerms())
      j.update({{"k4", c.k4}, {"k5", c.k5}, {"k6", c.k6}});
  } else if (c.model == Camera::Model::kFisheye) {
    j.update({{"k1", c.k1}, {"k2", c.k2}, {"k3", c.k3}, {"k4", c.k4}});
  }
  j["rms_px"] = c.rms_px;
  if (c.readout_s > 0.0) {
    j.update({{"rolling_shutter_s", c.readout_s},
              {"rolling_shutter_direction", ReadoutName(c.readout)}});
  }
  return j.dump();
}

Camera ReadCameraYaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::Load(ReadFile(path));
  } catch (const YAML::Exception& e) {
    throw FileError(file, "not valid YAML: " + e.msg + " (line " +
                              std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap())
    throw FileError(file, "expected a map of camera parameters");
  Camera c;
  const std::string model = Get<std::string>(root, "model", file);
  if (const auto parsed = CameraModelFromName(model)) {
    c.model = *parsed;
  } else {
    throw FileError(file, "key 'model'" + Where(root["model"]) +
                              ": unknown model '" + model +
                              "' (PINHOLE, OPENCV or OPENCV_FISHEYE)");
  }
  std::set<std::string> known = {"model",
                                 "width",
                                 "height",
                                 "fx",
                                 "fy",
                                 "cx",
                                 "cy",
                                 "rms_px",
                                 "source",
                                 "rolling_shutter_s",
                                 "rolling_shutter_direction"};
  c.width = Get<int>(root, "width", file);
  c.height = Get<int>(root, "height", file);
  c.fx = Get<double>(root, "fx", file);
  c.fy = Get<double>(root, "fy", file);
  c.cx = Get<double>(root, "cx", file);
  c.cy = Get<double>(root, "cy", file);
  if (c.model == Camera::Model::kOpenCV) {
    known.insert({"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"});
    c.k1 = Get<double>(root, "k1", file);
    c.k2 = Get<double>(root, "k2", file);
    c.p1 = Get<double>(root, "p1", file);
    c.p2 = Get<double>(root, "p2", file);
    if (root["k3"]) c.k3 = Get<double>(root, "k3", file);
    if (root["k4"]) c.k4 = Get<double>(root, "k4", file);
    if (root["k5"]) c.k5 = Get<double>(root, "k5", file);
    if (root["k6"]) c.k6 = Get<double>(root, "k6", file);
  } else if (c.model == Camera::Model::kFisheye) {
    known.insert({"k1", "k2", "k3", "k4"});
    c.k1 = Get<double>(root, "k1", file);
    c.k2 = Get<double>(root, "k2", file);
    c.k3 = Get<double>(root, "k3", file);
    c.k4 = Get<double>(root, "k4", file);
  }
  ReadProvenance(root, file, &c);
  ReadRollingShutter(root, file, &c);
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (known.count(key) == 0) {
      throw FileError(file, "unknown key '" + key + "'" + Where(entry.first) +
                                " for model " + model);
    }
  }
  std::string why;
  if (!c.IsValid(&why)) throw FileError(file, "invalid camera: " + why);
  return c;
}

void WriteCameraYaml(const std::filesystem::path& path, const Camera& camera) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "model" << YAML::Value << camera.ModelName();
  out << YAML::Key << "width" << YAML::Value << camera.width;
  out << YAML::Key << "height" << YAML::Value << camera.height;
  out << YAML::Key << "fx" << YAML::Value << camera.fx;
  out << YAML::Key << "fy" << YAML::Value << camera.fy;
  out << YAML::Key << "cx" << YAML::Value << camera.cx;
  out << YAML::Key << "cy" << YAML::Value << camera.cy;
  if (camera.model == Camera::Model::kOpenCV) {
    out << YAML::Key << "k1" << YAML::Value << camera.k1;
    out << YAML::Key << "k2" << YAML::Value << camera.k2;
    out << YAML::Key << "p1" << YAML::Value << camera.p1;
    out << YAML::Key << "p2" << YAML::Value << camera.p2;
    out << YAML::Key << "k3" << YAML::Value << camera.k3;
    if (camera.HasRationalTerms()) {
      out << YAML::Key << "k4" << YAML::Value << camera.k4;
      out << YAML::Key << "k5" << YAML::Value << camera.k5;
      out << YAML::Key << "k6" << YAML::Value << camera.k6;
    }
  } else if (camera.model == Camera::Model::kFisheye) {
    out << YAML::Key << "k1" << YAML::Value << camera.k1;
    out << YAML::Key << "k2" << YAML::Value << camera.k2;
    out << YAML::Key << "k3" << YAML::Value << camera.k3;
    out << YAML::Key << "k4" << YAML::Value << camera.k4;
  }
  if (camera.rms_px > 0.0)
    out << YAML::Key << "rms_px" << YAML::Value << camera.rms_px;
  if (!camera.source.empty())
    out << YAML::Key << "source" << YAML::Value << camera.source;
  if (camera.readout_s > 0.0) {
    out << YAML::Key << "rolling_shutter_s" << YAML::Value << camera.readout_s;
    out << YAML::Key << "rolling_shutter_direction" << YAML::Value
        << ReadoutName(camera.readout);
  }
  out << YAML::EndMap;
  WriteFileAtomic(path, std::string(out.c_str()) + "\n");
}

}  // namespace vl
