#include "localizer/mapping/travel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "localizer/base/error.h"
#include "localizer/mapping/alignment.h"

namespace vl {

void TravelOptions::Check() const {
  CheckOption(step_s > 0.0 && gps_step_s > 0.0,
              "travel: step_s and gps_step_s must be > 0 seconds");
  CheckOption(max_gap_s > 0.0, "travel: max_gap_s must be > 0 seconds");
}

namespace {

// Arc length of the track at times t0, t0 + step, ... and its last time.
struct SampledArc {
  std::vector<double> times;   // Seconds, ascending.
  std::vector<double> metres;  // Cumulative, per sample.
  std::vector<char> known;     // Whether the sample has a position.
};

SampledArc SampleArc(const Trajectory& sorted, double step_s, bool horizontal,
                     double max_gap_s) {
  SampledArc arc;
  const double t0 = sorted.front().t, t_end = sorted.back().t;
  for (long k = 0; t0 + k * step_s < t_end; ++k) {
    arc.times.push_back(t0 + k * step_s);
  }
  arc.times.push_back(t_end);
  std::optional<Eigen::Vector3d> last;
  double metres = 0.0;
  for (double t : arc.times) {
    const std::optional<Eigen::Vector3d> p = PositionAt(sorted, t, max_gap_s);
    if (p && last) {
      Eigen::Vector3d d = *p - *last;
      if (horizontal) d.z() = 0.0;
      metres += d.norm();
    }
    if (p) last = p;
    arc.metres.push_back(metres);
    arc.known.push_back(p.has_value());
  }
  return arc;
}

// Travel at time t, linear between the samples around it; NaN outside the
// track or next to a sample without a position.
double TravelAt(const SampledArc& arc, double t) {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  const auto after = std::lower_bound(arc.times.begin(), arc.times.end(), t);
  if (after == arc.times.end()) return kUnknown;
  const std::size_t j = after - arc.times.begin();
  if (arc.times[j] == t) return arc.known[j] ? arc.metres[j] : kUnknown;
  if (j == 0 || !arc.known[j - 1] || !arc.known[j]) return kUnknown;
  const double w = (t - arc.times[j - 1]) / (arc.times[j] - arc.times[j - 1]);
  return (1.0 - w) * arc.metres[j - 1] + w * arc.metres[j];
}

}  // namespace

std::vector<SurveyPlace> SurveyPlaces(const std::vector<int>& frames,
                                      const std::map<int, double>& frame_times,
                                      const TravelTrack& track,
                                      const TravelOptions& options) {
  options.Check();
  std::vector<SurveyPlace> places;
  places.reserve(frames.size());
  for (int frame : frames) {
    SurveyPlace place{frame, frame_times.at(frame)};
    place.rank = static_cast<int>(places.size());
    places.push_back(place);
  }
  if (track.positions.empty()) return places;
  Trajectory sorted = track.positions;
  std::sort(
      sorted.begin(), sorted.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  const SampledArc arc =
      SampleArc(sorted, track.gps ? options.gps_step_s : options.step_s,
                track.gps, options.max_gap_s);
  for (SurveyPlace& place : places)
    place.travelled_m = TravelAt(arc, place.t_s);
  return places;
}

}  // namespace vl
