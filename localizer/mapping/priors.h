#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "localizer/geo/geodesy.h"
#include "localizer/geometry/tum.h"

namespace vl {

// Position priors for vl-build --priors and the accuracy each carries
// (docs/trajectory.md, "Priors"). A prior's sigma is its line's own (a TUM
// file's sigma column, a GPX fix's reported accuracy), else --prior-sigma-m,
// else its source's default: a TUM file is taken for a survey-grade track
// (centimetres), a GPX track for consumer GPS (metres).
struct PriorOptions {
  // TUM lines without a sigma column, metres (> 0).
  double survey_sigma_m = 0.05;
  // GPX fixes reporting neither accuracy nor hdop, metres (> 0).
  double gps_sigma_m = 5.0;
  // A GPX fix's sigma from its <hdop>: hdop times this user range error,
  // metres (> 0).
  double gps_uere_m = 5.0;

  void Check() const;
};

struct PriorTrack {
  Trajectory positions;  // Ascending in time; ENU about the origin for GPX.
  // Per position: its own sigma in metres, or 0 where the file gives none.
  std::vector<double> sigma_m;
  std::string source;  // "tum" or "gpx"; "" when empty.

  bool empty() const { return positions.empty(); }
  // Positions that carry their own sigma (count).
  int OwnSigmas() const;
};

// A TUM file (docs/trajectory.md) whose lines may end in one more column,
// the line's sigma in metres (5 or 9 values). Throws FileError naming the
// file and line on anything else or a sigma that is not positive.
PriorTrack ReadTumPriors(const std::filesystem::path& path);

// A GPX track's fixes as ENU positions about `origin`, on the video's clock
// (offset_s: seconds the video started after the first fix, as
// GpsTrajectory), each with its reported accuracy_m, else hdop times
// options.gps_uere_m, else none.
PriorTrack GpxPriors(const GpxTrack& track, const GeoPoint& origin,
                     double offset_s, const PriorOptions& options);

// The sigma of a prior at time t, metres: the own sigma of the position
// nearest in time, else `fallback`.
double PriorSigmaAt(const PriorTrack& track, double t, double fallback);

// The sigma of the source's positions without their own, metres:
// options.survey_sigma_m for "tum", options.gps_sigma_m for "gpx".
double DefaultPriorSigma(const PriorTrack& track, const PriorOptions& options);

}  // namespace vl
