// Times what `vl-eval GT EST --align A --delta-unit U` does, reading and
// evaluating both files (ScoreTrajectories), on a 10,000-pose TUM ground
// truth of a 50 m circle at 10 Hz and a noisy estimate of it (seeded). The
// files are kept in the temporary folder named in the label, so that the
// command itself can be timed on them.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "evaluation/scoring/scoring.h"

namespace {

namespace fs = std::filesystem;

constexpr int kPoses = 10000;

// gt.txt and estimate.txt of `kPoses` poses, made once and reused.
fs::path Files() {
  const fs::path dir = fs::temp_directory_path() / "vl_scoring_benchmark";
  if (fs::exists(dir / "estimate.txt")) return dir;
  fs::create_directories(dir);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::ofstream gt(dir / "gt.txt"), est(dir / "estimate.txt.tmp");
  gt.precision(9);
  est.precision(9);
  for (int i = 0; i < kPoses; ++i) {
    const double t = 0.1 * i, a = 0.005 * i, h = a + M_PI / 2;
    const double x = 50 * std::cos(a), y = 50 * std::sin(a);
    const double z = 1.5 + 0.2 * std::sin(t);
    const std::string q = " 0 0 " + std::to_string(std::sin(h / 2)) + " " +
                          std::to_string(std::cos(h / 2)) + "\n";
    gt << t << ' ' << x << ' ' << y << ' ' << z << q;
    est << t << ' ' << x + noise(rng) << ' ' << y + noise(rng) << ' '
        << z + 0.5 * noise(rng) << q;
  }
  est.close();
  fs::rename(dir / "estimate.txt.tmp", dir / "estimate.txt");
  return dir;
}

// Arg 0: alignment (0 none, 1 se3, 2 sim3); arg 1: RPE delta unit (0
// frames, 1 metres).
void BM_ScoreTrajectories(benchmark::State& state) {
  const fs::path dir = Files();
  vl::ScoringRequest request;
  request.ground_truth.path = dir / "gt.txt";
  request.estimates = {{dir / "estimate.txt"}};
  const vl::TrajectoryAlignment aligns[] = {vl::TrajectoryAlignment::kNone,
                                            vl::TrajectoryAlignment::kSe3,
                                            vl::TrajectoryAlignment::kSim3};
  request.options.align = aligns[state.range(0)];
  if (state.range(1) == 1) request.options.delta_unit = vl::DeltaUnit::kMetres;
  std::size_t pairs = 0;
  for (auto _ : state) {
    const vl::ScoringResult result = vl::ScoreTrajectories(request);
    pairs = result.estimates.front().evaluation.pairs.size();
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["pairs"] = static_cast<double>(pairs);
  state.SetLabel(dir.string());
}
BENCHMARK(BM_ScoreTrajectories)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
