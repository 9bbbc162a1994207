#include <benchmark/benchmark.h>

#include "localizer/base/opencv_interop.h"
#include "localizer/tracking/klt_tracker.h"
#include "tests/localizer/tracking/synthetic_texture.h"

namespace vl {
namespace {

// 300 points tracked between two 1280x720 frames 2.5 px apart.
void BM_Klt300Points1280x720(benchmark::State& state) {
  const cv::Mat a = testing::TexturedImage(1280, 720, 1);
  const Image prev = ToImage(a);
  const Image next = ToImage(testing::Shifted(a, 2.5, 1.5));
  std::vector<TrackedPoint> points;
  cv::RNG rng(2);
  for (int i = 0; i < 300; ++i) {
    TrackedPoint p;
    p.xy = Eigen::Vector2d(rng.uniform(40.0, 1240.0), rng.uniform(40.0, 680.0));
    p.point_id = i;
    points.push_back(p);
  }
  std::size_t tracked = 0;
  for (auto _ : state) {
    const TrackResult result = TrackPoints(prev, next, points, {});
    tracked = result.points.size();
    benchmark::DoNotOptimize(tracked);
  }
  state.counters["tracked"] = static_cast<double>(tracked);
}
BENCHMARK(BM_Klt300Points1280x720)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vl
