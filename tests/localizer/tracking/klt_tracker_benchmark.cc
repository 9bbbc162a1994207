#include <benchmark/benchmark.h>

#include "localizer/base/opencv_interop.h"
#include "localizer/tracking/klt_tracker.h"
#include "tests/localizer/tracking/synthetic_texture.h"

namespace vl {
namespace {

std::vector<TrackedPoint> RandomPoints(int n) {
  std::vector<TrackedPoint> points;
  cv::RNG rng(2);
  for (int i = 0; i < n; ++i) {
    TrackedPoint p;
    p.xy = Eigen::Vector2d(rng.uniform(40.0, 1240.0), rng.uniform(40.0, 680.0));
    p.point_id = i;
    points.push_back(p);
  }
  return points;
}

TrackerOptions WithWindow(int window_px) {
  TrackerOptions options;
  options.window_px = window_px;
  return options;
}

// 300 points tracked between two 1280x720 frames 2.5 px apart, both pyramids
// built in the loop.
void BM_Klt300Points1280x720(benchmark::State& state) {
  const cv::Mat a = testing::TexturedImage(1280, 720, 1);
  const Image prev = ToImage(a);
  const Image next = ToImage(testing::Shifted(a, 2.5, 1.5));
  const std::vector<TrackedPoint> points = RandomPoints(300);
  std::size_t tracked = 0;
  for (auto _ : state) {
    const TrackResult result = TrackPoints(prev, next, points, {});
    tracked = result.points.size();
    benchmark::DoNotOptimize(tracked);
  }
  state.counters["tracked"] = static_cast<double>(tracked);
}
BENCHMARK(BM_Klt300Points1280x720)->Unit(benchmark::kMillisecond);

// The localizer's cost per frame: one new pyramid (the previous frame's is
// reused) and the track of N points, for LK windows of W pixels.
void BM_KltPerFrame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TrackerOptions options = WithWindow(static_cast<int>(state.range(1)));
  const cv::Mat a = testing::TexturedImage(1280, 720, 1);
  const TrackingFrame prev(ToImage(a), options);
  const Image next = ToImage(testing::Shifted(a, 2.5, 1.5));
  const std::vector<TrackedPoint> points = RandomPoints(n);
  std::size_t tracked = 0;
  for (auto _ : state) {
    const TrackingFrame built(next, options);
    const TrackResult result = TrackPoints(prev, built, points, options);
    tracked = result.points.size();
    benchmark::DoNotOptimize(tracked);
  }
  state.counters["tracked"] = static_cast<double>(tracked);
}
BENCHMARK(BM_KltPerFrame)
    ->ArgsProduct({{300, 600}, {15, 21}})
    ->ArgNames({"points", "window"})
    ->Unit(benchmark::kMillisecond);

// One frame's pyramid alone (grey conversion, levels and derivatives).
void BM_TrackingFramePyramid(benchmark::State& state) {
  const TrackerOptions options = WithWindow(static_cast<int>(state.range(0)));
  const Image image = ToImage(testing::TexturedImage(1280, 720, 1));
  for (auto _ : state) {
    const TrackingFrame built(image, options);
    benchmark::DoNotOptimize(built.width());
  }
}
BENCHMARK(BM_TrackingFramePyramid)
    ->Arg(15)
    ->Arg(21)
    ->ArgName("window")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vl
