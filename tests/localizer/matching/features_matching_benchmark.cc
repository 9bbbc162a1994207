// Tiled parallel SIFT against whole-frame SIFT on a 1280x720 textured frame,
// and FLANN against brute-force descriptor matching. OpenCV's own threading
// is switched off so that the thread counts are vl's pool alone.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/opencv_interop.h"
#include "localizer/features/sift.h"
#include "localizer/matching/matching.h"
#include "tests/localizer/features/textured_image.h"

namespace vl {
namespace {

const Image& Frame() {
  static const Image frame = testing::TexturedImage(1280, 720, 42);
  return frame;
}

// The frame seen from a slightly different viewpoint (a small homography).
const Image& WarpedFrame() {
  static const Image warped = [] {
    const cv::Matx33d h(0.98, 0.02, 12.0, -0.015, 0.99, 6.0, 1e-5, -5e-6, 1.0);
    cv::Mat out;
    cv::warpPerspective(AsMat(Frame()), out, h, cv::Size(1280, 720),
                        cv::INTER_LINEAR, cv::BORDER_REFLECT);
    return ToImage(out);
  }();
  return warped;
}

SiftOptions Options(int tile_size_px) {
  SiftOptions o;
  o.max_features = 8000;
  o.tile_size_px = tile_size_px;
  return o;
}

double Agreement(const FrameFeatures& a, const FrameFeatures& b) {
  // Fraction of a's keypoints with one of b's within 1 px (grid lookup).
  std::vector<std::vector<int>> grid(1280 * 720 / 16 + 2000);
  auto cell = [](const Eigen::Vector2f& p) {
    return (std::clamp(int(p.y()) / 4, 0, 179)) * 320 +
           std::clamp(int(p.x()) / 4, 0, 319);
  };
  for (size_t i = 0; i < b.keypoints.size(); ++i)
    grid[cell(b.keypoints[i].xy)].push_back(i);
  int close = 0;
  for (const Keypoint& k : a.keypoints) {
    bool found = false;
    for (int dy = -4; dy <= 4 && !found; dy += 4) {
      for (int dx = -4; dx <= 4 && !found; dx += 4) {
        const Eigen::Vector2f q = k.xy + Eigen::Vector2f(dx, dy);
        for (int j : grid[cell(q)])
          found |= (b.keypoints[j].xy - k.xy).norm() <= 1.0f;
      }
    }
    close += found;
  }
  return a.keypoints.empty() ? 0.0 : double(close) / a.keypoints.size();
}

void BM_SiftWholeFrame(benchmark::State& state) {
  SetOpenCvThreads(1);
  // Warm-up outside the timing: the frame's creation and OpenCV's first call.
  benchmark::DoNotOptimize(ExtractSift(Frame(), Options(0)));
  size_t n = 0;
  for (auto _ : state) {
    FrameFeatures f = ExtractSift(Frame(), Options(0));
    n = f.keypoints.size();
    benchmark::DoNotOptimize(f);
  }
  state.counters["keypoints"] = double(n);
  state.counters["frames_per_s"] = benchmark::Counter(
      double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SiftWholeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: pool workers, 0 = no pool (tiles in turn on one thread); the calling
// thread works beside the workers, so Arg(1) runs 2 threads. Tiles of 320 px
// (4 x 2 tiles).
void BM_SiftTiled(benchmark::State& state) {
  SetOpenCvThreads(1);
  std::unique_ptr<ThreadPool> pool;
  if (state.range(0) > 0) {
    pool = std::make_unique<ThreadPool>(static_cast<int>(state.range(0)));
  }
  const FrameFeatures whole = ExtractSift(Frame(), Options(0));
  FrameFeatures f;
  for (auto _ : state) {
    f = ExtractSift(Frame(), Options(320), pool.get());
    benchmark::DoNotOptimize(f);
  }
  state.counters["keypoints"] = double(f.keypoints.size());
  state.counters["agreement"] = Agreement(whole, f);  // Whole-frame kps found.
  state.counters["frames_per_s"] = benchmark::Counter(
      double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SiftTiled)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

struct MatchInput {
  FrameFeatures a, b;
  std::vector<FeatureMatch> exact;  // Brute-force reference.
};

const MatchInput& Input() {
  static const MatchInput input = [] {
    MatchInput in;
    SiftOptions o = Options(0);
    o.max_features = 4000;
    in.a = ExtractSift(Frame(), o);
    in.b = ExtractSift(WarpedFrame(), o);
    in.exact =
        MatchDescriptorsBruteForce(in.a.descriptors, in.b.descriptors, 0.7);
    return in;
  }();
  return input;
}

void BM_MatchBruteForce(benchmark::State& state) {
  const MatchInput& in = Input();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        MatchDescriptorsBruteForce(in.a.descriptors, in.b.descriptors, 0.7));
  }
  state.counters["matches"] = double(in.exact.size());
}
BENCHMARK(BM_MatchBruteForce)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: FLANN checks. Index built once per frame (as MatchFrames does); the
// timed part is the query. Recall: brute-force matches FLANN also returns.
void BM_MatchFlann(benchmark::State& state) {
  const MatchInput& in = Input();
  DescriptorMatchOptions options;
  options.flann_checks = static_cast<int>(state.range(0));
  const DescriptorIndex index(in.b.descriptors, options);
  std::vector<FeatureMatch> matches;
  for (auto _ : state) {
    matches = MatchDescriptors(in.a.descriptors, index, options);
    benchmark::DoNotOptimize(matches);
  }
  std::set<std::pair<int, int>> found;
  for (const FeatureMatch& m : matches) found.insert({m.index1, m.index2});
  int recalled = 0;
  for (const FeatureMatch& m : in.exact)
    recalled += found.count({m.index1, m.index2});
  state.counters["matches"] = double(matches.size());
  state.counters["recall"] =
      in.exact.empty() ? 0.0 : double(recalled) / in.exact.size();
}
BENCHMARK(BM_MatchFlann)
    ->Arg(16)
    ->Arg(32)
    ->Arg(64)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FlannIndexBuild(benchmark::State& state) {
  const MatchInput& in = Input();
  for (auto _ : state) {
    DescriptorIndex index(in.b.descriptors, DescriptorMatchOptions());
    benchmark::DoNotOptimize(index);
  }
}
BENCHMARK(BM_FlannIndexBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace vl
