#include "localizer/mapping/priors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/mapping/alignment.h"

namespace vl {

void PriorOptions::Check() const {
  CheckOption(survey_sigma_m > 0.0 && gps_sigma_m > 0.0 && gps_uere_m > 0.0,
              "priors: default sigmas and the GPS user range error must be "
              "> 0 m");
}

int PriorTrack::OwnSigmas() const {
  return static_cast<int>(std::count_if(sigma_m.begin(), sigma_m.end(),
                                        [](double s) { return s > 0.0; }));
}

namespace {

// Positions (and their sigmas) in ascending time.
void SortByTime(PriorTrack* track) {
  std::vector<std::size_t> order(track->positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) {
                     return track->positions[a].t < track->positions[b].t;
                   });
  PriorTrack sorted;
  sorted.source = track->source;
  for (const std::size_t i : order) {
    sorted.positions.push_back(track->positions[i]);
    sorted.sigma_m.push_back(track->sigma_m[i]);
  }
  *track = std::move(sorted);
}

}  // namespace

PriorTrack ReadTumPriors(const std::filesystem::path& path) {
  PriorTrack track;
  track.source = "tum";
  for (const auto& [number, line] : DataLines(ReadFile(path))) {
    std::istringstream in(line);
    std::vector<std::string> tokens;
    std::string token;
    while (in >> token) tokens.push_back(token);
    double sigma = 0.0;
    std::string pose_text = line;
    if (tokens.size() == 5 || tokens.size() == 9) {
      const std::optional<double> parsed = ParseSingleNumber(tokens.back());
      if (!parsed || !(*parsed > 0.0) || !std::isfinite(*parsed)) {
        throw FileError(path.string(), "line " + std::to_string(number) +
                                           ": sigma '" + tokens.back() +
                                           "' is not a positive number");
      }
      sigma = *parsed;
      tokens.pop_back();
      pose_text.clear();
      for (const std::string& t : tokens) pose_text += t + " ";
    }
    std::string why;
    const std::optional<StampedPose> pose = ParseTumLine(pose_text, &why);
    if (!pose) {
      throw FileError(path.string(), "line " + std::to_string(number) + ": " +
                                         why + " (and an optional sigma)");
    }
    track.positions.push_back(*pose);
    track.sigma_m.push_back(sigma);
  }
  SortByTime(&track);
  return track;
}

PriorTrack GpxPriors(const GpxTrack& gpx, const GeoPoint& origin,
                     double offset_s, const PriorOptions& options) {
  PriorTrack track;
  track.source = "gpx";
  track.positions = GpsTrajectory(gpx, origin, offset_s);
  for (const GpxPoint& fix : gpx.points) {
    double sigma = 0.0;
    if (std::isfinite(fix.accuracy_m)) {
      sigma = fix.accuracy_m;
    } else if (std::isfinite(fix.hdop)) {
      sigma = fix.hdop * options.gps_uere_m;
    }
    track.sigma_m.push_back(sigma);
  }
  CheckOption(track.sigma_m.size() == track.positions.size(),
              "priors: one position per GPX fix");
  SortByTime(&track);
  return track;
}

double PriorSigmaAt(const PriorTrack& track, double t, double fallback) {
  const Trajectory& p = track.positions;
  if (p.empty()) return fallback;
  const auto after = std::lower_bound(
      p.begin(), p.end(), t,
      [](const StampedPose& pose, double time) { return pose.t < time; });
  std::size_t nearest = static_cast<std::size_t>(after - p.begin());
  if (nearest == p.size() ||
      (nearest > 0 && t - p[nearest - 1].t < p[nearest].t - t)) {
    --nearest;
  }
  const double own = track.sigma_m.at(nearest);
  return own > 0.0 ? own : fallback;
}

double DefaultPriorSigma(const PriorTrack& track, const PriorOptions& options) {
  return track.source == "gpx" ? options.gps_sigma_m : options.survey_sigma_m;
}

}  // namespace vl
