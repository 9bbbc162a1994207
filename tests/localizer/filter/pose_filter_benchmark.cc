#include <benchmark/benchmark.h>

#include "localizer/filter/pose_filter.h"

namespace vl {
namespace {

// One Predict + Update step of the 18-state filter on a moving pose.
void BM_FilterPredictUpdate(benchmark::State& state) {
  PoseFilter filter;
  filter.Update(Rigid3d());
  double t = 0.0;
  int accepted = 0;
  for (auto _ : state) {
    t += 1.0 / 30.0;
    filter.Predict(1.0 / 30.0);
    const Rigid3d measured(Eigen::Quaterniond::Identity(),
                           Eigen::Vector3d(t, 0.1 * t, 0.0));
    accepted +=
        filter.Update(measured).outcome == FilterOutcome::kAccepted ? 1 : 0;
    benchmark::DoNotOptimize(filter.state());
  }
  state.counters["accepted"] = accepted;
}
BENCHMARK(BM_FilterPredictUpdate);

}  // namespace
}  // namespace vl
