#include "groundtruth/annotate/pace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <spdlog/spdlog.h>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/stats.h"

namespace vl::annotate {
Landmarks ReadLandmarks(const std::filesystem::path& file,
                        const std::optional<Polyline>& path) {
  const CsvTable table = ReadCsv(file);
  table.RequireColumns({"id"});
  const int id = table.Column("id");
  Landmarks out;
  std::vector<Eigen::Vector3d> points;
  if (table.Column("distance_m") >= 0) {
    if (!path) {
      throw FileError(file.string(),
                      "landmarks given as distances need a path (--path)");
    }
    const int d = table.Column("distance_m");
    for (const auto& row : table.rows()) {
      out.ids.push_back(table.Text(row, id));
      out.distance_m.push_back(table.Number(row, d));
    }
    out.route = *path;
  } else {
    table.RequireColumns({"x", "y", "z"});
    const int x = table.Column("x"), y = table.Column("y"),
              z = table.Column("z");
    for (const auto& row : table.rows()) {
      out.ids.push_back(table.Text(row, id));
      points.emplace_back(table.Number(row, x), table.Number(row, y),
                          table.Number(row, z));
    }
    if (path) {
      for (const auto& p : points) out.distance_m.push_back(path->Project(p));
      out.route = *path;
    } else {
      double s = 0.0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (i > 0) s += (points[i] - points[i - 1]).norm();
        out.distance_m.push_back(s);
      }
      out.route = Polyline(points);
    }
  }
  if (out.ids.size() < 2)
    throw FileError(file.string(), "need at least two landmarks");
  for (std::size_t i = 1; i < out.distance_m.size(); ++i) {
    if (!(out.distance_m[i] > out.distance_m[i - 1])) {
      throw FileError(file.string(),
                      "line " + std::to_string(table.rows()[i].line) +
                          ": landmark '" + out.ids[i] +
                          "' is not beyond the previous one along the route");
    }
  }
  return out;
}

void PaceOptions::Check() const {
  CheckOption(ambiguity > 0 && ambiguity < 0.5,
              "pace: ambiguity must be in (0, 0.5)");
  CheckOption(first_landmark >= 0, "pace: first_landmark must be >= 0");
}

namespace {

// Why `m` clicks cannot be matched to the landmarks available, or "".
std::string ClickCountProblem(int m, int available,
                              const PaceOptions& options) {
  if (m >= 2 && m <= available) return "";
  std::ostringstream why;
  why << m << " clicks for " << available << " landmarks";
  if (options.first_landmark > 0)
    why << " (from landmark " << options.first_landmark << ")";
  why << (m < 2 ? ": need at least two clicks"
                : ": more clicks than landmarks; remove extra clicks (e.g. "
                  "with --times)");
  return why.str();
}

// Walking pace, m/s: the median spacing over the median interval, both
// robust to a few missed clicks.
double MedianPace(const std::vector<double>& click_times,
                  const std::vector<double>& s) {
  std::vector<double> spacing, intervals;
  for (std::size_t i = 1; i < s.size(); ++i) spacing.push_back(s[i] - s[i - 1]);
  for (std::size_t k = 1; k < click_times.size(); ++k)
    intervals.push_back(click_times[k] - click_times[k - 1]);
  return MiddleValue(spacing) / MiddleValue(intervals);
}

// The landmark step (1 = the next landmark) whose distance best fits `pace`
// over interval `dt`, at most `max_step`; warns when two steps fit about
// equally well.
int BestStep(const std::vector<double>& s, int landmark, int max_step,
             double pace, double dt, int k, const PaceOptions& options) {
  int best = 1;
  double best_err = 1e300, second_err = 1e300;
  for (int j = 1; j <= max_step; ++j) {
    const double err = std::abs((s[landmark + j] - s[landmark]) - pace * dt);
    if (err < best_err) {
      second_err = best_err;
      best_err = err;
      best = j;
    } else {
      second_err = std::min(second_err, err);
    }
  }
  const double step_m = (s[landmark + best] - s[landmark]) / best;
  if (second_err - best_err < 2 * options.ambiguity * step_m) {
    spdlog::warn(
        "pace: interval {} ({:.2f} s) is ambiguous between landmark steps", k,
        dt);
  }
  return best;
}

// Assigns each click a landmark in walking order (result.landmark_of_click),
// recording the landmarks skipped between clicks as missed clicks. Returns
// false with result.error set when the clicks cannot be placed.
bool AssignClicks(const std::vector<double>& click_times,
                  const Landmarks& landmarks, const PaceOptions& options,
                  PaceGroundTruth& result) {
  const auto& s = landmarks.distance_m;
  const int n = static_cast<int>(s.size());
  const int m = static_cast<int>(click_times.size());
  const int available = n - options.first_landmark;
  const double pace = MedianPace(click_times, s);
  int landmark = options.first_landmark;
  result.landmark_of_click.push_back(landmark);
  for (int k = 1; k < m; ++k) {
    const double dt = click_times[k] - click_times[k - 1];
    // Steps that leave room for the remaining clicks.
    const int max_step = n - 1 - landmark - (m - k - 1);
    if (max_step < 1) {
      std::ostringstream why;
      why << m << " clicks for " << available << " landmarks: click " << k
          << " at t=" << click_times[k] << " s has no landmark left";
      result.error = why.str();
      return false;
    }
    const int best = BestStep(s, landmark, max_step, pace, dt, k, options);
    for (int j = 1; j < best; ++j) {
      const int skipped = landmark + j;
      MissedClick missed;
      missed.landmark = skipped;
      missed.id = landmarks.ids[skipped];
      missed.t = click_times[k - 1] + dt * (s[skipped] - s[landmark]) /
                                          (s[landmark + best] - s[landmark]);
      spdlog::warn(
          "pace: missed click at landmark '{}' (about t={:.2f} s): "
          "interpolating across it",
          missed.id, missed.t);
      result.missed.push_back(missed);
    }
    landmark += best;
    result.landmark_of_click.push_back(landmark);
  }
  if (landmark == n - 1) return true;
  std::ostringstream why;
  why << m << " clicks (+" << result.missed.size() << " missed) for "
      << available << " landmarks: the last click matches landmark '"
      << landmarks.ids[landmark] << "', not the last one '"
      << landmarks.ids[n - 1] << "'";
  result.error = why.str();
  result.landmark_of_click.clear();
  return false;
}

}  // namespace

PaceGroundTruth InterpolateConstantPace(const std::vector<double>& click_times,
                                        const Landmarks& landmarks,
                                        const std::vector<double>& frame_times,
                                        const PaceOptions& options) {
  options.Check();
  PaceGroundTruth result;
  const int n = static_cast<int>(landmarks.distance_m.size());
  result.error = ClickCountProblem(static_cast<int>(click_times.size()),
                                   n - options.first_landmark, options);
  if (!result.error.empty()) return result;
  if (!AssignClicks(click_times, landmarks, options, result)) return result;

  const auto& s = landmarks.distance_m;
  std::size_t k = 0;
  for (double t : frame_times) {
    if (t < click_times.front() || t > click_times.back()) continue;
    while (k + 2 < click_times.size() && t > click_times[k + 1]) ++k;
    const double t0 = click_times[k], t1 = click_times[k + 1];
    const double s0 = s[result.landmark_of_click[k]],
                 s1 = s[result.landmark_of_click[k + 1]];
    const double f = (t - t0) / (t1 - t0);
    StampedPose pose;
    pose.t = t;
    pose.has_rotation = false;
    pose.world_from_cam.translation =
        landmarks.route.PointAt(s0 + f * (s1 - s0));
    result.positions.push_back(pose);
  }
  result.ok = true;
  return result;
}

PaceGroundTruth ClickGroundTruth(const std::vector<double>& click_times,
                                 const std::vector<double>& frame_times,
                                 const std::filesystem::path& landmarks_file,
                                 const std::filesystem::path& path_file,
                                 const PaceOptions& options, double height_m) {
  std::optional<Polyline> path;
  if (!path_file.empty()) path = ReadPathCsv(path_file);
  const Landmarks landmarks = ReadLandmarks(landmarks_file, path);
  PaceGroundTruth gt =
      InterpolateConstantPace(click_times, landmarks, frame_times, options);
  if (!gt.ok) {
    throw Error(landmarks_file.string() +
                ": clicks do not match the landmarks: " + gt.error);
  }
  for (auto& p : gt.positions) p.world_from_cam.translation.z() += height_m;
  return gt;
}

std::string ClickGroundTruthHeader(const std::string& video,
                                   const PaceGroundTruth& gt) {
  std::string header =
      "vl-annotate clicks: position-only ground truth at constant pace "
      "between clicks (" +
      video + ")";
  for (const MissedClick& m : gt.missed) {
    char note[160];
    std::snprintf(
        note, sizeof(note),
        "\nmissed click: landmark %s (about t=%.2f s), interpolated across",
        m.id.c_str(), m.t);
    header += note;
  }
  return header;
}

}  // namespace vl::annotate
