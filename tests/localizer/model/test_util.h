#pragma once

#include <random>

#include "localizer/model/model.h"

namespace vl::testing {

// A small model with every field set, from a seeded generator.
inline Model MakeRandomModel(int points, int descriptors_per_point,
                             unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  std::uniform_int_distribution<int> byte(0, 255);
  Model m;
  m.camera = Camera{};
  m.camera.width = 640;
  m.camera.height = 480;
  m.camera.fx = m.camera.fy = 500.0;
  m.camera.cx = 319.5;
  m.camera.cy = 239.5;
  m.camera.model = Camera::Model::kOpenCV;
  m.camera.k1 = -0.1;
  m.camera.k4 = 0.02;
  m.camera.source = "self-calibration";
  m.camera.rms_px = 0.4;
  for (int i = 0; i < points; ++i) {
    m.points.emplace_back(coord(rng), coord(rng), coord(rng));
    m.observations.push_back(2 + i % 7);
  }
  m.descriptors.resize(points * descriptors_per_point, kDescriptorDim);
  for (int r = 0; r < m.descriptors.rows(); ++r) {
    for (int d = 0; d < kDescriptorDim; ++d) m.descriptors(r, d) = byte(rng);
    m.descriptor_point.push_back(r / descriptors_per_point);
  }
  m.world_from_model = Sim3d(
      2.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(1, 2, 3));
  m.geo_origin = GeoPoint{41.8708, -87.6505, 181.0};
  m.locations.push_back(NamedLocation{7, "entrance", Eigen::Vector3d(1, 2, 0)});
  m.frames.push_back(ModelFrame{
      10, 1.0,
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 1))});
  m.provenance = {"vl-build test", "synthetic", "2026-01-01T00:00:00Z",
                  R"({"min_frames": 3})"};
  return m;
}

}  // namespace vl::testing
