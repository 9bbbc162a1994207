#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "groundtruth/annotate/path.h"
#include "localizer/geometry/tum.h"

namespace vl::annotate {

// Ordered landmarks passed on a walk, as distances along a route.
struct Landmarks {
  std::vector<std::string> ids;
  std::vector<double> distance_m;  // Along `route`, increasing.
  Polyline route;                  // Where the walker is at a given distance.
};

// landmarks.csv is either `id,x,y,z` (world metres, in walking order) or
// `id,distance_m` (along `path`, which is then required). With `path`, x,y,z
// landmarks are projected onto it (a pole stands beside the walked line);
// without it the route is the polyline through the landmarks. Throws FileError
// naming the file and line (non-increasing distances, too few landmarks).
Landmarks ReadLandmarks(const std::filesystem::path& file,
                        const std::optional<Polyline>& path);

struct PaceOptions {
  // An interval whose landmark-to-landmark distance matches the median pace
  // better with a landmark skipped is a missed click; at constant spacing that
  // is a gap of about twice the median interval. Gaps this far between step
  // counts are ambiguous and warned about.
  double ambiguity = 0.25;  // Fraction of a step (unitless).
  int first_landmark = 0;   // Landmark (index) of the first click.
  void Check() const;       // Throws ConfigError.
};

struct MissedClick {
  int landmark = 0;  // Index of the landmark with no click.
  std::string id;
  double t = 0.0;  // Interpolated passing time (s).
};

struct PaceGroundTruth {
  bool ok = false;
  std::string error;  // Why the clicks cannot be matched to the landmarks.
  std::vector<int> landmark_of_click;
  std::vector<MissedClick> missed;
  Trajectory positions;  // Position-only poses at the frame times.
};

// Ground truth at constant pace between consecutive clicks, at each of
// `frame_times` within [first click, last click].
PaceGroundTruth InterpolateConstantPace(const std::vector<double>& click_times,
                                        const Landmarks& landmarks,
                                        const std::vector<double>& frame_times,
                                        const PaceOptions& options);

// vl-annotate clicks --landmarks: constant-pace ground truth at
// `frame_times` between `click_times` at the landmarks of `landmarks_file`
// (along `path_file` unless it is empty), raised by height_m (metres).
// Throws Error naming the landmarks file when the clicks do not match them.
PaceGroundTruth ClickGroundTruth(const std::vector<double>& click_times,
                                 const std::vector<double>& frame_times,
                                 const std::filesystem::path& landmarks_file,
                                 const std::filesystem::path& path_file,
                                 const PaceOptions& options,
                                 double height_m = 0.0);

// The comment of such a ground-truth file: what it is (of `video`), and each
// missed click.
std::string ClickGroundTruthHeader(const std::string& video,
                                   const PaceGroundTruth& gt);

}  // namespace vl::annotate
