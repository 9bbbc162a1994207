#include "localizer/mapping/alignment.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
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
  } else if (text == "gps" || (text.rfind("gps:", 0) == 0 && text.size() > 4)) {
    spec.method = Method::kGps;
    if (text != "gps") spec.file = text.substr(4);
  } else if (text.rfind("distance:", 0) == 0) {
    spec.method = Method::kDistance;
    ParseDistance(text, &spec);
  } else {
    throw UsageError(
        "--align must be survey-gt, none, control:FILE, gps[:FILE] or "
        "distance:A,B,METRES, not '" +
        text + "'");
  }
  return spec;
}

OrientSpec OrientSpec::Parse(const std::string& text) {
  OrientSpec spec;
  if (text.empty() || text == "none") return spec;
  if (text == "gps" || (text.rfind("gps:", 0) == 0 && text.size() > 4)) {
    spec.gps = true;
    if (text != "gps") spec.file = text.substr(4);
    return spec;
  }
  throw UsageError("--orient must be none, gps or gps:FILE, not '" + text +
                   "'");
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
  CheckOption(gps_offset_max_sigma_s > 0.0,
              "alignment: gps_offset_max_sigma_s must be > 0");
  CheckOption(gps_up_lever_m >= 0.0, "alignment: gps_up_lever_m must be >= 0");
  CheckOption(camera_tilt_deg >= 0.0 && camera_tilt_deg < 90.0,
              "alignment: camera_tilt_deg must be in [0, 90)");
  CheckOption(gps_vertical_sigma_m > 0.0 && gps_error_correlation_s > 0.0,
              "alignment: gps_vertical_sigma_m and gps_error_correlation_s "
              "must be > 0");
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

// The centres as a position trajectory, sorted by time.
Trajectory CentreTrack(const std::vector<TimedCentre>& centres) {
  Trajectory track;
  for (const TimedCentre& c : centres) {
    StampedPose pose;
    pose.t = c.t;
    pose.world_from_cam.translation = c.centre;
    pose.has_rotation = false;
    track.push_back(pose);
  }
  std::sort(
      track.begin(), track.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  return track;
}

AlignmentResult WithFrames(AlignmentResult result, std::vector<int> frames) {
  if (result.ok) result.frames_used = std::move(frames);
  return result;
}

// Mapped centres paired with the reference's positions at their times.
struct CentrePairs {
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<Eigen::Quaterniond> src_rotation;  // model_from_cam.
  std::vector<Eigen::Quaterniond> dst_rotation;  // Identity where none.
  std::vector<int> frames;
  bool all_oriented = true;  // The reference had a rotation at every pair.
};

CentrePairs PairCentres(const std::vector<TimedCentre>& centres,
                        const Trajectory& reference, double max_time_gap_s) {
  Trajectory sorted = reference;
  std::sort(
      sorted.begin(), sorted.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  CentrePairs pairs;
  for (const TimedCentre& c : centres) {
    const auto p = PositionAt(sorted, c.t, max_time_gap_s);
    if (!p) continue;
    // Frames beyond the last reference sample all get its position: keep one,
    // as repeated targets carry no information and make the fit degenerate.
    if (std::find(pairs.dst.begin(), pairs.dst.end(), *p) != pairs.dst.end()) {
      continue;
    }
    pairs.src.push_back(c.centre);
    pairs.dst.push_back(*p);
    pairs.frames.push_back(c.frame_index);
    const auto pose = PoseAt(sorted, c.t, max_time_gap_s);
    pairs.all_oriented = pairs.all_oriented && pose.has_value();
    pairs.src_rotation.push_back(c.model_from_cam);
    pairs.dst_rotation.push_back(pose ? pose->rotation
                                      : Eigen::Quaterniond::Identity());
  }
  return pairs;
}

// The Sim3 fit of the pairs' centres alone.
AlignmentResult PlainFit(const CentrePairs& pairs, const Sim3Options& sim3,
                         const std::string& method) {
  return WithFrames(FromSim3(EstimateSim3(pairs.src, pairs.dst, sim3), method,
                             static_cast<int>(pairs.src.size())),
                    pairs.frames);
}

// Unit directions at one pair, in the model frame and in the world, whose
// tips at a lever's length are fitted beside the centres.
struct PairDirections {
  std::vector<Eigen::Vector3d> model, world;
};

// The fit of the pairs' centres and their directions' tips at lever_m
// (world metres; the centres' spread scales it into the model frame, even
// for collinear centres). Residuals and RMS are of the centres only.
AlignmentResult FitWithLevers(const CentrePairs& pairs,
                              const std::vector<PairDirections>& directions,
                              double lever_m, const Sim3Options& sim3,
                              const std::string& method) {
  const std::vector<Eigen::Vector3d>& src = pairs.src;
  const std::vector<Eigen::Vector3d>& dst = pairs.dst;
  const int used = static_cast<int>(src.size());
  const Eigen::Vector3d src_mean = Mean(src), dst_mean = Mean(dst);
  double src_spread = 0.0, dst_spread = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    src_spread += (src[i] - src_mean).squaredNorm();
    dst_spread += (dst[i] - dst_mean).squaredNorm();
  }
  if (src_spread <= 0.0 || dst_spread <= 0.0) {
    return PlainFit(pairs, sim3, method);
  }
  const double model_lever = lever_m * std::sqrt(src_spread / dst_spread);
  std::vector<Eigen::Vector3d> src_all = src, dst_all = dst;
  for (std::size_t i = 0; i < src.size(); ++i) {
    for (std::size_t k = 0; k < directions[i].model.size(); ++k) {
      src_all.push_back(src[i] + model_lever * directions[i].model[k]);
      dst_all.push_back(dst[i] + lever_m * directions[i].world[k]);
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
  return WithFrames(FromSim3(fit, method, used), pairs.frames);
}

// The cameras' mean up axis (image rows grow downwards: a camera's up is its
// -y axis) in the frame they are given in, as a unit vector; nullopt when
// they disagree on where up is (the mean of their up axes shorter than 0.5).
std::optional<Eigen::Vector3d> AgreedUp(
    const std::vector<Eigen::Quaterniond>& frame_from_cam) {
  if (frame_from_cam.empty()) return std::nullopt;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  for (const Eigen::Quaterniond& r : frame_from_cam) {
    up += r * -Eigen::Vector3d::UnitY();
  }
  up /= static_cast<double>(frame_from_cam.size());
  if (!(up.norm() >= 0.5)) return std::nullopt;
  return up.normalized();
}

}  // namespace

AlignmentResult AlignCentres(const std::vector<TimedCentre>& centres,
                             const Trajectory& reference,
                             const Sim3Options& sim3, double max_time_gap_s,
                             const std::string& method,
                             double orientation_lever_m) {
  const CentrePairs pairs = PairCentres(centres, reference, max_time_gap_s);
  if (!pairs.all_oriented || orientation_lever_m <= 0.0 ||
      pairs.src.size() < 3) {
    return PlainFit(pairs, sim3, method);
  }
  // Each camera's axes, in the model and as the reference has them.
  std::vector<PairDirections> axes(pairs.src.size());
  for (std::size_t i = 0; i < pairs.src.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
      axes[i].model.push_back(pairs.src_rotation[i] * e);
      axes[i].world.push_back(pairs.dst_rotation[i] * e);
    }
  }
  return FitWithLevers(pairs, axes, orientation_lever_m, sim3, method);
}

AlignmentResult AlignCentresUpright(const std::vector<TimedCentre>& centres,
                                    const Trajectory& reference,
                                    const Sim3Options& sim3,
                                    double max_time_gap_s,
                                    const std::string& method,
                                    double up_lever_m) {
  const CentrePairs pairs = PairCentres(centres, reference, max_time_gap_s);
  if (!AgreedUp(pairs.src_rotation) || up_lever_m <= 0.0 ||
      pairs.src.size() < 3) {
    return PlainFit(pairs, sim3, method);
  }
  std::vector<PairDirections> up(pairs.src.size());
  for (std::size_t i = 0; i < pairs.src.size(); ++i) {
    up[i].model.push_back(pairs.src_rotation[i] * -Eigen::Vector3d::UnitY());
    up[i].world.push_back(Eigen::Vector3d::UnitZ());
  }
  return FitWithLevers(pairs, up, up_lever_m, sim3, method);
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
  const Trajectory track = CentreTrack(centres);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = -low;
  for (const TimedCentre& c : centres) {
    low = low.cwiseMin(c.centre);
    high = high.cwiseMax(c.centre);
  }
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

// The rotation vector (horizontal) that turns the cameras' mean up axis in
// the world to vertical, or nullopt when they disagree on where up is.
std::optional<Eigen::Vector3d> CameraTilt(
    const Sim3d& world_from_model, const std::vector<TimedCentre>& centres) {
  std::vector<Eigen::Quaterniond> model_from_cam;
  for (const TimedCentre& c : centres)
    model_from_cam.push_back(c.model_from_cam);
  const std::optional<Eigen::Vector3d> model_up = AgreedUp(model_from_cam);
  if (!model_up) return std::nullopt;
  const Eigen::Vector3d up = world_from_model.rotation * *model_up;
  const Eigen::Vector3d axis = up.cross(Eigen::Vector3d::UnitZ());
  if (axis.norm() < 1e-12) return Eigen::Vector3d::Zero();
  return axis.normalized() * std::acos(std::clamp(up.z(), -1.0, 1.0));
}

// Information (inverse covariance, per radian^2) of the track's tilt, as
// a rotation about the east and north axes: the fixes' altitudes regressed
// on the centres' horizontal positions give the slopes, and turning by w
// about a horizontal axis gives the slope z x w.
Eigen::Matrix2d TrackTiltInformation(const std::vector<Eigen::Vector3d>& world,
                                     double duration_s,
                                     const AlignmentOptions& options) {
  const Eigen::Vector3d mean = Mean(world);
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& w : world) {
    const Eigen::Vector2d h = (w - mean).head<2>();
    spread += h * h.transpose();
  }
  const double n = static_cast<double>(world.size());
  const double independent =
      std::clamp(duration_s / options.gps_error_correlation_s, 1.0, n);
  const double sigma = options.gps_vertical_sigma_m;
  Eigen::Matrix2d slope_from_rotation;  // z x (wx, wy, 0) = (-wy, wx).
  slope_from_rotation << 0.0, -1.0, 1.0, 0.0;
  return slope_from_rotation.transpose() * spread * slope_from_rotation *
         (independent / n) / (sigma * sigma);
}

// `fit` with the residuals and RMS of its frames recomputed at its pose.
AlignmentResult WithResiduals(AlignmentResult fit,
                              const std::vector<TimedCentre>& centres,
                              const Trajectory& reference, double max_gap_s) {
  std::map<int, const TimedCentre*> by_frame;
  for (const TimedCentre& c : centres) by_frame[c.frame_index] = &c;
  Trajectory sorted = reference;
  std::sort(
      sorted.begin(), sorted.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  fit.residuals_m.clear();
  double sum_sq = 0.0;
  for (const int frame : fit.frames_used) {
    const TimedCentre& c = *by_frame.at(frame);
    const auto p = PositionAt(sorted, c.t, max_gap_s);
    if (!p) continue;
    const double r = (fit.world_from_model * c.centre - *p).norm();
    fit.residuals_m.push_back(r);
    sum_sq += r * r;
  }
  if (!fit.residuals_m.empty()) {
    fit.rms_m = std::sqrt(sum_sq / fit.residuals_m.size());
  }
  return fit;
}

}  // namespace

AlignmentResult LevelWithCameras(AlignmentResult fit,
                                 const std::vector<TimedCentre>& centres,
                                 const Trajectory& gps,
                                 const AlignmentOptions& options) {
  if (!fit.ok || options.camera_tilt_deg <= 0.0 || centres.size() < 2) {
    return fit;
  }
  const std::optional<Eigen::Vector3d> camera_tilt =
      CameraTilt(fit.world_from_model, centres);
  if (!camera_tilt) return fit;
  std::vector<Eigen::Vector3d> world;
  double first = centres.front().t, last = first;
  for (const TimedCentre& c : centres) {
    world.push_back(fit.world_from_model * c.centre);
    first = std::min(first, c.t);
    last = std::max(last, c.t);
  }
  const Eigen::Matrix2d track_info =
      TrackTiltInformation(world, last - first, options);
  const double s = options.camera_tilt_deg * M_PI / 180.0;
  const Eigen::Matrix2d camera_info = Eigen::Matrix2d::Identity() / (s * s);
  const Eigen::Vector2d turn = (track_info + camera_info)
                                   .ldlt()
                                   .solve(camera_info * camera_tilt->head<2>());
  const Eigen::Quaterniond level(Eigen::AngleAxisd(
      turn.norm(), turn.norm() > 0.0
                       ? Eigen::Vector3d(turn.x(), turn.y(), 0.0).normalized()
                       : Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d centroid = Mean(world);
  Sim3d& t = fit.world_from_model;
  t.rotation = (level * t.rotation).normalized();
  t.translation = level * (t.translation - centroid) + centroid;
  fit.levelled_deg = turn.norm() * 180.0 / M_PI;
  return WithResiduals(std::move(fit), centres, gps,
                       options.gps_max_time_gap_s);
}

namespace {

// Parameters of a fit at a clock offset: the similarity's 7 and the offset.
constexpr int kOffsetFitParameters = 8;

// One fit of the GPS fixes to the centres at a clock offset.
struct OffsetFit {
  double offset_s = 0.0;
  int used = 0;
  double rms_m = 0.0;
  bool ok = false;
  std::string message;  // Why the fit failed.
};

// Each fix is paired with the model centre interpolated at its video time
// (fix time - offset), if two mapped frames within max_gap_s bracket it. The
// centres are dense and nearly noise-free, the fixes sparse and noisy: so
// every fix counts once whatever the offset, where pairing each frame with
// the fixes interpolated at its time would weight a fix by how many frames
// fall near it, which changes with the offset and biases the search. With
// `only`, fixes whose flag is false are skipped.
// The centre at time t between two mapped frames within max_gap_s of it, or
// nullopt (never one frame's position alone, nor beyond the ends).
std::optional<Eigen::Vector3d> CentreBetweenFrames(
    const Trajectory& centre_track, double t, double max_gap_s) {
  const auto br = FindBracket(centre_track, t, max_gap_s,
                              /*extrapolate=*/false);
  if (!br || br->a == br->b) return std::nullopt;
  return (1.0 - br->w) * br->a->world_from_cam.translation +
         br->w * br->b->world_from_cam.translation;
}

// The fixes paired with centres at one offset, in the fixes' order.
struct PairedFixes {
  std::vector<std::size_t> fix;      // Index into the track.
  std::vector<Eigen::Vector3d> src;  // Centre, model frame.
  std::vector<Eigen::Vector3d> dst;  // Fix, world frame.
};

PairedFixes PairFixes(const Trajectory& centre_track, const Trajectory& gps,
                      double offset, double max_gap_s,
                      const std::vector<bool>* only) {
  PairedFixes pairs;
  for (std::size_t k = 0; k < gps.size(); ++k) {
    if (only != nullptr && !(*only)[k]) continue;
    const auto centre =
        CentreBetweenFrames(centre_track, gps[k].t - offset, max_gap_s);
    if (!centre) continue;
    pairs.fix.push_back(k);
    pairs.src.push_back(*centre);
    pairs.dst.push_back(gps[k].world_from_cam.translation);
  }
  return pairs;
}

OffsetFit FitAtOffset(const Trajectory& centre_track, const Trajectory& gps,
                      double offset, const Sim3Options& sim3, double max_gap_s,
                      const std::vector<bool>* only = nullptr) {
  const PairedFixes pairs =
      PairFixes(centre_track, gps, offset, max_gap_s, only);
  const AlignmentResult r = FromSim3(EstimateSim3(pairs.src, pairs.dst, sim3),
                                     "gps", static_cast<int>(pairs.src.size()));
  return OffsetFit{offset, r.points_used, r.rms_m, r.ok, r.message};
}

// Lag-one correlation of a series of vectors about their mean, pooled over
// the axes, clamped to [0, 0.99].
double LagOneCorrelation(const std::vector<Eigen::Vector3d>& series) {
  if (series.size() < 3) return 0.0;
  const Eigen::Vector3d mean = Mean(series);
  double lagged = 0.0, total = 0.0;
  for (std::size_t i = 0; i < series.size(); ++i) {
    total += (series[i] - mean).squaredNorm();
    if (i + 1 < series.size()) {
      lagged += (series[i] - mean).dot(series[i + 1] - mean);
    }
  }
  return total > 0.0 ? std::clamp(lagged / total, 0.0, 0.99) : 0.0;
}

// How much drifting GPS error widens the offset's variance over that of
// independent fixes, which the parabola assumes. Consumer GPS errors drift
// over tens of seconds, so neighbouring fixes share most of theirs. With
// fix errors correlated rho^|i-j| (rho: the fit's residuals' lag-one
// correlation, in fix order), a least-squares offset's variance grows by
// sum_ij rho^|i-j| x_i.x_j / sum_i x_i.x_i, where x_i, the centres'
// velocity at fix i about its mean, is how fix i's residual moves with the
// offset. 1 for independent errors; *rho gets the correlation.
double DriftInflation(const Trajectory& centre_track, const Trajectory& gps,
                      double offset, const Sim3Options& sim3, double max_gap_s,
                      const std::vector<bool>* only, double* rho) {
  *rho = 0.0;
  const PairedFixes pairs =
      PairFixes(centre_track, gps, offset, max_gap_s, only);
  const Sim3Result fit = EstimateSim3(pairs.src, pairs.dst, sim3);
  if (!fit.ok()) return 1.0;
  std::vector<Eigen::Vector3d> residuals, velocity;
  constexpr double kHalfStepS = 0.5;
  for (std::size_t i = 0; i < pairs.fix.size(); ++i) {
    residuals.push_back(pairs.dst[i] - fit.dst_from_src * pairs.src[i]);
    const double t = gps[pairs.fix[i]].t - offset;
    const auto ahead =
        CentreBetweenFrames(centre_track, t + kHalfStepS, max_gap_s);
    const auto behind =
        CentreBetweenFrames(centre_track, t - kHalfStepS, max_gap_s);
    velocity.push_back(ahead.value_or(pairs.src[i]) -
                       behind.value_or(pairs.src[i]));
  }
  *rho = LagOneCorrelation(residuals);
  const Eigen::Vector3d mean = Mean(velocity);
  for (Eigen::Vector3d& v : velocity) v -= mean;
  double correlated = 0.0, independent = 0.0;
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    independent += velocity[i].squaredNorm();
    double weight = 1.0;
    for (std::size_t j = i; j < velocity.size() && weight > 1e-4; ++j) {
      correlated +=
          (j == i ? 1.0 : 2.0) * weight * velocity[i].dot(velocity[j]);
      weight *= *rho;
    }
  }
  return independent > 0.0 ? std::max(1.0, correlated / independent) : 1.0;
}

// The fixes paired at both ends of [first, last]: one set for a fine search,
// so that its RMS does not jump as fixes at the ends of the walk drop out.
std::vector<bool> FixesPairedThroughout(const Trajectory& centre_track,
                                        const Trajectory& gps, double first,
                                        double last, double max_gap_s) {
  std::vector<bool> paired(gps.size(), false);
  for (std::size_t k = 0; k < gps.size(); ++k) {
    paired[k] =
        CentreBetweenFrames(centre_track, gps[k].t - first, max_gap_s) &&
        CentreBetweenFrames(centre_track, gps[k].t - last, max_gap_s);
  }
  return paired;
}

// Fits at first, first + step, ... <= last; `most` is the most fixes any
// of them paired and *most_failed why that fit failed ("" if it did not).
std::vector<OffsetFit> FitOffsets(const Trajectory& centre_track,
                                  const Trajectory& gps, double first,
                                  double last, double step,
                                  const Sim3Options& sim3, double max_gap_s,
                                  const std::vector<bool>* only, int* most,
                                  std::string* most_failed) {
  std::vector<OffsetFit> fits;
  *most = 0;
  const int steps = static_cast<int>(std::floor((last - first) / step + 1e-9));
  for (int i = 0; i <= steps; ++i) {
    OffsetFit f =
        FitAtOffset(centre_track, gps, first + i * step, sim3, max_gap_s, only);
    if (f.used > *most) {
      *most = f.used;
      *most_failed = f.ok ? "" : f.message;
    }
    fits.push_back(std::move(f));
  }
  return fits;
}

// The fits that pair at least 90% of the most fixes any fit pairs, so that
// a fit of a short stretch cannot stand in for the walk's.
std::vector<OffsetFit> Eligible(const std::vector<OffsetFit>& fits, int most) {
  std::vector<OffsetFit> kept;
  for (const OffsetFit& f : fits) {
    if (f.ok && 10 * f.used >= 9 * most) kept.push_back(f);
  }
  return kept;
}

// The fit of least RMS among `fits` (not empty).
const OffsetFit& LeastRms(const std::vector<OffsetFit>& fits) {
  return *std::min_element(
      fits.begin(), fits.end(),
      [](const OffsetFit& a, const OffsetFit& b) { return a.rms_m < b.rms_m; });
}

// The offset and its standard error from the parabola fitted to the sum of
// squared residuals over the fine search (one set of fixes): near its
// minimum the sum is c (offset - best)^2 + const, and the offset's variance
// is the residuals' variance over c. A parabola that does not open upwards
// means the fixes do not fix the offset: sigma is infinite.
GpsOffsetEstimate OffsetFromParabola(const std::vector<OffsetFit>& fits) {
  const OffsetFit* best = &LeastRms(fits);
  GpsOffsetEstimate estimate;
  estimate.offset_s = best->offset_s;
  estimate.fixes = best->used;
  estimate.sigma_s = std::numeric_limits<double>::infinity();
  if (fits.size() < 3 || 3 * best->used <= kOffsetFitParameters) {
    return estimate;
  }
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const OffsetFit& f : fits) {
    const double x = f.offset_s - best->offset_s;
    const Eigen::Vector3d row(1.0, x, x * x);
    normal += row * row.transpose();
    rhs += row * (f.rms_m * f.rms_m * f.used);
  }
  const Eigen::Vector3d abc = normal.ldlt().solve(rhs);
  if (!(abc[2] > 0.0)) return estimate;
  const double low = fits.front().offset_s, high = fits.back().offset_s;
  estimate.offset_s =
      std::clamp(best->offset_s - abc[1] / (2.0 * abc[2]), low, high);
  // Each fix gives three residuals.
  const double variance = best->rms_m * best->rms_m * best->used /
                          (3 * best->used - kOffsetFitParameters);
  estimate.sigma_s = std::sqrt(variance / abc[2]);
  return estimate;
}

// A coarse offset well away from the estimate (beyond 4 standard errors)
// whose fit is nearly as good: within 3 standard deviations in likelihood,
// the sum of squares larger by less than 9 residual variances (times the
// drift inflation, as the offset's variance). A walk whose
// sway repeats, or a steady straight one, fits its fixes as well at several
// offsets, and the local standard error cannot say so. NaN if none.
double RivalOffset(const std::vector<OffsetFit>& coarse_fits,
                   const GpsOffsetEstimate& estimate, double coarse_s,
                   double inflation) {
  const OffsetFit* best = &LeastRms(coarse_fits);
  const double dof = 3.0 * best->used - kOffsetFitParameters;
  const double radius = 4.0 * estimate.sigma_s + coarse_s;
  double rival = std::numeric_limits<double>::quiet_NaN();
  double rival_excess = 9.0;
  for (const OffsetFit& f : coarse_fits) {
    if (std::abs(f.offset_s - estimate.offset_s) <= radius) continue;
    const double excess =
        (f.rms_m * f.rms_m / (best->rms_m * best->rms_m) - 1.0) * dof /
        inflation;
    if (excess < rival_excess) {
      rival_excess = excess;
      rival = f.offset_s;
    }
  }
  return rival;
}

}  // namespace

std::optional<GpsOffsetEstimate> EstimateGpsOffset(
    const std::vector<TimedCentre>& centres, const GpxTrack& track,
    const GeoPoint& origin, double start_s, const Sim3Options& sim3,
    const AlignmentOptions& options, std::string* why) {
  const Trajectory gps = GpsTrajectory(track, origin);
  const Trajectory centre_track = CentreTrack(centres);
  const double range = options.gps_offset_range_s;
  const double coarse = options.gps_offset_coarse_s;
  const double gap = options.gps_max_time_gap_s;
  int most = 0;
  std::string most_failed;
  const std::vector<OffsetFit> all =
      FitOffsets(centre_track, gps, start_s - range, start_s + range, coarse,
                 sim3, gap, nullptr, &most, &most_failed);
  const std::vector<OffsetFit> rough = Eligible(all, most);
  if (rough.empty()) {
    if (why != nullptr) {
      *why = most_failed.empty() ? "no offset gives a fit" : most_failed;
    }
    return std::nullopt;
  }
  const OffsetFit& best = LeastRms(rough);
  // The fine search about the best coarse offset, widened and recentred
  // while the parabola's minimum falls near its edge or its standard error
  // is wide against it (metre-level noise: about half a second).
  double centre = best.offset_s, half_width = coarse;
  GpsOffsetEstimate estimate;
  for (int round = 0; round < 4; ++round) {
    const double first = centre - half_width, last = centre + half_width;
    const std::vector<bool> fixed =
        FixesPairedThroughout(centre_track, gps, first, last, gap);
    const double step = std::max(options.gps_offset_fine_s, half_width / 25.0);
    const std::vector<OffsetFit> near =
        FitOffsets(centre_track, gps, first, last, step, sim3, gap, &fixed,
                   &most, &most_failed);
    const std::vector<OffsetFit> fine = Eligible(near, most);
    if (fine.empty()) break;
    estimate = OffsetFromParabola(fine);
    const bool inside = std::abs(estimate.offset_s - centre) < 0.8 * half_width;
    if (inside && 2.0 * estimate.sigma_s <= half_width) break;
    if (!std::isfinite(estimate.sigma_s)) break;
    centre = estimate.offset_s;
    half_width =
        std::min(range, std::max(2.0 * half_width, 3.0 * estimate.sigma_s));
  }
  if (estimate.fixes == 0) {
    if (why != nullptr) {
      *why = "no fit near " + FormatFixed(best.offset_s, 2) + " s";
    }
    return std::nullopt;
  }
  const double inflation =
      DriftInflation(centre_track, gps, estimate.offset_s, sim3, gap, nullptr,
                     &estimate.fix_correlation);
  estimate.sigma_s *= std::sqrt(inflation);
  estimate.rival_s = RivalOffset(rough, estimate, coarse, inflation);
  return estimate;
}

}  // namespace vl
