#pragma once

// Private to the synth library: the inside of vl::synth::Scene, shared by the
// world builder and the renderer.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "groundtruth/synth/world.h"

namespace vl::synth {

// A mip-mapped BGR texture, 8 bits per channel, levels halving in size.
struct Texture {
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> bgr;  // Row-major, 3 bytes per texel.
  };
  std::vector<Level> levels;
  std::size_t bytes() const;
};

// Which appearance a surface belongs to (posters swapped, occluders added).
enum class Content : uint8_t { kAlways, kDefaultOnly, kAlternateOnly };

// A textured rectangle: points origin + a * axis_u + b * axis_v with a in
// [0, size_u], b in [0, size_v]. Texture u runs along axis_u, texture v
// (rows) along axis_v; the texture covers the rectangle exactly.
struct Surface {
  Eigen::Vector3d origin;
  Eigen::Vector3d axis_u;  // Unit.
  Eigen::Vector3d axis_v;  // Unit, orthogonal to axis_u.
  double size_u = 1.0;     // Metres.
  double size_v = 1.0;     // Metres.
  int texture = 0;         // Index into Scene::textures.
  Content content = Content::kAlways;
  float emission = 0.0f;  // Self-lit radiance added to the lit albedo (lamps).
  // Texture repeat period along u and v (metres); 0 stretches the texture
  // over the surface.
  double tile_u = 0.0;
  double tile_v = 0.0;
  Eigen::Vector3d Normal() const { return axis_u.cross(axis_v); }
};

// An axis-aligned box that casts a sun shadow (buildings, poles, the van).
struct ShadowBox {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  Content content = Content::kAlways;
};

// One row of buildings along a street canyon: its facade plane y = `y` and
// the blocks behind it as (x0, x1, height) spans; the analytic sun shadow.
struct CanyonSide {
  double y = 0.0;        // Facade plane, metres.
  double outward = 1.0;  // +1: blocks at y > `y`; -1: at y < `y`.
  std::vector<Eigen::Vector3d>
      spans;  // (x0, x1, height), metres, sorted by x0.
};

// A point light under the ceiling (cafe).
struct PointLight {
  Eigen::Vector3d position;
  double power = 1.0;  // Irradiance at 1 m, relative to the sun's 1.
};

struct Scene {
  std::vector<Surface> surfaces;
  std::vector<std::shared_ptr<const Texture>> textures;
  std::vector<ShadowBox> shadow_boxes;
  std::vector<CanyonSide> canyon;
  std::vector<PointLight> lights;
  bool outdoor = true;    // Sun and sky (street) or ceiling lights (cafe).
  double ambient = 0.35;  // Ambient irradiance relative to the sun.
  double sun = 1.0;       // Direct sun irradiance.
  Eigen::Vector3f sky_top{0.85f, 0.5f, 0.3f};       // Linear BGR.
  Eigen::Vector3f sky_horizon{0.9f, 0.82f, 0.75f};  // Linear BGR.
  std::size_t bytes() const;
};

}  // namespace vl::synth
