// Decides whether the .vlm stores the FLANN index or rebuilds it on load:
// BM_BuildIndex measures the rebuild, BM_LoadModel the file load it is added
// to, BM_Match one frame's matching (300 query descriptors, the reference
// work's per-frame figure, and 2000). The descriptors are random, the
// kd-trees' worst case: real SIFT descriptors cluster and search faster.
#include <unistd.h>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <flann/flann.hpp>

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
  vl::DescriptorMatrix query = model.descriptors.topRows(state.range(1));
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.Match(query, 0.8).size());
  }
}
BENCHMARK(BM_Match)
    ->ArgsProduct({{20000, 100000}, {300, 2000}})
    ->ArgNames({"model", "query"})
    ->Unit(benchmark::kMillisecond);

// The alternative: FLANN's own serializer. Saves the 4-tree index of the
// same descriptors once, then measures loading it (the dataset must be
// supplied again, i.e. the descriptors are still loaded from the model).
void BM_LoadStoredFlannIndex(benchmark::State& state) {
  const vl::Model model = vl::testing::MakeRandomModel(state.range(0), 1, 1);
  std::vector<float> data(model.descriptors.size());
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = model.descriptors.data()[i];
  flann::Matrix<float> matrix(data.data(), model.descriptors.rows(),
                              vl::kDescriptorDim);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("vl_flann_bench_" + std::to_string(::getpid())))
                               .string();
  {
    flann::Index<flann::L2<float>> index(matrix, flann::KDTreeIndexParams(4));
    index.buildIndex();
    index.save(path);
  }
  for (auto _ : state) {
    flann::Index<flann::L2<float>> index(matrix, flann::SavedIndexParams(path));
    benchmark::DoNotOptimize(index.size());
  }
  state.counters["index_bytes"] =
      static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_LoadStoredFlannIndex)
    ->Arg(20000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
