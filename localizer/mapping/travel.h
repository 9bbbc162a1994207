#pragma once

#include <map>
#include <string>
#include <vector>

#include "localizer/geometry/tum.h"
#include "localizer/matching/matching.h"

namespace vl {

// How far the surveyor had travelled at each selected frame, from a track of
// their positions (survey ground truth, priors or GPS), so that the matching
// window can be given in metres of travel.
struct TravelOptions {
  // The track is sampled this often and the chords between samples summed,
  // seconds (> 0).
  double step_s = 1.0;
  // The same for a GPS track, seconds (> 0). A consumer fix errs by metres
  // from second to second, which summed at 1 Hz would double a walker's
  // travel; over 5 s the error moves much less than the walker. GPS
  // distances are horizontal: its height errs most.
  double gps_step_s = 5.0;
  // A sample further than this from the track's positions has none, seconds
  // (> 0).
  double max_gap_s = 2.0;

  void Check() const;
};

// The positions travel is measured on.
struct TravelTrack {
  Trajectory positions;  // Empty: travel unknown.
  std::string source;    // "survey ground truth", "priors", "gps"; "": none.
  bool gps = false;      // Sampled at gps_step_s, horizontal distances.
};

// The places of `frames` (ascending video frames, each with its time in
// `frame_times`), with the metres travelled from the track's first sample;
// NaN travel where the track does not reach a frame, and everywhere for an
// empty track.
std::vector<SurveyPlace> SurveyPlaces(const std::vector<int>& frames,
                                      const std::map<int, double>& frame_times,
                                      const TravelTrack& track,
                                      const TravelOptions& options);

}  // namespace vl
