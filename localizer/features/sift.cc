#include "localizer/features/sift.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {
namespace {

// A keypoint with its descriptor row, before assembly into FrameFeatures.
struct Detection {
  Keypoint keypoint;
  const uint8_t* descriptor = nullptr;  // Into the owning tile's cv::Mat.
};

// OpenCV 4.6's SIFT upsamples the frame x2 (pixel centres kept) and halves the
// coordinates found there, which puts keypoints 0.25 px right of and below
// the pixel-centre convention of docs/frames.md.
constexpr float kOpenCvSiftOffsetPx = 0.25f;

struct TileResult {
  cv::Mat descriptors;  // Owns the rows `detections` point into.
  std::vector<Detection> detections;
};

// Core [x0, x1) x [y0, y1) and the tile (core grown by the overlap).
struct Tile {
  cv::Rect core;
  cv::Rect region;
  bool first_col, last_col, first_row, last_row;
};

std::vector<int> Cuts(int length, int tile_size) {
  const int n = std::max(
      1,
      static_cast<int>(std::lround(static_cast<double>(length) / tile_size)));
  std::vector<int> cuts(n + 1);
  for (int i = 0; i <= n; ++i) {
    cuts[i] = static_cast<int>(static_cast<long>(length) * i / n);
  }
  return cuts;
}

std::vector<Tile> MakeTiles(int width, int height, const SiftOptions& options) {
  const std::vector<int> xs = Cuts(width, options.tile_size_px);
  const std::vector<int> ys = Cuts(height, options.tile_size_px);
  const int overlap = options.tile_overlap_px;
  std::vector<Tile> tiles;
  for (size_t r = 0; r + 1 < ys.size(); ++r) {
    for (size_t c = 0; c + 1 < xs.size(); ++c) {
      Tile tile;
      tile.core = cv::Rect(xs[c], ys[r], xs[c + 1] - xs[c], ys[r + 1] - ys[r]);
      const int x0 = std::max(0, xs[c] - overlap);
      const int y0 = std::max(0, ys[r] - overlap);
      const int x1 = std::min(width, xs[c + 1] + overlap);
      const int y1 = std::min(height, ys[r + 1] + overlap);
      tile.region = cv::Rect(x0, y0, x1 - x0, y1 - y0);
      tile.first_col = c == 0;
      tile.last_col = c + 2 == xs.size();
      tile.first_row = r == 0;
      tile.last_row = r + 2 == ys.size();
      tiles.push_back(tile);
    }
  }
  return tiles;
}

// Half-open core test; frame-edge tiles own everything beyond the edge (SIFT's
// sub-pixel refinement can put a keypoint a fraction outside the frame).
bool CoreContains(const Tile& tile, float x, float y) {
  const float inf = std::numeric_limits<float>::infinity();
  const float x0 = tile.first_col ? -inf : static_cast<float>(tile.core.x);
  const float x1 = tile.last_col ? inf : static_cast<float>(tile.core.br().x);
  const float y0 = tile.first_row ? -inf : static_cast<float>(tile.core.y);
  const float y1 = tile.last_row ? inf : static_cast<float>(tile.core.br().y);
  return x >= x0 && x < x1 && y >= y0 && y < y1;
}

TileResult RunSift(const cv::Mat& grey, const SiftOptions& options) {
  // One detector per call: cv::SIFT objects are cheap and not shared, which
  // keeps ExtractSift reentrant.
  cv::Ptr<cv::SIFT> sift = cv::SIFT::create(
      options.max_features, options.octave_layers, options.contrast_threshold,
      options.edge_threshold, options.sigma, CV_8U);
  std::vector<cv::KeyPoint> keypoints;
  TileResult result;
  sift->detectAndCompute(grey, cv::noArray(), keypoints, result.descriptors);
  result.detections.reserve(keypoints.size());
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const cv::KeyPoint& kp = keypoints[i];
    Detection d;
    d.keypoint.xy = Eigen::Vector2f(kp.pt.x - kOpenCvSiftOffsetPx,
                                    kp.pt.y - kOpenCvSiftOffsetPx);
    d.keypoint.scale = kp.size;
    d.keypoint.angle = kp.angle;
    d.keypoint.response = kp.response;
    d.descriptor = result.descriptors.ptr<uint8_t>(static_cast<int>(i));
    result.detections.push_back(d);
  }
  return result;
}

FrameFeatures Assemble(std::vector<Detection> detections, int max_features) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) {
                     return a.keypoint.response > b.keypoint.response;
                   });
  if (max_features > 0 && static_cast<int>(detections.size()) > max_features) {
    detections.resize(max_features);
  }
  FrameFeatures features;
  features.keypoints.reserve(detections.size());
  features.descriptors.resize(static_cast<Eigen::Index>(detections.size()),
                              kDescriptorDim);
  for (size_t i = 0; i < detections.size(); ++i) {
    features.keypoints.push_back(detections[i].keypoint);
    std::copy_n(detections[i].descriptor, kDescriptorDim,
                features.descriptors.row(static_cast<Eigen::Index>(i)).data());
  }
  return features;
}

}  // namespace

void SiftOptions::Check() const {
  CheckOption(max_features >= 0, "sift.max_features must be >= 0");
  CheckOption(tile_size_px == 0 || tile_size_px >= 64,
              "sift.tile_size_px must be 0 (whole frame) or >= 64, got " +
                  std::to_string(tile_size_px));
  CheckOption(tile_overlap_px >= 0, "sift.tile_overlap_px must be >= 0");
  CheckOption(tile_size_px == 0 || tile_overlap_px < tile_size_px,
              "sift.tile_overlap_px must be smaller than tile_size_px");
  CheckOption(octave_layers >= 1 && octave_layers <= 10,
              "sift.octave_layers must be in [1, 10]");
  CheckOption(contrast_threshold > 0.0, "sift.contrast_threshold must be > 0");
  CheckOption(edge_threshold > 1.0, "sift.edge_threshold must be > 1");
  CheckOption(sigma > 0.0, "sift.sigma must be > 0");
}

FrameFeatures ExtractSift(const Image& image, const SiftOptions& options,
                          ThreadPool* pool) {
  options.Check();
  if (image.empty()) return {};
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(AsMat(image), grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = AsMat(image);
  }

  const bool tiled = options.tile_size_px > 0 &&
                     (image.width() > options.tile_size_px * 3 / 2 ||
                      image.height() > options.tile_size_px * 3 / 2);
  if (!tiled) {
    TileResult whole = RunSift(grey, options);
    return Assemble(std::move(whole.detections), options.max_features);
  }

  const std::vector<Tile> tiles =
      MakeTiles(image.width(), image.height(), options);
  std::vector<TileResult> results(tiles.size());
  auto run_tile = [&](size_t t) {
    const Tile& tile = tiles[t];
    // A tile never needs more than the frame's budget: the frame's strongest
    // max_features are among each tile's strongest max_features.
    results[t] = RunSift(grey(tile.region).clone(), options);
    std::vector<Detection>& kept = results[t].detections;
    auto end = std::remove_if(kept.begin(), kept.end(), [&](Detection& d) {
      d.keypoint.xy += Eigen::Vector2f(static_cast<float>(tile.region.x),
                                       static_cast<float>(tile.region.y));
      return !CoreContains(tile, d.keypoint.xy.x(), d.keypoint.xy.y());
    });
    kept.erase(end, kept.end());
  };
  if (pool != nullptr) {
    pool->ParallelFor(0, tiles.size(), run_tile);
  } else {
    for (size_t t = 0; t < tiles.size(); ++t) run_tile(t);
  }
  std::vector<Detection> all;
  for (const TileResult& r : results) {
    all.insert(all.end(), r.detections.begin(), r.detections.end());
  }
  return Assemble(std::move(all), options.max_features);
}

void SetOpenCvThreads(int num_threads) {
  cv::setNumThreads(std::max(1, num_threads));
}

int OpenCvThreads() { return cv::getNumThreads(); }

}  // namespace vl
