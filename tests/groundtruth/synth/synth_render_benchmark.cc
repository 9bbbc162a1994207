// Rendering speed of the synthetic street at 1280x720 and the SIFT keypoints
// per frame (OpenCV defaults), as Google Benchmark counters.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "groundtruth/synth/phone.h"
#include "groundtruth/synth/renderer.h"
#include "groundtruth/synth/world.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/geometry/camera.h"

namespace vl::synth {
namespace {

Rigid3d Walker(double x, double y, double yaw) {
  const Eigen::Vector3d z(std::cos(yaw), std::sin(yaw), -0.06);
  const Eigen::Vector3d xr = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d yd = z.normalized().cross(xr);
  Eigen::Matrix3d r;
  r << xr, yd, z.normalized();
  return Rigid3d(r, Eigen::Vector3d(x, y, 1.6));
}

const World& Street(WorldType type) {
  static ThreadPool pool(2);
  static std::unique_ptr<World> worlds[2];
  const int i = type == WorldType::kStreet ? 0 : 1;
  if (!worlds[i]) {
    WorldOptions o;
    o.type = type;
    o.length_m = type == WorldType::kStreet ? 60.0 : 20.0;
    worlds[i] = std::make_unique<World>(MakeWorld(o, &pool));
  }
  return *worlds[i];
}

void BM_Render(benchmark::State& state) {
  const WorldType type =
      state.range(0) == 0 ? WorldType::kStreet : WorldType::kCafe;
  const World& world = Street(type);
  ThreadPool pool(static_cast<int>(state.range(1)));
  const Camera camera =
      Camera::Pinhole(1280, 720, 1000.0, 1000.0, 639.5, 359.5);
  const Renderer renderer(world, RenderOptions());
  const double y = type == WorldType::kStreet ? -5.0 : -0.3;
  int frame = 0;
  double keypoints = 0;
  int sift_frames = 0;
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  for (auto _ : state) {
    const double x = 3.0 + 0.05 * (frame % 300);
    const Rigid3d pose = Walker(x, y, 0.15 * std::sin(frame * 0.05));
    const Rigid3d open = Walker(x - 0.012, y, 0.15 * std::sin(frame * 0.05));
    const Rigid3d close = Walker(x + 0.012, y, 0.15 * std::sin(frame * 0.05));
    Image image =
        renderer.Render(camera, pose, open, close, Appearance(), frame, &pool);
    benchmark::DoNotOptimize(image.data());
    if (frame % 10 == 0) {
      state.PauseTiming();
      std::vector<cv::KeyPoint> kp;
      cv::Mat grey;
      cv::cvtColor(AsMat(image), grey, cv::COLOR_BGR2GRAY);
      sift->detect(grey, kp);
      keypoints += kp.size();
      ++sift_frames;
      if (const char* dir = std::getenv("VL_BENCH_FRAMES");
          dir != nullptr && frame == 0) {
        cv::imwrite(std::string(dir) + "/" + world.name + ".png", AsMat(image));
      }
      state.ResumeTiming();
    }
    ++frame;
  }
  state.counters["fps"] =
      benchmark::Counter(frame, benchmark::Counter::kIsRate);
  state.counters["sift_keypoints"] =
      sift_frames > 0 ? keypoints / sift_frames : 0.0;
  state.counters["world_MB"] = WorldBytes(world) / 1e6;
}

BENCHMARK(BM_Render)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"cafe", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // CPU column: all threads, robust to a busy
                               // machine.
    ->UseRealTime()
    ->MinTime(3.0);

// The phone preset's costs on the street at 640x360, one thread: its lens
// (distortion: per-pixel rays, conservative surface bounds) and its rolling
// shutter (row bands, each from its own pose).
void BM_RenderPhone(benchmark::State& state) {
  const World& world = Street(WorldType::kStreet);
  ThreadPool pool(1);
  PhoneOptions phone;
  Camera camera = PhoneSensorCamera(640, 360, 64.0, phone);
  if (state.range(0) == 0) {
    camera.model = Camera::Model::kPinhole;
    camera.k1 = camera.k2 = 0.0;
  }
  const int bands = static_cast<int>(state.range(1));
  const Renderer renderer(world, RenderOptions());
  int frame = 0;
  for (auto _ : state) {
    std::vector<ExposurePose> poses;
    for (int k = 0; k < bands; ++k) {
      const double x = 3.0 + 0.05 * (frame % 300) + 0.003 * k;
      poses.push_back({Walker(x, -5.0, 0.0), Walker(x - 0.012, -5.0, 0.0),
                       Walker(x + 0.012, -5.0, 0.0)});
    }
    Image image = renderer.RenderRollingShutter(camera, poses, Appearance(),
                                                frame, &pool);
    benchmark::DoNotOptimize(image.data());
    ++frame;
  }
  state.counters["fps"] =
      benchmark::Counter(frame, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_RenderPhone)
    ->ArgsProduct({{0, 1}, {1, 12}})
    ->ArgNames({"distorted", "bands"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->MinTime(2.0);

// World synthesis (textures painted on the pool), street of 60 m or cafe of
// 20 m at the default 1 cm texels.
void BM_MakeWorld(benchmark::State& state) {
  ThreadPool pool(2);
  WorldOptions o;
  o.type = state.range(0) == 0 ? WorldType::kStreet : WorldType::kCafe;
  o.length_m = state.range(0) == 0 ? 60.0 : 20.0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const World world = MakeWorld(o, &pool);
    bytes = WorldBytes(world);
  }
  state.counters["world_MB"] = bytes / 1e6;
}

BENCHMARK(BM_MakeWorld)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("cafe")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace vl::synth
