#include "localizer/mapping/alignment.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "localizer/base/error.h"

namespace vl {

AlignSpec AlignSpec::Parse(const std::string& text) {
  AlignSpec spec;
  if (text == "survey-gt") {
    spec.method = Method::kSurveyGt;
  } else if (text == "none") {
    spec.method = Method::kNone;
  } else if (text.rfind("control:", 0) == 0 && text.size() > 8) {
    spec.method = Method::kControl;
    spec.file = text.substr(8);
  } else if (text.rfind("gps:", 0) == 0 && text.size() > 4) {
    spec.method = Method::kGps;
    spec.file = text.substr(4);
  } else {
    throw UsageError(
        "--align must be survey-gt, none, control:FILE or gps:FILE, not '" +
        text + "'");
  }
  return spec;
}

std::string AlignSpec::Name() const {
  switch (method) {
    case Method::kNone:
      return "none";
    case Method::kSurveyGt:
      return "survey-gt";
    case Method::kControl:
      return "control";
    case Method::kGps:
      return "gps";
  }
  return "none";
}

void AlignmentOptions::Check() const {
  CheckOption(max_time_gap_s > 0.0, "alignment: max_time_gap_s must be > 0");
  CheckOption(gps_huber_m > 0.0, "alignment: gps_huber_m must be > 0");
  sim3.Check();
}

std::optional<Eigen::Vector3d> PositionAt(const Trajectory& reference, double t,
                                          double max_gap_s) {
  if (reference.empty()) return std::nullopt;
  const auto after = std::lower_bound(
      reference.begin(), reference.end(), t,
      [](const StampedPose& p, double time) { return p.t < time; });
  const StampedPose* next = after != reference.end() ? &*after : nullptr;
  const StampedPose* prev =
      after != reference.begin() ? &*(after - 1) : nullptr;
  const bool next_ok = next != nullptr && next->t - t <= max_gap_s;
  const bool prev_ok = prev != nullptr && t - prev->t <= max_gap_s;
  if (next_ok && prev_ok && next->t > prev->t) {
    const double a = (t - prev->t) / (next->t - prev->t);
    return (1.0 - a) * prev->world_from_cam.translation +
           a * next->world_from_cam.translation;
  }
  if (next_ok && (!prev_ok || next->t - t <= t - prev->t)) {
    return next->world_from_cam.translation;
  }
  if (prev_ok) return prev->world_from_cam.translation;
  return std::nullopt;
}

namespace {

AlignmentResult FromSim3(const Sim3Result& fit, const std::string& method,
                         int used) {
  AlignmentResult result;
  result.method = method;
  result.points_used = used;
  result.ok = fit.ok();
  if (!fit.ok()) {
    result.message = method + " alignment failed with " + std::to_string(used) +
                     " usable points: " + fit.message;
    return result;
  }
  result.world_from_model = fit.dst_from_src;
  result.residuals_m = fit.residuals_m;
  result.rms_m = fit.rms_m;
  return result;
}

}  // namespace

AlignmentResult AlignCentres(const std::vector<TimedCentre>& centres,
                             const Trajectory& reference,
                             const Sim3Options& sim3, double max_time_gap_s,
                             const std::string& method) {
  Trajectory sorted = reference;
  std::sort(
      sorted.begin(), sorted.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<int> frames;
  for (const TimedCentre& c : centres) {
    const auto p = PositionAt(sorted, c.t, max_time_gap_s);
    if (!p) continue;
    // Frames beyond the last reference sample all get its position: keep one,
    // as repeated targets carry no information and make the fit degenerate.
    if (std::find(dst.begin(), dst.end(), *p) != dst.end()) continue;
    src.push_back(c.centre);
    dst.push_back(*p);
    frames.push_back(c.frame_index);
  }
  AlignmentResult result = FromSim3(EstimateSim3(src, dst, sim3), method,
                                    static_cast<int>(src.size()));
  if (result.ok) result.frames_used = std::move(frames);
  return result;
}

std::vector<ControlPoint> ReadControlPoints(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), "cannot open control points");
  std::string line;
  int line_no = 0;
  std::vector<ControlPoint> points;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    const std::string where = "line " + std::to_string(line_no);
    if (!header) {
      if (fields !=
          std::vector<std::string>{"id", "x", "y", "z", "lat", "lon", "alt"}) {
        throw FileError(path.string(),
                        where + ": expected header id,x,y,z,lat,lon,alt");
      }
      header = true;
      continue;
    }
    if (fields.size() != 7) {
      throw FileError(path.string(), where + ": expected 7 fields, found " +
                                         std::to_string(fields.size()));
    }
    ControlPoint p;
    p.id = fields[0];
    double v[6];
    for (int i = 0; i < 6; ++i) {
      std::size_t used = 0;
      try {
        v[i] = std::stod(fields[i + 1], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || !std::isfinite(v[i])) {
        throw FileError(path.string(),
                        where + ": bad number '" + fields[i + 1] + "'");
      }
    }
    p.xyz = Eigen::Vector3d(v[0], v[1], v[2]);
    p.geo = GeoPoint{v[3], v[4], v[5]};
    try {
      CheckGeoPoint(p.geo, "control point " + p.id);
    } catch (const ConfigError& e) {
      throw FileError(path.string(), where + ": " + e.what());
    }
    points.push_back(p);
  }
  if (!header) throw FileError(path.string(), "empty control points file");
  return points;
}

AlignmentResult AlignControlPoints(const std::vector<ControlPoint>& points,
                                   const GeoPoint& origin,
                                   const Sim3Options& sim3) {
  const EnuFrame enu(origin);
  std::vector<Eigen::Vector3d> src, dst;
  for (const ControlPoint& p : points) {
    src.push_back(p.xyz);
    dst.push_back(enu.ToEnu(p.geo));
  }
  return FromSim3(EstimateSim3(src, dst, sim3), "control",
                  static_cast<int>(src.size()));
}

Trajectory GpsTrajectory(const GpxTrack& track, const GeoPoint& origin,
                         double time_offset_s) {
  Trajectory trajectory;
  if (track.points.empty()) return trajectory;
  const EnuFrame enu(origin);
  const double t0 = track.points.front().t + time_offset_s;
  for (const GpxPoint& p : track.points) {
    StampedPose pose;
    pose.t = p.t - t0;
    pose.world_from_cam.translation = enu.ToEnu(p.position);
    pose.has_rotation = false;
    trajectory.push_back(pose);
  }
  return trajectory;
}

}  // namespace vl
