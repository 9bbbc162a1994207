#pragma once

#include <cstdint>
#include <vector>

#include "localizer/base/image.h"

namespace vl {

// Which survey frames go into the map: every frame_step-th, minus frames that
// are black (lens cap, tunnel), blurred (motion blur: sharpness well below
// that of the neighbouring candidates) or static (the camera stood still, so
// the frame adds nothing but matching cost).
struct FrameSelectionOptions {
  int frame_step = 10;       // Candidate every K-th frame (frames, >= 1).
  double black_mean = 12.0;  // Mean grey level below this is black (0..255).
  // Sharpness (variance of the Laplacian) below this fraction of the median of
  // the neighbouring candidates counts as blurred (unitless, [0, 1)).
  double blur_ratio = 0.35;
  int blur_neighbours = 3;  // Candidates on each side for that median (count).
  // Mean absolute grey difference to the last selected frame (on thumbnails)
  // below this counts as static (grey levels, >= 0).
  double static_diff = 1.0;
  int thumbnail_width = 80;  // Thumbnail width for the static test (pixels).

  void Check() const;
};

// What selection needs to know of a candidate frame.
struct FrameMeasure {
  int frame_index = 0;
  double mean = 0.0;       // Mean grey level (0..255).
  double sharpness = 0.0;  // Variance of the Laplacian of the grey image.
  int thumb_width = 0, thumb_height = 0;  // Pixels.
  std::vector<uint8_t> thumbnail;         // Grey, area-averaged.
};

FrameMeasure MeasureFrame(const Image& image, int frame_index,
                          const FrameSelectionOptions& options);

// True for frame indices that are candidates (multiples of frame_step).
inline bool IsCandidate(int frame_index, const FrameSelectionOptions& options) {
  return frame_index % options.frame_step == 0;
}

struct FrameSelection {
  std::vector<int> selected;  // Positions into the measures, ascending.
  int candidates = 0;
  int black = 0;
  int blurred = 0;
  int static_frames = 0;
};

// Pure: black and blur tests per candidate, then the static test against the
// last selected frame, in order.
FrameSelection SelectFrames(const std::vector<FrameMeasure>& measures,
                            const FrameSelectionOptions& options);

}  // namespace vl
