// Times a catalogue lookup by place: BM_OpenAndFindNear is what
// `vl-catalogue find DIR --near LAT,LON` does (read the index, test every
// model's area), BM_FindNear the search alone. Each model is a winding 1 km
// survey of 300 camera centres, so its outline keeps the most vertices the
// index stores; the models are spread over a 50 km square. The catalogue is
// kept in the temporary folder named in the label, so that the command itself
// can be timed on it.
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "localizer/geo/geodesy.h"
#include "localizer/model/catalogue.h"
#include "tests/localizer/model/test_util.h"

namespace {

const vl::GeoPoint kCity{48.1374, 11.5755, 520.0};

// A route of `centres` camera centres, 3.3 m apart, turning smoothly.
vl::Model WindingSurvey(const vl::GeoPoint& origin, std::mt19937* rng) {
  std::normal_distribution<double> turn(0.0, 0.15);
  vl::Model m = vl::testing::MakeRandomModel(5, 1, 1);
  m.geo_origin = origin;
  m.world_from_model = vl::Sim3d();
  m.frames.clear();
  Eigen::Vector3d p(0.0, 0.0, 1.5);
  double heading = 0.0;
  for (int i = 0; i < 300; ++i) {
    m.frames.push_back(vl::ModelFrame{
        10 * i, i / 3.0, vl::Rigid3d(Eigen::Quaterniond::Identity(), -p)});
    heading += turn(*rng);
    p += 3.3 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
  }
  return m;
}

// The catalogue of `count` models, made once and reused.
std::filesystem::path Catalogue(int count) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("vl_catalogue_benchmark_" + std::to_string(count));
  if (vl::ModelCatalogue(dir).entries().size() ==
      static_cast<std::size_t>(count)) {
    return dir;
  }
  std::filesystem::remove_all(dir);
  const std::filesystem::path staging = dir.string() + "_models";
  std::filesystem::create_directories(staging);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> offset(-25000.0, 25000.0);
  const vl::EnuFrame city(kCity);
  std::vector<vl::ModelCatalogue::FileToAdd> files;
  for (int i = 0; i < count; ++i) {
    const vl::GeoPoint origin =
        city.ToGeo(Eigen::Vector3d(offset(rng), offset(rng), 0.0));
    const std::filesystem::path file =
        staging / ("route" + std::to_string(i) + ".vlm");
    vl::SaveModel(file, WindingSurvey(origin, &rng));
    files.push_back({file, "route" + std::to_string(i)});
  }
  vl::ModelCatalogue(dir).AddFiles(files);
  std::filesystem::remove_all(staging);
  return dir;
}

void BM_OpenAndFindNear(benchmark::State& state) {
  const std::filesystem::path dir = Catalogue(static_cast<int>(state.range(0)));
  std::size_t found = 0;
  for (auto _ : state) {
    const vl::ModelCatalogue catalogue(dir);
    found = catalogue.FindNear(kCity, 30.0).size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["index_bytes"] =
      static_cast<double>(std::filesystem::file_size(dir / "catalogue.csv"));
  state.SetLabel(dir.string());
}
BENCHMARK(BM_OpenAndFindNear)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

void BM_FindNear(benchmark::State& state) {
  const vl::ModelCatalogue catalogue(
      Catalogue(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    benchmark::DoNotOptimize(catalogue.FindNear(kCity, 30.0).size());
  }
}
BENCHMARK(BM_FindNear)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
