#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "localizer/base/image.h"

namespace vl {

// A 2D image point tied to the 3D model point it was matched to.
struct TrackedPoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();   // Pixels, current frame.
  int64_t point_id = -1;                          // Model point id.
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // Model point, world frame.
  float descriptor_distance = 0.0f;  // L2 distance of the 2D-3D match.
  int matched_frame = -1;            // Frame index the match was computed on.
  // Its move over the last track, previous frame to this one, pixels (zero
  // when just matched): the image motion a rolling shutter's correction uses.
  Eigen::Vector2d last_step = Eigen::Vector2d::Zero();
};

struct TrackerOptions {
  // Side of the LK search window, pixels. 15 rather than OpenCV's 21: per
  // frame 3.8 instead of 5.8 ms for 300 points (klt_tracker_benchmark), and
  // no less accurate on the synthetic street.
  int window_px = 15;
  int pyramid_levels = 3;            // Pyramid levels above the base image.
  int max_iterations = 30;           // LK iterations per level.
  double epsilon = 0.01;             // LK convergence threshold, pixels.
  double forward_backward_px = 0.5;  // Max forward-backward error, pixels.
  double min_eigenvalue =
      1e-4;                // LK minimum eigenvalue (cv::calcOpticalFlowPyrLK).
  double border_px = 2.0;  // Points closer to the border are dropped, pixels.

  void Check() const;
};

struct TrackResult {
  std::vector<TrackedPoint> points;  // Survivors, positions in the next frame.
  int lost = 0;                      // Points that failed and left the set.
};

// A frame prepared for tracking: its grey image pyramid, built once and used
// as the `next` frame of one track and the `previous` frame of the following
// ones (a video's frames are each built once instead of twice per track).
// Copies share the pyramid, which is immutable: safe to read from threads.
class TrackingFrame {
 public:
  TrackingFrame() = default;
  // Grey or BGR; the pyramid follows options' window and levels.
  TrackingFrame(const Image& image, const TrackerOptions& options);

  bool empty() const { return impl_ == nullptr; }
  int width() const;
  int height() const;

  struct Impl;  // OpenCV's pyramid, kept out of this header.
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

// Tracks `points` from `previous` to `next` with pyramidal Lucas-Kanade and a
// forward-backward check: a point whose backward track returns farther than
// forward_backward_px from its start, or that leaves the image, is dropped.
// Both frames must have the same size and be built with the same options.
TrackResult TrackPoints(const TrackingFrame& previous,
                        const TrackingFrame& next,
                        const std::vector<TrackedPoint>& points,
                        const TrackerOptions& options);
// The same, with each point's search in `next` starting at `guesses[i]` (its
// predicted position there, one per point) instead of where it was in
// `previous`: across large motion, a good guess keeps the point within the
// pyramid's reach. The forward-backward check is unchanged.
TrackResult TrackPoints(const TrackingFrame& previous,
                        const TrackingFrame& next,
                        const std::vector<TrackedPoint>& points,
                        const TrackerOptions& options,
                        const std::vector<Eigen::Vector2d>& guesses);
// The same from images (grey or BGR), building both pyramids.
TrackResult TrackPoints(const Image& previous, const Image& next,
                        const std::vector<TrackedPoint>& points,
                        const TrackerOptions& options);

}  // namespace vl
