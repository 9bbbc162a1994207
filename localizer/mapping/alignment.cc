#include "localizer/mapping/alignment.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"

namespace vl {

namespace {

// "A,B,METRES" of --align distance:, into spec.
void ParseDistance(const std::string& text, AlignSpec* spec) {
  const std::string usage =
      "--align distance:A,B,METRES (two landmark ids "
      "and the taped distance between them), not '" +
      text + "'";
  const std::optional<std::vector<std::string>> fields =
      SplitCsvRecord(text.substr(9));
  if (!fields || fields->size() != 3 || (*fields)[0].empty() ||
      (*fields)[1].empty()) {
    throw UsageError(usage);
  }
  spec->landmark_a = (*fields)[0];
  spec->landmark_b = (*fields)[1];
  std::size_t used = 0;
  try {
    spec->distance_m = std::stod((*fields)[2], &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != (*fields)[2].size() ||
      !std::isfinite(spec->distance_m)) {
    throw UsageError(usage);
  }
  if (spec->distance_m <= 0.0) {
    throw UsageError("--align distance: the distance must be positive, not " +
                     (*fields)[2] + " m");
  }
  if (spec->landmark_a == spec->landmark_b) {
    throw UsageError("--align distance: the two landmarks are the same (" +
                     spec->landmark_a + ")");
  }
}

}  // namespace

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
  } else if (text.rfind("distance:", 0) == 0) {
    spec.method = Method::kDistance;
    ParseDistance(text, &spec);
  } else {
    throw UsageError(
        "--align must be survey-gt, none, control:FILE, gps:FILE or "
        "distance:A,B,METRES, not '" +
        text + "'");
  }
  return spec;
}

OrientSpec OrientSpec::Parse(const std::string& text) {
  OrientSpec spec;
  if (text.empty() || text == "none") return spec;
  if (text.rfind("gps:", 0) == 0 && text.size() > 4) {
    spec.gps = true;
    spec.file = text.substr(4);
    return spec;
  }
  throw UsageError("--orient must be none or gps:FILE, not '" + text + "'");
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
    case Method::kDistance:
      return "distance";
  }
  return "none";
}

GpsOffsetSpec GpsOffsetSpec::Parse(const std::string& text) {
  GpsOffsetSpec spec;
  if (text.empty()) return spec;
  if (text == "auto") {
    spec.mode = Mode::kEstimate;
    return spec;
  }
  std::size_t used = 0;
  try {
    spec.offset_s = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(spec.offset_s)) {
    throw UsageError("--gps-offset must be auto or a number of seconds, not '" +
                     text + "'");
  }
  spec.mode = Mode::kGiven;
  return spec;
}

void AlignmentOptions::Check() const {
  CheckOption(max_time_gap_s > 0.0, "alignment: max_time_gap_s must be > 0");
  CheckOption(gps_huber_m > 0.0, "alignment: gps_huber_m must be > 0");
  CheckOption(gps_max_time_gap_s > 0.0,
              "alignment: gps_max_time_gap_s must be > 0");
  CheckOption(landmark_max_time_gap_s > 0.0,
              "alignment: landmark_max_time_gap_s must be > 0");
  CheckOption(min_landmark_separation > 0.0,
              "alignment: min_landmark_separation must be > 0");
  CheckOption(gps_offset_range_s >= 0.0,
              "alignment: gps_offset_range_s must be >= 0");
  CheckOption(gps_offset_coarse_s > 0.0 && gps_offset_fine_s > 0.0 &&
                  gps_offset_fine_s <= gps_offset_coarse_s,
              "alignment: gps offset steps must be > 0, fine <= coarse");
  sim3.Check();
}

namespace {

// The reference poses bracketing time t: the pose is a + w * (b - a).
struct Bracket {
  const StampedPose* a = nullptr;
  const StampedPose* b = nullptr;
  double w = 0.0;
};

std::optional<Bracket> FindBracket(const Trajectory& reference, double t,
                                   double max_gap_s, bool extrapolate) {
  if (reference.empty()) return std::nullopt;
  const auto after = std::lower_bound(
      reference.begin(), reference.end(), t,
      [](const StampedPose& p, double time) { return p.t < time; });
  const StampedPose* next = after != reference.end() ? &*after : nullptr;
  const StampedPose* prev =
      after != reference.begin() ? &*(after - 1) : nullptr;
  const bool next_ok = next != nullptr && next->t - t <= max_gap_s;
  const bool prev_ok = prev != nullptr && t - prev->t <= max_gap_s;
  if (extrapolate && (next_ok || prev_ok) && reference.size() > 1) {
    // The two poses around t, or the two at the end t lies beyond.
    const std::size_t hi = std::clamp<std::size_t>(after - reference.begin(), 1,
                                                   reference.size() - 1);
    const StampedPose* a = &reference[hi - 1];
    const StampedPose* b = &reference[hi];
    if (!(b->t > a->t)) return Bracket{a, a, 0.0};
    return Bracket{a, b, (t - a->t) / (b->t - a->t)};
  }
  if (next_ok && prev_ok && next->t > prev->t) {
    return Bracket{prev, next, (t - prev->t) / (next->t - prev->t)};
  }
  if (next_ok && (!prev_ok || next->t - t <= t - prev->t)) {
    return Bracket{next, next, 0.0};
  }
  if (prev_ok) return Bracket{prev, prev, 0.0};
  return std::nullopt;
}

}  // namespace

std::optional<Eigen::Vector3d> PositionAt(const Trajectory& reference, double t,
                                          double max_gap_s, bool extrapolate) {
  const auto br = FindBracket(reference, t, max_gap_s, extrapolate);
  if (!br) return std::nullopt;
  return (1.0 - br->w) * br->a->world_from_cam.translation +
         br->w * br->b->world_from_cam.translation;
}

std::optional<Rigid3d> PoseAt(const Trajectory& reference, double t,
                              double max_gap_s) {
  const auto br = FindBracket(reference, t, max_gap_s, false);
  if (!br || !br->a->has_rotation || !br->b->has_rotation) return std::nullopt;
  return Interpolate(br->a->world_from_cam, br->b->world_from_cam, br->w);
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

Eigen::Vector3d Mean(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

AlignmentResult WithFrames(AlignmentResult result, std::vector<int> frames) {
  if (result.ok) result.frames_used = std::move(frames);
  return result;
}

}  // namespace

AlignmentResult AlignCentres(const std::vector<TimedCentre>& centres,
                             const Trajectory& reference,
                             const Sim3Options& sim3, double max_time_gap_s,
                             const std::string& method,
                             double orientation_lever_m) {
  Trajectory sorted = reference;
  std::sort(
      sorted.begin(), sorted.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<Eigen::Quaterniond> src_rotation, dst_rotation;
  std::vector<int> frames;
  bool all_oriented = true;
  for (const TimedCentre& c : centres) {
    const auto p = PositionAt(sorted, c.t, max_time_gap_s);
    if (!p) continue;
    // Frames beyond the last reference sample all get its position: keep one,
    // as repeated targets carry no information and make the fit degenerate.
    if (std::find(dst.begin(), dst.end(), *p) != dst.end()) continue;
    src.push_back(c.centre);
    dst.push_back(*p);
    frames.push_back(c.frame_index);
    const auto pose = PoseAt(sorted, c.t, max_time_gap_s);
    all_oriented = all_oriented && pose.has_value();
    src_rotation.push_back(c.model_from_cam);
    dst_rotation.push_back(pose ? pose->rotation
                                : Eigen::Quaterniond::Identity());
  }
  const int used = static_cast<int>(src.size());
  if (!all_oriented || orientation_lever_m <= 0.0 || src.size() < 3) {
    return WithFrames(FromSim3(EstimateSim3(src, dst, sim3), method, used),
                      std::move(frames));
  }
  // The spread of the centres fixes the scale of the lever in the model
  // frame (even for collinear centres); the axis tips then fix the rotation.
  const Eigen::Vector3d src_mean = Mean(src), dst_mean = Mean(dst);
  double src_spread = 0.0, dst_spread = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    src_spread += (src[i] - src_mean).squaredNorm();
    dst_spread += (dst[i] - dst_mean).squaredNorm();
  }
  if (src_spread <= 0.0 || dst_spread <= 0.0) {
    return WithFrames(FromSim3(EstimateSim3(src, dst, sim3), method, used),
                      std::move(frames));
  }
  const double model_lever =
      orientation_lever_m * std::sqrt(src_spread / dst_spread);
  std::vector<Eigen::Vector3d> src_all = src, dst_all = dst;
  for (std::size_t i = 0; i < src.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
      src_all.push_back(src[i] + model_lever * (src_rotation[i] * e));
      dst_all.push_back(dst[i] + orientation_lever_m * (dst_rotation[i] * e));
    }
  }
  Sim3Result fit = EstimateSim3(src_all, dst_all, sim3);
  if (fit.ok()) {
    fit.residuals_m.clear();
    fit.max_residual_m = 0.0;
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < src.size(); ++i) {
      const double r = (fit.dst_from_src * src[i] - dst[i]).norm();
      fit.residuals_m.push_back(r);
      sum_sq += r * r;
      fit.max_residual_m = std::max(fit.max_residual_m, r);
    }
    fit.rms_m = std::sqrt(sum_sq / src.size());
  }
  return WithFrames(FromSim3(fit, method, used), std::move(frames));
}

namespace {

// The time of landmark `id` among `passes`, or nullopt.
std::optional<double> PassTime(const std::vector<LandmarkPass>& passes,
                               const std::string& id) {
  for (const LandmarkPass& p : passes) {
    if (p.id == id) return p.t;
  }
  return std::nullopt;
}

}  // namespace

AlignmentResult AlignDistance(const std::vector<TimedCentre>& centres,
                              const std::vector<LandmarkPass>& passes,
                              const AlignSpec& spec,
                              const AlignmentOptions& options) {
  AlignmentResult result;
  result.method = "distance";
  result.orientation = "none";
  result.taped_distance_m = spec.distance_m;
  Trajectory track;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = -low;
  for (const TimedCentre& c : centres) {
    StampedPose pose;
    pose.t = c.t;
    pose.world_from_cam.translation = c.centre;
    pose.has_rotation = false;
    track.push_back(pose);
    low = low.cwiseMin(c.centre);
    high = high.cwiseMax(c.centre);
  }
  std::sort(
      track.begin(), track.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  Eigen::Vector3d position[2];
  const std::string ids[2] = {spec.landmark_a, spec.landmark_b};
  for (int i = 0; i < 2; ++i) {
    const std::optional<double> t = PassTime(passes, ids[i]);
    if (!t) {
      result.message = "distance alignment: no landmark " + ids[i];
      return result;
    }
    // A pass clicked after the last mapped frame (or before the first) is
    // extrapolated, not put where that frame is, short by what the walker
    // covered since (at 1.4 m/s, 0.1 s after it is 1.4% of a 10 m distance).
    const auto p = PositionAt(track, *t, options.landmark_max_time_gap_s,
                              /*extrapolate=*/true);
    if (!p) {
      result.message = "distance alignment: no mapped frame within " +
                       FormatGeneral(options.landmark_max_time_gap_s, 3) +
                       " s of landmark " + ids[i] + " (passed at " +
                       FormatFixed(*t, 2) + " s)";
      return result;
    }
    position[i] = *p;
  }
  result.model_distance = (position[1] - position[0]).norm();
  const double extent = centres.empty() ? 0.0 : (high - low).norm();
  if (!(result.model_distance > options.min_landmark_separation * extent)) {
    result.message = "distance alignment: landmarks " + ids[0] + " and " +
                     ids[1] + " are at the same place in the model";
    return result;
  }
  result.ok = true;
  result.points_used = 2;
  result.world_from_model.scale = spec.distance_m / result.model_distance;
  return result;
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

namespace {

// Fits at offsets first, first + step, ... <= last; the best as
// EstimateGpsOffset defines it, or nullopt.
struct OffsetFit {
  double offset_s = 0.0;
  int used = 0;
  double rms_m = 0.0;
};

std::optional<double> BestOffset(const std::vector<TimedCentre>& centres,
                                 const Trajectory& gps, double first,
                                 double last, double step,
                                 const Sim3Options& sim3, double max_gap_s,
                                 std::string* why) {
  std::vector<OffsetFit> fits;
  int most = 0;
  std::string most_failed;  // Why the fit pairing the most centres failed.
  const int steps = static_cast<int>(std::floor((last - first) / step + 1e-9));
  for (int i = 0; i <= steps; ++i) {
    const double offset = first + i * step;
    Trajectory shifted = gps;
    for (StampedPose& p : shifted) p.t -= offset;
    const AlignmentResult r =
        AlignCentres(centres, shifted, sim3, max_gap_s, "gps");
    if (r.points_used > most) {
      most = r.points_used;
      most_failed = r.ok ? "" : r.message;
    }
    if (r.ok) fits.push_back({offset, r.points_used, r.rms_m});
  }
  std::optional<OffsetFit> best;
  for (const OffsetFit& f : fits) {
    if (10 * f.used < 9 * most) continue;
    if (!best || f.rms_m < best->rms_m) best = f;
  }
  if (!best) {
    if (why != nullptr) {
      *why = most_failed.empty() ? "no offset gives a fit" : most_failed;
    }
    return std::nullopt;
  }
  return best->offset_s;
}

}  // namespace

std::optional<double> EstimateGpsOffset(const std::vector<TimedCentre>& centres,
                                        const GpxTrack& track,
                                        const GeoPoint& origin, double start_s,
                                        const Sim3Options& sim3,
                                        const AlignmentOptions& options,
                                        std::string* why) {
  const Trajectory gps = GpsTrajectory(track, origin);
  const double range = options.gps_offset_range_s;
  const double coarse = options.gps_offset_coarse_s;
  const std::optional<double> rough =
      BestOffset(centres, gps, start_s - range, start_s + range, coarse, sim3,
                 options.gps_max_time_gap_s, why);
  if (!rough) return std::nullopt;
  return BestOffset(centres, gps, *rough - coarse, *rough + coarse,
                    options.gps_offset_fine_s, sim3, options.gps_max_time_gap_s,
                    why);
}

}  // namespace vl
