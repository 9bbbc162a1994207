#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/base/thread_pool.h"
#include "localizer/geo/geo_point.h"

namespace vl::synth {

// World frame: local ENU metres (x east, y north, z up) about `geo_origin`;
// z = 0 is the ground (street) or floor (cafe).

enum class WorldType { kStreet, kCafe };

// A small high-contrast target for rendering tests: a white disc of radius
// `radius_m` centred on a black square of side 6 * radius_m.
struct TestMarker {
  Eigen::Vector3d position;                // Disc centre, world metres.
  Eigen::Vector3d normal{0.0, -1.0, 0.0};  // Facing direction, unit.
  double radius_m = 0.05;                  // Disc radius, metres.
};

// The aliased street's repeat, metres along the street.
inline constexpr double kAliasPeriodM = 10.0;

struct WorldOptions {
  WorldType type = WorldType::kStreet;
  uint64_t seed = 1;       // Everything procedural derives from it.
  double length_m = 60.0;  // Street length, or cafe room length (metres).
  double texel_m = 0.01;   // Texture resolution at mip level 0 (metres/texel).
  std::vector<TestMarker> markers;  // Extra test targets (normally none).
  // Street only: an aliased street, each side one building front repeated
  // every kAliasPeriodM metres (no posters), so that frames a period apart
  // see the same facades and match wrongly.
  bool aliased = false;
  void Check() const;  // Throws ConfigError.
};

// A named point used by the annotation tools.
struct WorldPoint {
  std::string id;
  Eigen::Vector3d position;  // World metres.
};

// The scene's surfaces, textures and lights; only the renderer looks inside.
struct Scene;

struct World {
  WorldType type = WorldType::kStreet;
  std::string name;     // "street" or "cafe".
  GeoPoint geo_origin;  // WGS84 of the world origin.
  // The walking route on the ground (z = 0), polyline from start to end; the
  // survey and the queries follow it (with offsets).
  std::vector<Eigen::Vector3d> route;
  // Light poles (street; about every 20 m) or other roadside landmarks, in
  // route order: positions of their bases on the ground.
  std::vector<WorldPoint> landmarks;
  // At least 4 identifiable points (door corners and the like).
  std::vector<WorldPoint> control_points;
  std::shared_ptr<const Scene> scene;
};

// Texture synthesis runs on `pool` when given (deterministic either way).
World MakeWorld(const WorldOptions& options, ThreadPool* pool = nullptr);

// Bytes held by the world's textures and surfaces.
std::size_t WorldBytes(const World& world);

// Parses "street" / "cafe"; throws UsageError listing the worlds otherwise.
WorldType ParseWorldType(const std::string& name);

}  // namespace vl::synth
