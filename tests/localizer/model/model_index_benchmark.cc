// Decides whether the .vlm stores the FLANN index or rebuilds it on load:
// BM_BuildIndex measures the rebuild, BM_LoadModel the file load it is added
// to, BM_Match one frame's matching (2000 query descriptors).
#include <benchmark/benchmark.h>

#include "localizer/model/model.h"
#include "localizer/model/model_index.h"
#include "tests/localizer/model/test_util.h"

namespace {

void BM_BuildIndex(benchmark::State& state) {
  const vl::Model model = vl::testing::MakeRandomModel(state.range(0), 1, 1);
  for (auto _ : state) {
    vl::ModelIndex index(model);
    benchmark::DoNotOptimize(index.size());
  }
  state.counters["descriptors"] = static_cast<double>(model.descriptors.rows());
}
BENCHMARK(BM_BuildIndex)
    ->Arg(20000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

void BM_LoadModel(benchmark::State& state) {
  const std::string bytes =
      vl::SerializeModel(vl::testing::MakeRandomModel(state.range(0), 1, 1));
  for (auto _ : state) {
    const vl::Model model = vl::ParseModel(bytes, "bench");
    benchmark::DoNotOptimize(model.points.size());
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_LoadModel)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Match(benchmark::State& state) {
  const vl::Model model = vl::testing::MakeRandomModel(state.range(0), 1, 1);
  const vl::ModelIndex index(model);
  vl::DescriptorMatrix query = model.descriptors.topRows(2000);
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.Match(query, 0.8).size());
  }
}
BENCHMARK(BM_Match)->Arg(20000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
