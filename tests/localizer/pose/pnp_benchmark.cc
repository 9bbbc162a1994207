#include <benchmark/benchmark.h>

#include "localizer/pose/pnp.h"
#include "tests/localizer/pose/synthetic_scene.h"

namespace vl {
namespace {

// RANSAC PnP on range(0) correspondences, 40% outliers, 0.5 px noise.
void BM_RansacPnp(benchmark::State& state) {
  const auto correspondences =
      testing::SyntheticCorrespondences(static_cast<int>(state.range(0)), 0.4,
                                        0.5, testing::TestCamFromWorld(), 1);
  const Camera camera = testing::TestCamera();
  std::size_t inliers = 0;
  for (auto _ : state) {
    const PnpResult result = EstimatePose(correspondences, camera, {});
    inliers = result.inliers.size();
    benchmark::DoNotOptimize(inliers);
  }
  state.counters["inliers"] = static_cast<double>(inliers);
}
BENCHMARK(BM_RansacPnp)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vl
