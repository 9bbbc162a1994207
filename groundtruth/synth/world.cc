#include "groundtruth/synth/world.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>
#include <opencv2/core.hpp>

#include "groundtruth/synth/scene.h"
#include "groundtruth/synth/textures.h"
#include "localizer/base/error.h"

namespace vl::synth {
namespace {

using Eigen::Vector3d;
using tex::Rng;
using tex::Uniform;
using tex::UniformInt;

uint64_t Mix(uint64_t a, uint64_t b) {
  uint64_t z = a + 0x9e3779b97f4a7c15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

const Vector3d kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

// Collects surfaces and texture jobs; textures are painted at the end, each
// from its own seed, so the result does not depend on the thread count.
class Builder {
 public:
  Builder(uint64_t seed, double texel_m) : seed_(seed), texel_m_(texel_m) {}

  double tpm() const { return 1.0 / texel_m_; }
  int Texels(double metres) const {
    return std::max(2, static_cast<int>(std::lround(metres / texel_m_)));
  }

  using Painter = std::function<cv::Mat(Rng&)>;
  int AddTexture(Painter painter) {
    painters_.push_back(std::move(painter));
    return static_cast<int>(painters_.size()) - 1;
  }

  void AddQuad(const Vector3d& origin, const Vector3d& u, const Vector3d& v,
               double size_u, double size_v, int texture,
               Content content = Content::kAlways, float emission = 0.0f,
               double tile_m = 0.0) {
    Surface s;
    s.origin = origin;
    s.axis_u = u.normalized();
    s.axis_v = v.normalized();
    s.size_u = size_u;
    s.size_v = size_v;
    s.texture = texture;
    s.content = content;
    s.emission = emission;
    s.tile_u = tile_m;
    s.tile_v = tile_m;
    scene_.surfaces.push_back(s);
  }

  // The five visible faces of a box (no bottom), each face textured by
  // `texture` (one texture stretched per face) or by `front` for the face at
  // min y when given.
  void AddBox(const Vector3d& lo, const Vector3d& hi, int texture,
              Content content, int front = -1, bool casts_shadow = false,
              double tile_m = 0.0) {
    const Vector3d d = hi - lo;
    if (front >= 0) {
      AddQuad({lo.x(), lo.y(), hi.z()}, kX, -kZ, d.x(), d.z(), front, content);
    } else {
      AddQuad({lo.x(), lo.y(), hi.z()}, kX, -kZ, d.x(), d.z(), texture, content,
              0.0f, tile_m);
    }
    AddQuad({hi.x(), hi.y(), hi.z()}, -kX, -kZ, d.x(), d.z(), texture, content,
            0.0f, tile_m);
    AddQuad({lo.x(), hi.y(), hi.z()}, -kY, -kZ, d.y(), d.z(), texture, content,
            0.0f, tile_m);
    AddQuad({hi.x(), lo.y(), hi.z()}, kY, -kZ, d.y(), d.z(), texture, content,
            0.0f, tile_m);
    AddQuad({lo.x(), hi.y(), hi.z()}, kX, -kY, d.x(), d.y(), texture, content,
            0.0f, tile_m);
    if (casts_shadow) scene_.shadow_boxes.push_back({lo, hi, content});
  }

  // A poster slightly in front of a wall; with `swap`, a different poster
  // replaces it under the alternate appearance.
  void AddPoster(const Vector3d& origin, const Vector3d& u, const Vector3d& v,
                 double w, double h, bool swap) {
    const int tw = Texels(w), th = Texels(h);
    const int a =
        AddTexture([tw, th](Rng& rng) { return tex::Poster(tw, th, rng); });
    AddQuad(origin, u, v, w, h, a,
            swap ? Content::kDefaultOnly : Content::kAlways);
    if (swap) {
      const int b =
          AddTexture([tw, th](Rng& rng) { return tex::Poster(tw, th, rng); });
      AddQuad(origin, u, v, w, h, b, Content::kAlternateOnly);
    }
  }

  void AddMarkers(const std::vector<TestMarker>& markers) {
    for (const TestMarker& m : markers) {
      const Vector3d n = m.normal.normalized();
      const Vector3d ref = std::abs(n.z()) < 0.9 ? kZ : kX;
      const Vector3d u = ref.cross(n).normalized();
      const Vector3d v = n.cross(u);
      const double half = 3.0 * m.radius_m;
      const int t = AddTexture([](Rng&) { return tex::Marker(96); });
      AddQuad(m.position - half * u - half * v, u, v, 2 * half, 2 * half, t);
    }
  }

  Scene& scene() { return scene_; }

  std::shared_ptr<const Scene> Finish(ThreadPool* pool) {
    std::vector<std::shared_ptr<const Texture>> textures(painters_.size());
    auto paint = [&](std::size_t i) {
      Rng rng(Mix(seed_, 1000 + i));
      textures[i] =
          std::make_shared<const Texture>(tex::MakeTexture(painters_[i](rng)));
    };
    if (pool != nullptr) {
      pool->ParallelFor(0, painters_.size(), paint);
    } else {
      for (std::size_t i = 0; i < painters_.size(); ++i) paint(i);
    }
    scene_.textures = std::move(textures);
    return std::make_shared<const Scene>(std::move(scene_));
  }

 private:
  uint64_t seed_;
  double texel_m_;
  Scene scene_;
  std::vector<Painter> painters_;
};

constexpr double kRoadHalf = 3.5;   // Road half width, metres.
constexpr double kFacadeY = 6.5;    // Road plus a 3 m sidewalk.
constexpr double kBlockDepth = 12;  // Depth of the building blocks, metres.
constexpr double kRouteY = -5.0;    // The route on the south sidewalk.
constexpr double kPoleY = -3.85;    // Light poles at the south curb.

void AddStreetGround(double x_begin, double x_end, Builder* b) {
  const double tpm = b->tpm();
  const int w = b->Texels(x_end - x_begin);
  const int road =
      b->AddTexture([w, h = b->Texels(2 * kRoadHalf), tpm](Rng& r) {
        return tex::Asphalt(w, h, tpm, r);
      });
  b->AddQuad({x_begin, kRoadHalf, 0}, kX, -kY, x_end - x_begin, 2 * kRoadHalf,
             road);
  const double walk = kFacadeY - kRoadHalf;
  for (int side : {1, -1}) {
    const int t = b->AddTexture([w, h = b->Texels(walk), tpm, side](Rng& r) {
      return tex::Sidewalk(w, h, tpm, side < 0, r);
    });
    b->AddQuad({x_begin, side > 0 ? kFacadeY : -kRoadHalf, 0}, kX, -kY,
               x_end - x_begin, walk, t);
  }
}

// A building front's door: the facade's top corner nearest the street's
// start, its axis along the street, its height, and the door along it.
struct Door {
  Vector3d origin;
  Vector3d u;
  double h = 0.0;
  double a = 0.0, w = 0.0, door_h = 0.0;  // Metres.
};

// The door's four corners as control points, for the first twelve corners
// of doors on the street (`on_street`).
void AddDoorControlPoints(const Door& d, bool on_street, int* door_count,
                          World* world) {
  if (!on_street || *door_count >= 12) return;
  const std::string id = "door" + std::to_string(*door_count / 4 + 1);
  auto at = [&](double a, double z) {
    return Vector3d(d.origin + a * d.u + Vector3d(0, 0, z - d.h));
  };
  world->control_points.push_back({id + "_bl", at(d.a, 0.0)});
  world->control_points.push_back({id + "_br", at(d.a + d.w, 0.0)});
  world->control_points.push_back({id + "_tl", at(d.a, d.door_h)});
  world->control_points.push_back({id + "_tr", at(d.a + d.w, d.door_h)});
  *door_count += 4;
}

// One building front of a street side: its facade, the four corners of its
// door as control points (the first twelve along the route), posters beside
// the door and the exposed side wall where the roof height steps.
struct StreetBuilding {
  int side = 1;  // +1 north, -1 south.
  double x = 0.0, w = 0.0, h = 0.0, previous_h = 0.0;
  bool brick = false;
  bool first = false;  // The first building of its side.
};

void AddStreetBuilding(const StreetBuilding& bldg, double length, Rng& rng,
                       int* door_count, World* world, Builder* b) {
  const double tpm = b->tpm();
  const int side = bldg.side;
  const double x = bldg.x, w = bldg.w, h = bldg.h;
  const double door_w = Uniform(rng, 1.0, 1.4), door_h = Uniform(rng, 2.2, 2.6);
  const double door_a = Uniform(rng, 0.6, std::max(0.7, w - door_w - 0.6));
  const int tw = b->Texels(w), th = b->Texels(h);
  const cv::Rect door(b->Texels(door_a), th - b->Texels(door_h),
                      b->Texels(door_w), b->Texels(door_h));
  const int t = b->AddTexture([tw, th, tpm, brick = bldg.brick, door](Rng& r) {
    return tex::Facade(tw, th, tpm, brick, door, r);
  });
  const Vector3d u = side > 0 ? kX : -kX;
  const Vector3d origin(side > 0 ? x : x + w, side * kFacadeY, h);
  b->AddQuad(origin, u, -kZ, w, h, t);
  AddDoorControlPoints({origin, u, h, door_a, door_w, door_h},
                       x + w > 0 && x < length, door_count, world);
  // Posters beside the door on the ground floor.
  const Vector3d toward_street(0, -side * 0.015, 0);
  for (double a = 0.4; a + 1.0 < w - 0.3; a += Uniform(rng, 2.5, 5.0)) {
    if (a + 1.0 > door_a - 0.2 && a < door_a + door_w + 0.2) continue;
    if (bldg.brick && UniformInt(rng, 0, 2) != 0) continue;
    const double pw = Uniform(rng, 0.5, 0.9), ph = pw * Uniform(rng, 1.3, 1.5);
    const double z_top = Uniform(rng, 1.9, 2.5);
    b->AddPoster(origin + a * u + Vector3d(0, 0, z_top - h) + toward_street, u,
                 -kZ, pw, ph, UniformInt(rng, 0, 1) == 0);
  }
  // The exposed side of the taller neighbour where heights step.
  if (!bldg.first && std::abs(h - bldg.previous_h) > 0.05) {
    const double top = std::max(h, bldg.previous_h),
                 bottom = std::min(h, bldg.previous_h);
    const int st = b->AddTexture([tw = b->Texels(kBlockDepth),
                                  th = b->Texels(top - bottom), tpm](Rng& r) {
      return tex::Plaster(tw, th, tpm, tex::RandomColor(r, 120, 200), r);
    });
    b->AddQuad({x, side * kFacadeY, top}, side * kY, -kZ, kBlockDepth,
               top - bottom, st);
  }
}

// Building fronts on both sides; one repetitive brick block on the north
// side mid-street.
void AddStreetFacades(double x_begin, double x_end, double length, Rng& rng,
                      World* world, Builder* b) {
  int door_count = 0;
  for (int side : {1, -1}) {
    CanyonSide canyon;
    canyon.y = side * kFacadeY;
    canyon.outward = side;
    StreetBuilding bldg;
    bldg.side = side;
    bldg.x = x_begin;
    while (bldg.x < x_end - 1e-6) {
      const double x = bldg.x;
      bldg.w = std::min(Uniform(rng, 8.0, 15.0), x_end - x);
      if (x_end - x - bldg.w < 5.0) bldg.w = x_end - x;
      bldg.h = Uniform(rng, 8.0, 15.0);
      bldg.brick = side > 0 && x <= 0.5 * length && x + bldg.w > 0.5 * length;
      bldg.first = !(x > x_begin);
      AddStreetBuilding(bldg, length, rng, &door_count, world, b);
      canyon.spans.emplace_back(x, x + bldg.w, bldg.h);
      bldg.previous_h = bldg.h;
      bldg.x = x + bldg.w;
    }
    b->scene().canyon.push_back(canyon);
  }
}

// The aliased street's fronts: on each side one building (its facade
// texture drawn once) repeated every kAliasPeriodM metres at one height, no
// posters; the first twelve door corners are control points as on the
// street.
void AddAliasedFacades(double x_begin, double x_end, double length, Rng& rng,
                       World* world, Builder* b) {
  const double tpm = b->tpm();
  const double w = kAliasPeriodM;
  int door_count = 0;
  for (int side : {1, -1}) {
    CanyonSide canyon;
    canyon.y = side * kFacadeY;
    canyon.outward = side;
    const double h = Uniform(rng, 9.0, 13.0);
    const double door_w = Uniform(rng, 1.0, 1.4),
                 door_h = Uniform(rng, 2.2, 2.6);
    const double door_a = Uniform(rng, 0.6, w - door_w - 0.6);
    const int tw = b->Texels(w), th = b->Texels(h);
    const cv::Rect door(b->Texels(door_a), th - b->Texels(door_h),
                        b->Texels(door_w), b->Texels(door_h));
    const int t = b->AddTexture([tw, th, tpm, brick = side > 0, door](Rng& r) {
      return tex::Facade(tw, th, tpm, brick, door, r);
    });
    const Vector3d u = side > 0 ? kX : -kX;
    // Whole periods: the last front may reach past the end wall, unseen.
    for (double x = x_begin; x < x_end - 1e-6; x += w) {
      const Vector3d origin(side > 0 ? x : x + w, side * kFacadeY, h);
      b->AddQuad(origin, u, -kZ, w, h, t);
      AddDoorControlPoints({origin, u, h, door_a, door_w, door_h},
                           x + w > 0 && x < length, &door_count, world);
      canyon.spans.emplace_back(x, x + w, h);
    }
    b->scene().canyon.push_back(canyon);
  }
}

// End walls closing the canyon.
void AddStreetEndWalls(double x_begin, double x_end, Builder* b) {
  const double tpm = b->tpm();
  for (int end : {0, 1}) {
    const double h = 13.0, w = 2 * kFacadeY;
    const int tw = b->Texels(w), th = b->Texels(h);
    const cv::Rect door(b->Texels(5.8), th - b->Texels(2.4), b->Texels(1.4),
                        b->Texels(2.4));
    const int t = b->AddTexture([tw, th, tpm, door](Rng& r) {
      return tex::Facade(tw, th, tpm, false, door, r);
    });
    if (end == 0) {
      b->AddQuad({x_begin, -kFacadeY, h}, kY, -kZ, w, h, t);
    } else {
      b->AddQuad({x_end, kFacadeY, h}, -kY, -kZ, w, h, t);
    }
  }
}

// Light poles every 20 m at the south curb, with an arm over the road; they
// are the street's landmarks.
void AddLightPoles(double length, World* world, Builder* b) {
  const double tpm = b->tpm();
  int pole = 0;
  for (double px = 10.0; px < length; px += 20.0) {
    const int metal =
        b->AddTexture([tw = b->Texels(0.18), th = b->Texels(6.5), tpm](Rng& r) {
          return tex::Metal(tw, th, tpm, r);
        });
    const int arm =
        b->AddTexture([tw = b->Texels(1.6), th = b->Texels(0.15), tpm](Rng& r) {
          return tex::Metal(tw, th, tpm, r);
        });
    b->AddBox({px - 0.09, kPoleY - 0.09, 0.0}, {px + 0.09, kPoleY + 0.09, 6.5},
              metal, Content::kAlways, -1, true);
    b->AddBox({px - 0.05, kPoleY, 6.3}, {px + 0.05, kPoleY + 1.6, 6.45}, arm,
              Content::kAlways, -1, true);
    b->AddBox({px - 0.2, kPoleY + 1.3, 6.15}, {px + 0.2, kPoleY + 1.7, 6.3},
              arm, Content::kAlways, -1, true);
    world->landmarks.push_back(
        {"pole" + std::to_string(++pole), {px, kPoleY, 0.0}});
  }
}

// Alternate content: a parked van and a sandwich board.
void AddStreetAlternates(double length, Builder* b) {
  const double tpm = b->tpm();
  const double vx = 0.45 * length;
  const int side_t =
      b->AddTexture([tw = b->Texels(5.0), th = b->Texels(2.15), tpm](Rng& r) {
        return tex::VanSide(tw, th, tpm, r);
      });
  const int body =
      b->AddTexture([tw = b->Texels(2.0), th = b->Texels(2.0), tpm](Rng& r) {
        return tex::Plaster(tw, th, tpm, cv::Scalar(225, 225, 225), r);
      });
  b->AddBox({vx, -3.2, 0.35}, {vx + 5.0, -1.2, 2.5}, body,
            Content::kAlternateOnly, side_t, true);
  const int board =
      b->AddTexture([tw = b->Texels(0.6), th = b->Texels(1.0)](Rng& r) {
        return tex::Poster(tw, th, r);
      });
  b->AddQuad({0.3 * length, -5.7, 1.05}, -kY, -kZ, 0.6, 1.0, board,
             Content::kAlternateOnly);
}

void BuildStreet(const WorldOptions& options, World* world, Builder* b) {
  Rng rng(Mix(options.seed, 1));
  const double length = options.length_m;
  const double x_begin = -8.0, x_end = length + 8.0;
  Scene& scene = b->scene();
  scene.outdoor = true;
  scene.ambient = 0.45;
  scene.sun = 1.0;

  AddStreetGround(x_begin, x_end, b);
  if (options.aliased) {
    AddAliasedFacades(x_begin, x_end, length, rng, world, b);
  } else {
    AddStreetFacades(x_begin, x_end, length, rng, world, b);
  }
  AddStreetEndWalls(x_begin, x_end, b);
  AddLightPoles(length, world, b);
  AddStreetAlternates(length, b);

  for (double x = 1.0; x < length - 1.0 + 1e-9; x += 5.0) {
    world->route.emplace_back(std::min(x, length - 1.0), kRouteY, 0.0);
  }
  if (world->route.back().x() < length - 1.0 - 1e-9) {
    world->route.emplace_back(length - 1.0, kRouteY, 0.0);
  }
  world->geo_origin = {41.8708, -87.6505, 181.0};
}

// The cafe's room: its size, and the counter along the north wall.
struct CafeRoom {
  double length = 0.0;          // Metres, along x.
  double half_w = 4.0;          // Metres, half the width along y.
  double height = 3.0;          // Metres.
  double cx0 = 0.0, cx1 = 0.0;  // The counter's extent along x, metres.
  int wood = -1;                // The furniture's wood texture.
};

// Floor, ceiling and walls; the entrance door in the west wall, its corners
// control points.
void AddCafeShell(const CafeRoom& room, World* world, Builder* b) {
  const double length = room.length, half_w = room.half_w, height = room.height;
  const double tpm = b->tpm();
  const int floor_t = b->AddTexture(
      [w = b->Texels(length), h = b->Texels(2 * half_w), tpm](Rng& r) {
        return tex::WoodPlanks(w, h, tpm, 0.14, true, r);
      });
  b->AddQuad({0, half_w, 0}, kX, -kY, length, 2 * half_w, floor_t);
  const int ceil_t =
      b->AddTexture([w = b->Texels(length), h = b->Texels(2 * half_w),
                     tpm](Rng& r) { return tex::CeilingTiles(w, h, tpm, r); });
  b->AddQuad({0, half_w, height}, kX, -kY, length, 2 * half_w, ceil_t);

  // Walls; the entrance door in the west wall.
  const int lw = b->Texels(length), ew = b->Texels(2 * half_w),
            wh = b->Texels(height);
  const double door_a = 2.5, door_w = 1.0, door_h = 2.2;
  const cv::Rect door(b->Texels(door_a), wh - b->Texels(door_h),
                      b->Texels(door_w), b->Texels(door_h));
  const int north = b->AddTexture(
      [lw, wh, tpm](Rng& r) { return tex::CafeWall(lw, wh, tpm, nullptr, r); });
  const int south = b->AddTexture(
      [lw, wh, tpm](Rng& r) { return tex::CafeWall(lw, wh, tpm, nullptr, r); });
  const int west = b->AddTexture([ew, wh, tpm, door](Rng& r) {
    return tex::CafeWall(ew, wh, tpm, &door, r);
  });
  const int east = b->AddTexture(
      [ew, wh, tpm](Rng& r) { return tex::CafeWall(ew, wh, tpm, nullptr, r); });
  b->AddQuad({0, half_w, height}, kX, -kZ, length, height, north);
  b->AddQuad({length, -half_w, height}, -kX, -kZ, length, height, south);
  b->AddQuad({0, -half_w, height}, kY, -kZ, 2 * half_w, height, west);
  b->AddQuad({length, half_w, height}, -kY, -kZ, 2 * half_w, height, east);
  const Vector3d door_origin(0, -half_w + door_a, 0);
  world->control_points.push_back({"door_bl", door_origin});
  world->control_points.push_back(
      {"door_br", door_origin + Vector3d(0, door_w, 0)});
  world->control_points.push_back(
      {"door_tl", door_origin + Vector3d(0, 0, door_h)});
  world->control_points.push_back(
      {"door_tr", door_origin + Vector3d(0, door_w, door_h)});
}

// Counter and the shelf of bottles and books behind it; the menu board's
// corners are control points. Returns the furniture's wood texture.
int AddCafeCounter(const CafeRoom& room, World* world, Builder* b) {
  const double length = room.length, half_w = room.half_w;
  const double cx0 = room.cx0, cx1 = room.cx1;
  const double tpm = b->tpm();
  const int wood = b->AddTexture([w = b->Texels(1.0), tpm](Rng& r) {
    return tex::WoodPlanks(w, w, tpm, 0.1, true, r);
  });
  const int counter_front = b->AddTexture([w = b->Texels(cx1 - cx0),
                                           h = b->Texels(1.1), tpm](Rng& r) {
    cv::Mat img = tex::WoodPlanks(w, h, tpm, 0.1, false, r);
    tex::DrawText(img, tex::RandomText(r, 10), {w / 8, h / 2}, h * 0.2,
                  tex::RandomColor(r), r);
    tex::DrawShapes(img, cv::Rect(w * 3 / 4, h / 8, w / 5, h * 3 / 4), 6, r);
    return img;
  });
  b->AddBox({cx0, half_w - 1.0, 0}, {cx1, half_w - 0.3, 1.1}, wood,
            Content::kAlways, counter_front, false, 1.0);
  const int behind =
      b->AddTexture([w = b->Texels(cx1 - cx0), h = b->Texels(1.2),
                     tpm](Rng& r) { return tex::Books(w, h, tpm, r); });
  b->AddQuad({cx0, half_w - 0.01, 2.5}, kX, -kZ, cx1 - cx0, 1.2, behind);
  const int menu =
      b->AddTexture([w = b->Texels(2.0), h = b->Texels(1.1), tpm](Rng& r) {
        return tex::Chalkboard(w, h, tpm, r);
      });
  const Vector3d menu_origin(length - 0.01, half_w - 0.8, 2.6);
  b->AddQuad(menu_origin, -kY, -kZ, 2.0, 1.1, menu);
  world->control_points.push_back({"menu_tl", menu_origin});
  world->control_points.push_back(
      {"menu_br", menu_origin + Vector3d(0, -2.0, -1.1)});

  return wood;
}

// Bookshelves on the south wall; posters and frames on both long walls.
void AddCafeShelvesAndPosters(const CafeRoom& room, Rng& rng, Builder* b) {
  const double length = room.length, half_w = room.half_w;
  const double cx0 = room.cx0, cx1 = room.cx1;
  const int wood = room.wood;
  const double tpm = b->tpm();
  for (double x = 1.0; x + 2.0 < length - 1.0; x += Uniform(rng, 5.0, 8.0)) {
    const int books =
        b->AddTexture([w = b->Texels(1.8), h = b->Texels(2.0), tpm](Rng& r) {
          return tex::Books(w, h, tpm, r);
        });
    b->AddQuad({x + 1.8, -half_w + 0.35, 2.0}, -kX, -kZ, 1.8, 2.0, books);
    b->AddBox({x - 0.05, -half_w, 0}, {x, -half_w + 0.35, 2.05}, wood,
              Content::kAlways, -1, false, 1.0);
    b->AddBox({x + 1.8, -half_w, 0}, {x + 1.85, -half_w + 0.35, 2.05}, wood,
              Content::kAlways, -1, false, 1.0);
    b->AddBox({x - 0.05, -half_w, 2.0}, {x + 1.85, -half_w + 0.35, 2.05}, wood,
              Content::kAlways, -1, false, 1.0);
  }
  for (double x = 0.6; x + 1.0 < length - 0.5; x += Uniform(rng, 1.4, 2.4)) {
    const double pw = Uniform(rng, 0.4, 0.9), ph = pw * Uniform(rng, 0.7, 1.4);
    const double top = Uniform(rng, 2.1, 2.6);
    if (x + pw < cx0 || x > cx1) {
      b->AddPoster({x, half_w - 0.01, top}, kX, -kZ, pw, ph,
                   UniformInt(rng, 0, 1) == 0);
    }
    b->AddPoster({length - x, -half_w + 0.01, top}, -kX, -kZ, pw, ph,
                 UniformInt(rng, 0, 2) == 0);
  }
}

// Tables with chairs in two rows; the south row are the landmarks.
void AddCafeTables(const CafeRoom& room, World* world, Builder* b) {
  const double length = room.length;
  const double cx0 = room.cx0;
  const int wood = room.wood;
  const double tpm = b->tpm();
  int table = 0;
  for (int row : {-1, 1}) {
    const double ty = row < 0 ? -2.0 : 1.9;
    for (double tx = 1.6; tx < length - 1.2; tx += 2.6) {
      if (row > 0 && tx > cx0 - 1.0) break;
      const int top = b->AddTexture([w = b->Texels(0.8), tpm](Rng& r) {
        cv::Mat img = tex::WoodPlanks(w, w, tpm, 0.1, true, r);
        tex::DrawShapes(img, cv::Rect(0, 0, w, w), 8,
                        r);  // Cups, menus, plates.
        return img;
      });
      b->AddBox({tx - 0.4, ty - 0.4, 0.72}, {tx + 0.4, ty + 0.4, 0.76}, top,
                Content::kAlways);
      b->AddBox({tx - 0.04, ty - 0.04, 0.0}, {tx + 0.04, ty + 0.04, 0.72}, wood,
                Content::kAlways, -1, false, 1.0);
      for (int c : {-1, 1}) {
        const double chx = tx + c * 0.6;
        b->AddBox({chx - 0.2, ty - 0.2, 0.42}, {chx + 0.2, ty + 0.2, 0.46},
                  wood, Content::kAlways, -1, false, 1.0);
        b->AddBox({chx - 0.03, ty - 0.03, 0.0}, {chx + 0.03, ty + 0.03, 0.42},
                  wood, Content::kAlways, -1, false, 1.0);
        const double bx = chx + c * 0.2;
        b->AddBox({std::min(bx, bx + c * 0.04), ty - 0.2, 0.46},
                  {std::max(bx, bx + c * 0.04), ty + 0.2, 0.95}, wood,
                  Content::kAlways, -1, false, 1.0);
      }
      if (row < 0)
        world->landmarks.push_back(
            {"table" + std::to_string(++table), {tx, ty, 0.0}});
    }
  }
}

// Ceiling lamps, each a bright quad with a point light below it.
void AddCafeLamps(const CafeRoom& room, Builder* b) {
  const double length = room.length, height = room.height;
  Scene& scene = b->scene();
  const int lamp = b->AddTexture(
      [](Rng&) { return cv::Mat(8, 8, CV_8UC3, cv::Scalar(230, 245, 255)); });
  for (double lx = 1.5; lx < length; lx += 3.0) {
    for (double ly : {-1.6, 1.6}) {
      b->AddQuad({lx - 0.3, ly + 0.3, height - 0.01}, kX, -kY, 0.6, 0.6, lamp,
                 Content::kAlways, 2.0f);
      scene.lights.push_back({{lx, ly, height - 0.05}, 1.6});
    }
  }
}

void BuildCafe(const WorldOptions& options, World* world, Builder* b) {
  Rng rng(Mix(options.seed, 2));
  CafeRoom room;
  room.length = options.length_m;
  room.cx0 = std::max(1.0, room.length - 6.5);
  room.cx1 = room.length - 1.5;
  const double length = room.length, tpm = b->tpm();
  Scene& scene = b->scene();
  scene.outdoor = false;
  scene.ambient = 0.12;
  scene.sun = 0.0;

  AddCafeShell(room, world, b);
  room.wood = AddCafeCounter(room, world, b);
  AddCafeShelvesAndPosters(room, rng, b);
  AddCafeTables(room, world, b);
  AddCafeLamps(room, b);

  // Alternate content: a standing board in the aisle.
  const int board =
      b->AddTexture([w = b->Texels(0.6), h = b->Texels(1.2), tpm](Rng& r) {
        return tex::Chalkboard(w, h, tpm, r);
      });
  b->AddQuad({0.5 * length, -0.9, 1.2}, -kY, -kZ, 0.6, 1.2, board,
             Content::kAlternateOnly);

  for (double x = 0.8; x < length - 0.8 + 1e-9; x += 2.0) {
    world->route.emplace_back(x, -0.3 + 0.25 * std::sin(x * 0.7), 0.0);
  }
  world->geo_origin = {41.8786, -87.6251, 182.0};
}

}  // namespace

void WorldOptions::Check() const {
  CheckOption(std::isfinite(length_m) && length_m >= 10.0 && length_m <= 2000.0,
              "world length_m must be in [10, 2000] metres");
  CheckOption(std::isfinite(texel_m) && texel_m >= 0.002 && texel_m <= 0.1,
              "world texel_m must be in [0.002, 0.1] metres");
  CheckOption(!aliased || type == WorldType::kStreet,
              "only the street world can be aliased");
  for (const TestMarker& m : markers) {
    CheckOption(m.position.allFinite() && m.normal.allFinite() &&
                    m.normal.norm() > 1e-9,
                "test marker needs a finite position and a non-zero normal");
    CheckOption(m.radius_m > 0.0 && m.radius_m < 10.0,
                "test marker radius_m must be in (0, 10)");
  }
}

WorldType ParseWorldType(const std::string& name) {
  if (name == "street") return WorldType::kStreet;
  if (name == "cafe") return WorldType::kCafe;
  throw UsageError("unknown world '" + name + "' (worlds: street, cafe)");
}

World MakeWorld(const WorldOptions& options, ThreadPool* pool) {
  options.Check();
  World world;
  world.type = options.type;
  Builder builder(options.seed, options.texel_m);
  if (options.type == WorldType::kStreet) {
    world.name = options.aliased ? "street-aliased" : "street";
    BuildStreet(options, &world, &builder);
  } else {
    world.name = "cafe";
    BuildCafe(options, &world, &builder);
  }
  builder.AddMarkers(options.markers);
  world.scene = builder.Finish(pool);
  spdlog::debug("world {}: {} surfaces, {:.1f} MB of textures", world.name,
                world.scene->surfaces.size(), WorldBytes(world) / 1e6);
  return world;
}

std::size_t Texture::bytes() const {
  std::size_t n = 0;
  for (const Level& l : levels) n += l.bgr.size();
  return n;
}

std::size_t Scene::bytes() const {
  std::size_t n = surfaces.size() * sizeof(Surface);
  for (const auto& t : textures) n += t->bytes();
  return n;
}

std::size_t WorldBytes(const World& world) {
  return world.scene ? world.scene->bytes() : 0;
}

}  // namespace vl::synth
