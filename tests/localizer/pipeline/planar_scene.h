#pragma once

// A self-contained synthetic scene for pipeline tests: a textured plane seen
// by a reference camera (the "survey"), whose SIFT keypoints back-projected
// onto the plane make a model; query frames are exact homographies of the
// reference image for known camera poses.

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/opencv_interop.h"
#include "localizer/dataset/frame_source.h"
#include "localizer/features/sift.h"
#include "localizer/model/model.h"
#include "tests/localizer/tracking/synthetic_texture.h"

namespace vl::testing {

struct PlanarScene {
  Camera camera = Camera::Pinhole(640, 480, 500, 500, 319.5, 239.5);
  double depth_m = 10.0;  // Plane z = depth in the world (= reference camera).
  cv::Mat reference;      // Reference image (grey).
  Model model;
  std::vector<Rigid3d> world_from_cam;  // Query poses.
  double fps = 10.0;

  // The query image at world_from_cam[i].
  Image Render(int i) const {
    const Rigid3d cam_from_world = world_from_cam[i].Inverse();
    const Eigen::Matrix3d k = camera.K();
    // Plane n.X = d (n = z, d = depth) in world = reference camera coordinates.
    const Eigen::Matrix3d h =
        k *
        (cam_from_world.RotationMatrix() +
         cam_from_world.translation * Eigen::Vector3d::UnitZ().transpose() /
             depth_m) *
        k.inverse();
    cv::Mat hm;
    cv::eigen2cv(h, hm);
    cv::Mat out;
    cv::warpPerspective(reference, out, hm, reference.size(), cv::INTER_LINEAR,
                        cv::BORDER_REFLECT);
    return ToImage(out);
  }
};

inline cv::Mat SceneTexture(int width, int height, int seed) {
  return TexturedImage(width, height, seed, {1.0, 3.0, 8.0});
}

// `frames` query poses drifting sideways and turning slightly; the model's
// points are stored in a model frame related to the world by a Sim3.
inline PlanarScene MakePlanarScene(int frames, int seed = 1) {
  PlanarScene scene;
  scene.reference = SceneTexture(scene.camera.width, scene.camera.height, seed);
  SiftOptions sift;
  sift.max_features = 1500;
  const FrameFeatures features = ExtractSift(ToImage(scene.reference), sift);
  const Sim3d world_from_model(2.0,
                               Eigen::Quaterniond(Eigen::AngleAxisd(
                                   0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                               Eigen::Vector3d(5, -3, 1));
  const Sim3d model_from_world = world_from_model.Inverse();
  Model& model = scene.model;
  model.camera = scene.camera;
  model.world_from_model = world_from_model;
  model.descriptors = features.descriptors;
  for (std::size_t i = 0; i < features.keypoints.size(); ++i) {
    const Eigen::Vector2d uv = features.keypoints[i].xy.cast<double>();
    const Eigen::Vector3d world(
        (uv.x() - scene.camera.cx) / scene.camera.fx * scene.depth_m,
        (uv.y() - scene.camera.cy) / scene.camera.fy * scene.depth_m,
        scene.depth_m);
    model.points.push_back(model_from_world * world);
    model.observations.push_back(3);
    model.descriptor_point.push_back(static_cast<uint32_t>(i));
  }
  model.locations.push_back({0, "left", Eigen::Vector3d(-5, 0, 0)});
  model.locations.push_back({1, "right", Eigen::Vector3d(5, 0, 0)});
  for (int i = 0; i < frames; ++i) {
    const double s = static_cast<double>(i);
    const Eigen::Quaterniond r(
        Eigen::AngleAxisd(0.004 * s, Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(0.002 * s, Eigen::Vector3d::UnitX()));
    scene.world_from_cam.push_back(
        Rigid3d(r, Eigen::Vector3d(0.06 * s, -0.02 * s, 0.05 * s)));
  }
  return scene;
}

// Frames rendered on demand, as a FrameSource.
class PlanarSource : public FrameSource {
 public:
  // `before_frame(i)`, if set, runs before frame i is rendered (tests use it
  // to hold the reader back).
  explicit PlanarSource(const PlanarScene& scene,
                        std::function<void(int)> before_frame = nullptr)
      : scene_(scene), before_frame_(std::move(before_frame)) {}
  std::optional<Frame> Next() override {
    if (next_ >= frame_count()) return std::nullopt;
    if (before_frame_) before_frame_(next_);
    Frame frame;
    frame.index = next_;
    frame.timestamp = next_ / scene_.fps;
    frame.image = scene_.Render(next_);
    ++next_;
    return frame;
  }
  void Seek(int index) override { next_ = index; }
  int frame_count() const override {
    return static_cast<int>(scene_.world_from_cam.size());
  }
  double fps() const override { return scene_.fps; }
  int width() const override { return scene_.camera.width; }
  int height() const override { return scene_.camera.height; }
  const std::string& name() const override { return name_; }

 private:
  const PlanarScene& scene_;
  std::function<void(int)> before_frame_;
  int next_ = 0;
  std::string name_ = "planar-scene";
};

}  // namespace vl::testing
