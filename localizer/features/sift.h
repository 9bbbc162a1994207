#pragma once

#include "localizer/base/image.h"
#include "localizer/base/thread_pool.h"
#include "localizer/features/keypoints.h"

namespace vl {

// SIFT extraction (OpenCV's cv::SIFT) on a whole frame or on overlapping tiles
// computed in parallel. Tiles: the frame is cut into a grid of cores of about
// tile_size_px; each tile is its core grown by tile_overlap_px on every side
// (clipped to the frame), so that SIFT sees enough context around the core. A
// keypoint is kept only from the tile whose core contains it, so keypoints near
// tile borders are neither lost nor doubled.
struct SiftOptions {
  // Keypoints kept per frame, the strongest by response; 0 keeps all.
  int max_features = 8000;
  // Side of a tile core, pixels; 0 = whole-frame mode (no tiling). Frames
  // under 1.5 tiles in both directions are processed whole.
  int tile_size_px = 0;
  // Context added around each tile core, pixels. SIFT ignores ~5 px at image
  // borders and its blobs span several sigma, so keep this >= 16.
  int tile_overlap_px = 48;
  int octave_layers = 3;             // Scales per octave (count).
  double contrast_threshold = 0.04;  // Unitless (OpenCV's, divided by layers).
  double edge_threshold = 10.0;      // Unitless ratio of principal curvatures.
  double sigma = 1.6;                // Base Gaussian blur, pixels.

  void Check() const;  // Throws ConfigError.
};

// Keypoints with xy in pixels (pixel-centre convention: (0,0) is the centre of
// the top-left pixel) and uint8 descriptors. Grey or BGR input. Reentrant:
// callers may extract several frames at once. With tiling, tiles run on `pool`
// (if not null; the calling thread helps). Output order: by descending
// response, so truncating keeps the strongest.
FrameFeatures ExtractSift(const Image& image, const SiftOptions& options,
                          ThreadPool* pool = nullptr);

// OpenCV parallelises inside cv::SIFT (and other calls) with its own threads.
// Tools call this once with their --threads value so that OpenCV honours it
// too; 1 when extraction already runs on vl's pool across tiles or frames.
void SetOpenCvThreads(int num_threads);
// The threads OpenCV's parallel calls may use now.
int OpenCvThreads();

}  // namespace vl
