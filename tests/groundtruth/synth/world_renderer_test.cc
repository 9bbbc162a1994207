#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "groundtruth/synth/renderer.h"
#include "groundtruth/synth/world.h"
#include "localizer/base/error.h"
#include "localizer/geometry/camera.h"

namespace vl::synth {
namespace {

// A camera at `center` looking along `forward` (horizontal), world z up.
Rigid3d LookingAlong(const Eigen::Vector3d& center,
                     const Eigen::Vector3d& forward) {
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r << x, y, z;
  return Rigid3d(r, center);
}

Camera SmallCamera() {
  return Camera::Pinhole(320, 180, 260.0, 260.0, 159.5, 89.5);
}

RenderOptions Quiet() {
  RenderOptions o;
  o.noise_sigma = 0.0;
  o.shot_noise = 0.0;
  return o;
}

Image RenderStill(const World& world, const Camera& camera, const Rigid3d& pose,
                  const RenderOptions& options = RenderOptions(),
                  const Appearance& appearance = Appearance(),
                  uint64_t noise_seed = 7, ThreadPool* pool = nullptr) {
  return Renderer(world, options)
      .Render(camera, pose, pose, pose, appearance, noise_seed, pool);
}

double Grey(const Image& image, int x, int y) {
  const uint8_t* p = image.row(y) + 3 * x;
  return (p[0] + p[1] + p[2]) / 3.0;
}

// Centroid of the bright disc in a window around `guess`, above the black
// square's level.
Eigen::Vector2d DiscCentroid(const Image& image, const Eigen::Vector2d& guess,
                             int radius) {
  double sx = 0, sy = 0, sw = 0;
  const int gx = static_cast<int>(std::lround(guess.x()));
  const int gy = static_cast<int>(std::lround(guess.y()));
  for (int y = gy - radius; y <= gy + radius; ++y) {
    for (int x = gx - radius; x <= gx + radius; ++x) {
      if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) continue;
      const double w = std::max(0.0, Grey(image, x, y) - 20.0);
      sx += w * x;
      sy += w * y;
      sw += w;
    }
  }
  return sw > 0 ? Eigen::Vector2d(sx / sw, sy / sw) : Eigen::Vector2d(-1, -1);
}

double MeanAbsDiff(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size_bytes(); ++i)
    sum += std::abs(a.data()[i] - b.data()[i]);
  return sum / a.size_bytes();
}

WorldOptions SmallStreet() {
  WorldOptions o;
  o.length_m = 26.0;
  o.texel_m = 0.05;  // Coarse textures keep the tests quick.
  return o;
}

TEST(SynthOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(WorldOptions().Check());
  EXPECT_NO_THROW(RenderOptions().Check());
}

TEST(SynthOptions, BadValuesThrow) {
  WorldOptions w;
  w.length_m = -1;
  EXPECT_THROW(w.Check(), ConfigError);
  w = WorldOptions();
  w.texel_m = 0;
  EXPECT_THROW(w.Check(), ConfigError);
  w = WorldOptions();
  w.markers.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.1});
  EXPECT_THROW(w.Check(), ConfigError);
  RenderOptions r;
  r.supersample = 0;
  EXPECT_THROW(r.Check(), ConfigError);
  r = RenderOptions();
  r.noise_sigma = -1;
  EXPECT_THROW(r.Check(), ConfigError);
  r = RenderOptions();
  r.motion_blur = 2;
  EXPECT_THROW(r.Check(), ConfigError);
}

TEST(SynthWorld, ParsesNamesAndRejectsUnknown) {
  EXPECT_EQ(ParseWorldType("street"), WorldType::kStreet);
  EXPECT_EQ(ParseWorldType("cafe"), WorldType::kCafe);
  EXPECT_THROW(ParseWorldType("moon"), UsageError);
}

TEST(SynthWorld, StreetHasRouteLandmarksAndControlPoints) {
  WorldOptions o;
  o.length_m = 60.0;
  o.texel_m = 0.05;  // Coarse: only the layout matters here.
  const World world = MakeWorld(o);
  EXPECT_EQ(world.name, "street");
  EXPECT_GE(world.control_points.size(), 4u);
  ASSERT_GE(world.landmarks.size(), 2u);
  EXPECT_NEAR(world.landmarks[1].position.x() - world.landmarks[0].position.x(),
              20.0, 1e-9);
  ASSERT_GE(world.route.size(), 2u);
  for (const auto& p : world.route) EXPECT_EQ(p.z(), 0.0);
  EXPECT_GT(world.route.back().x() - world.route.front().x(), 50.0);
  ASSERT_EQ(world.landmarks.size(), 3u);
  EXPECT_NEAR(world.geo_origin.lat, 41.8708, 1e-6);
  EXPECT_GT(WorldBytes(world), 1000000u);
}

// The aliased street's facades repeat every period: two views of the north
// side two periods apart (the light poles repeat every 20 m) are all but
// the same image, where the street's differ, and a view half a period on
// differs from both.
TEST(SynthWorld, AliasedStreetRepeatsItsFacades) {
  WorldOptions o = SmallStreet();
  o.length_m = 60.0;
  const World street = MakeWorld(o);
  o.aliased = true;
  const World aliased = MakeWorld(o);
  EXPECT_EQ(aliased.name, "street-aliased");
  EXPECT_GE(aliased.control_points.size(), 4u);
  const Camera camera = SmallCamera();
  // On the route, looking at the north facades, tilted up off the ground.
  auto view = [&](const World& world, double x) {
    return RenderStill(world, camera,
                       LookingAlong({x, -5.0, 1.6}, {0.0, 1.0, 0.35}), Quiet());
  };
  const double period = kAliasPeriodM;
  const double aliased_same =
      MeanAbsDiff(view(aliased, 15.0), view(aliased, 15.0 + 2 * period));
  const double aliased_half =
      MeanAbsDiff(view(aliased, 15.0), view(aliased, 15.0 + 0.5 * period));
  const double street_same =
      MeanAbsDiff(view(street, 15.0), view(street, 15.0 + 2 * period));
  EXPECT_LT(aliased_same, 2.0);
  EXPECT_GT(street_same, 5.0 * aliased_same);
  EXPECT_GT(aliased_half, 5.0 * aliased_same);
  o.type = WorldType::kCafe;
  EXPECT_THROW(o.Check(), ConfigError);
}

TEST(SynthRender, MarkerProjectsWhereTheCameraSaysItShould) {
  WorldOptions o = SmallStreet();
  const std::vector<Eigen::Vector3d> centers = {
      {20.3, 2.0, 1.9}, {18.6, 3.0, 1.2}, {22.4, 2.5, 2.6}};
  for (const auto& c : centers) o.markers.push_back({c, {0.0, -1.0, 0.0}, 0.1});
  const World world = MakeWorld(o);
  const Rigid3d pose = LookingAlong({20.0, -4.0, 1.6}, {0.1, 1.0, 0.05});
  Camera distorted = SmallCamera();
  distorted.model = Camera::Model::kOpenCV;
  distorted.k1 = -0.08;
  distorted.k2 = 0.01;
  distorted.p1 = 0.001;
  for (const Camera& camera : {SmallCamera(), distorted}) {
    const Image image = RenderStill(world, camera, pose);
    for (const auto& c : centers) {
      const auto uv = camera.Project(pose.Inverse() * c);
      ASSERT_TRUE(uv.has_value());
      ASSERT_TRUE(camera.InImage(*uv, 10));
      const Eigen::Vector2d found = DiscCentroid(image, *uv, 6);
      EXPECT_LT((found - *uv).norm(), 0.5)
          << camera.ModelName() << " marker " << c.transpose() << " expected "
          << uv->transpose() << " found " << found.transpose();
    }
  }
}

TEST(SynthRender, NearerSurfaceHidesFartherOne) {
  const Rigid3d pose = LookingAlong({20.0, -4.0, 1.6}, {0.0, 1.0, 0.0});
  const Camera camera = SmallCamera();
  const Eigen::Vector3d front(20.0, 2.0, 1.6), back(20.25, 2.5, 1.6);
  const auto back_uv = camera.Project(pose.Inverse() * back);
  ASSERT_TRUE(back_uv.has_value());
  // Either order of the surfaces: the back disc falls on the front marker's
  // black border, and must not show through it.
  for (bool back_first : {true, false}) {
    WorldOptions o = SmallStreet();
    const TestMarker f{front, {0.0, -1.0, 0.0}, 0.1},
        b{back, {0.0, -1.0, 0.0}, 0.05};
    o.markers = back_first ? std::vector<TestMarker>{b, f}
                           : std::vector<TestMarker>{f, b};
    const Image image = RenderStill(MakeWorld(o), camera, pose, Quiet());
    const auto front_uv = camera.Project(pose.Inverse() * front);
    EXPECT_GT(
        Grey(image, std::lround(front_uv->x()), std::lround(front_uv->y())),
        150);
    EXPECT_LT(Grey(image, std::lround(back_uv->x()), std::lround(back_uv->y())),
              30);
  }
  // A marker inside a building (behind the facade) changes nothing.
  WorldOptions hidden = SmallStreet();
  hidden.markers.push_back({{20.0, 8.0, 1.6}, {0.0, -1.0, 0.0}, 0.2});
  const Image with = RenderStill(MakeWorld(hidden), camera, pose, Quiet());
  const Image without =
      RenderStill(MakeWorld(SmallStreet()), camera, pose, Quiet());
  EXPECT_EQ(MeanAbsDiff(with, without), 0.0);
}

TEST(SynthRender, DeterministicFromSeeds) {
  ThreadPool pool(2);
  const Camera camera = SmallCamera();
  const Rigid3d pose = LookingAlong({5.0, -5.0, 1.6}, {1.0, 0.2, -0.05});
  const World a = MakeWorld(SmallStreet());
  const World b = MakeWorld(SmallStreet(), &pool);
  const Image ia =
      RenderStill(a, camera, pose, RenderOptions(), Appearance(), 3, nullptr);
  const Image ib =
      RenderStill(b, camera, pose, RenderOptions(), Appearance(), 3, &pool);
  EXPECT_EQ(MeanAbsDiff(ia, ib), 0.0);
  const Image other_noise =
      RenderStill(a, camera, pose, RenderOptions(), Appearance(), 4);
  EXPECT_GT(MeanAbsDiff(ia, other_noise), 0.5);
  WorldOptions o = SmallStreet();
  o.seed = 2;
  const Image other_world =
      RenderStill(MakeWorld(o, &pool), camera, pose, RenderOptions(),
                  Appearance(), 3, &pool);
  EXPECT_GT(MeanAbsDiff(ia, other_world), 10.0);
}

TEST(SynthRender, AppearanceChangesTheImage) {
  const World world = MakeWorld(SmallStreet());
  const Camera camera = SmallCamera();
  // Looking at where the alternate-content van parks (0.45 of the length).
  const Rigid3d pose = LookingAlong({4.0, -5.0, 1.6}, {1.0, 0.15, 0.0});
  const Image base = RenderStill(world, camera, pose, Quiet());
  Appearance alt;
  alt.alternate_content = true;
  EXPECT_GT(MeanAbsDiff(base, RenderStill(world, camera, pose, Quiet(), alt)),
            3.0);
  Appearance dark;
  dark.gain = 0.5;
  dark.color_temperature_k = 4000;
  dark.sun_direction = Eigen::Vector3d(-0.5, 0.5, 0.7).normalized();
  EXPECT_GT(MeanAbsDiff(base, RenderStill(world, camera, pose, Quiet(), dark)),
            10.0);
}

TEST(SynthRender, MotionBlurSmearsOnlyWhenTheCameraMoves) {
  const World world = MakeWorld(SmallStreet());
  const Camera camera = SmallCamera();
  const Rigid3d pose = LookingAlong({20.0, -4.0, 1.6}, {0.0, 1.0, 0.0});
  const Rigid3d open = LookingAlong({19.97, -4.0, 1.6}, {0.0, 1.0, 0.0});
  const Rigid3d close = LookingAlong({20.03, -4.0, 1.6}, {0.0, 1.0, 0.0});
  const Renderer renderer(world, Quiet());
  const Image sharp =
      renderer.Render(camera, pose, pose, pose, Appearance(), 1, nullptr);
  const Image blurred =
      renderer.Render(camera, pose, open, close, Appearance(), 1, nullptr);
  EXPECT_GT(MeanAbsDiff(sharp, blurred), 1.0);
}

TEST(SynthRender, CafeRendersALitRoom) {
  WorldOptions o;
  o.type = WorldType::kCafe;
  o.length_m = 12.0;
  o.texel_m = 0.04;
  const World world = MakeWorld(o);
  EXPECT_EQ(world.name, "cafe");
  EXPECT_GE(world.control_points.size(), 4u);
  EXPECT_FALSE(world.landmarks.empty());
  const Image image = RenderStill(
      world, SmallCamera(), LookingAlong({1.0, -0.3, 1.6}, {1.0, 0.1, -0.1}));
  double mean = 0;
  for (std::size_t i = 0; i < image.size_bytes(); ++i) mean += image.data()[i];
  mean /= image.size_bytes();
  EXPECT_GT(mean, 20.0);
  EXPECT_LT(mean, 200.0);
}

}  // namespace
}  // namespace vl::synth
