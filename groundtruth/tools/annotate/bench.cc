#include "groundtruth/tools/annotate/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "groundtruth/annotate/align.h"
#include "groundtruth/annotate/audio.h"
#include "groundtruth/annotate/clicks.h"
#include "groundtruth/annotate/marks.h"
#include "groundtruth/annotate/pace.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/stats.h"
#include "localizer/base/thread_pool.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/tum.h"

namespace vl::annotate {
namespace fs = std::filesystem;
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

// vl-synth's click truth: `index,t` per press; a double press repeats the
// landmark index. The first press per landmark is the one to find.
std::map<int, double> ReadClickTruth(const fs::path& path) {
  const CsvTable table = ReadCsv(path);
  table.RequireColumns({"index", "t"});
  std::map<int, double> first;
  for (const auto& row : table.rows()) {
    const int index =
        static_cast<int>(table.Number(row, table.Column("index")));
    const double t = table.Number(row, table.Column("t"));
    if (!first.count(index) || t < first[index]) first[index] = t;
  }
  return first;
}

// Errors of position-only `estimate` against the truth pose at the same
// time: horizontal, and along the route (the part the constant-pace model is
// responsible for; the rest is the walker's offset from the path).
void PrintPositionErrors(const char* what, const Trajectory& estimate,
                         const Trajectory& truth, const Polyline& route) {
  std::vector<double> horizontal, along;
  std::size_t j = 0;
  for (const auto& p : estimate) {
    while (j + 1 < truth.size() &&
           std::abs(truth[j + 1].t - p.t) <= std::abs(truth[j].t - p.t)) {
      ++j;
    }
    if (truth.empty() || std::abs(truth[j].t - p.t) > 1e-3) continue;
    const Eigen::Vector3d& e = p.world_from_cam.translation;
    Eigen::Vector3d g = truth[j].world_from_cam.translation;
    horizontal.push_back((e - g).head<2>().norm());
    g.z() = e.z();
    along.push_back(std::abs(route.Project(e) - route.Project(g)));
  }
  const SummaryStats h = Summarize(horizontal), a = Summarize(along);
  // The constant-pace model answers for the along-route error (target
  // < 0.5 m median); the horizontal error adds the walker's offset from the
  // path, which clicks cannot observe.
  std::printf(
      "  %s: %d frames, along the route median %.3f m, p90 %.3f m, "
      "max %.3f m%s; horizontal (incl. offset from the path) median %.3f m, "
      "p90 %.3f m\n",
      what, a.count, a.median, a.p90, a.max,
      a.count > 0 && a.median < 0.5 ? "" : " (target < 0.5 m median missed)",
      h.median, h.p90);
}

// Matches each landmark's first press to the nearest detected click and
// prints the timing errors, misses and inventions.
void PrintClickTiming(const std::map<int, double>& truth,
                      const ClickDetection& detection) {
  std::vector<double> errors_ms;
  std::set<std::size_t> used;
  int missed = 0;
  for (const auto& [index, t] : truth) {
    std::size_t best = 0;
    double best_d = 1e9;
    for (std::size_t i = 0; i < detection.clicks.size(); ++i) {
      const double d = std::abs(detection.clicks[i].t - t);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    if (best_d <= 0.15) {
      errors_ms.push_back(best_d * 1e3);
      used.insert(best);
    } else {
      ++missed;
    }
  }
  const int invented = static_cast<int>(detection.clicks.size() - used.size());
  const SummaryStats e = Summarize(errors_ms);
  std::printf(
      "  clicks: %zu landmarks passed, %zu detected (%d double presses "
      "merged), "
      "%d missed, %d invented; timing error median %.2f ms, max %.2f ms\n",
      truth.size(), detection.clicks.size(), detection.merged_presses, missed,
      invented, e.median, e.max);
}

// Ground truth interpolated at constant pace between the landmarks passed,
// from the detected clicks and from the true click times, against the exact
// trajectory.
void PrintPaceGroundTruth(const DatasetManifest& manifest,
                          const Sequence& query,
                          const std::optional<Polyline>& path,
                          const std::map<int, double>& truth,
                          const ClickDetection& detection) {
  // The walked stretch passes landmarks first..last of the file.
  const Landmarks all = ReadLandmarks(manifest.landmarks, path);
  const int first = truth.begin()->first, last = truth.rbegin()->first;
  Landmarks passed;
  passed.route = all.route;
  for (int i = first; i <= last && i < static_cast<int>(all.ids.size()); ++i) {
    passed.ids.push_back(all.ids[i]);
    passed.distance_m.push_back(all.distance_m[i]);
  }
  const Trajectory exact = ReadTum(query.ground_truth);
  std::vector<double> frame_times;
  for (const auto& p : exact) frame_times.push_back(p.t);
  std::vector<double> detected, oracle;
  for (const Click& c : detection.clicks) detected.push_back(c.t);
  for (const auto& [index, t] : truth) oracle.push_back(t);
  const PaceGroundTruth gt =
      InterpolateConstantPace(detected, passed, frame_times, {});
  if (!gt.ok) {
    std::printf("  ground truth from detected clicks: FAILED: %s\n",
                gt.error.c_str());
  } else {
    PrintPositionErrors("ground truth from detected clicks", gt.positions,
                        exact, passed.route);
  }
  const PaceGroundTruth ideal =
      InterpolateConstantPace(oracle, passed, frame_times, {});
  if (ideal.ok) {
    PrintPositionErrors("ground truth from true click times", ideal.positions,
                        exact, passed.route);
  }
}

void BenchClicks(const DatasetManifest& manifest) {
  std::optional<Polyline> path;
  if (manifest.marks && !manifest.marks->path.empty())
    path = ReadPathCsv(manifest.marks->path);
  for (const Sequence& query : manifest.queries) {
    if (query.kind != "continuous") continue;
    const fs::path truth_file = query.video.parent_path() /
                                (query.video.stem().string() + "_clicks.csv");
    if (!fs::exists(truth_file)) {
      std::printf("query %s: no click truth (%s), skipped\n",
                  query.name.c_str(), truth_file.c_str());
      continue;
    }
    const std::map<int, double> truth = ReadClickTruth(truth_file);
    const auto start = std::chrono::steady_clock::now();
    const AudioTrack audio = DecodeAudio(query.video);
    const ClickDetection detection = DetectClicks(audio, {});
    const double elapsed = Seconds(start);
    std::printf("query %s: %.1f s of audio decoded and searched in %.2f s\n",
                query.name.c_str(),
                audio.samples.size() / static_cast<double>(audio.sample_rate),
                elapsed);
    PrintClickTiming(truth, detection);
    if (manifest.landmarks.empty() || query.ground_truth.empty() ||
        truth.size() < 2) {
      std::printf(
          "  ground truth: not enough landmarks passed to interpolate\n");
      continue;
    }
    PrintPaceGroundTruth(manifest, query, path, truth, detection);
  }
}

void BenchMarks(const DatasetManifest& manifest, ThreadPool* pool) {
  if (!manifest.marks) {
    std::printf("marks: none in the dataset\n");
    return;
  }
  const fs::path truth_file = manifest.file.parent_path() / "marks_truth.csv";
  MarksOptions options;
  options.spacing_m = manifest.marks->spacing_m;
  const Polyline path = ReadPathCsv(manifest.marks->path);
  bool by_exif = false;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Photo> photos =
      LoadPhotos(manifest.marks->photos, options, &by_exif, pool);
  const MarksResult result = AssignMarks(photos, path, options);
  const double elapsed = Seconds(start);
  std::printf(
      "marks: %zu photos (%s) assigned in %.2f s; %d duplicates, %zu skipped "
      "marks found\n",
      photos.size(), by_exif ? "EXIF order" : "file-name order", elapsed,
      result.duplicates, result.skipped_marks.size());
  if (!fs::exists(truth_file)) {
    std::printf("  no marks_truth.csv: accuracy not scored\n");
    return;
  }
  const CsvTable truth = ReadCsv(truth_file);
  truth.RequireColumns({"photo", "mark", "note"});
  std::map<std::string, int> true_mark;
  int true_duplicates = 0, true_skips = 0;
  for (const auto& row : truth.rows()) {
    const std::string& photo = truth.Text(row, truth.Column("photo"));
    const std::string& note = truth.Text(row, truth.Column("note"));
    if (note == "skipped") ++true_skips;
    if (note == "duplicate") ++true_duplicates;
    if (!photo.empty())
      true_mark[photo] =
          static_cast<int>(truth.Number(row, truth.Column("mark")));
  }
  int correct = 0;
  std::vector<double> position_error;
  for (const auto& row : result.rows) {
    const auto it = true_mark.find(row.photo);
    if (it != true_mark.end() && it->second == row.mark) ++correct;
    if (it != true_mark.end()) {
      position_error.push_back(std::abs(it->second - row.mark) *
                               options.spacing_m);
    }
  }
  std::printf(
      "  accuracy %d/%zu photos on the right mark (%.1f%%); truth has %d "
      "duplicates, %d "
      "skipped; max position error %.2f m\n",
      correct, result.rows.size(),
      100.0 * correct / std::max<std::size_t>(1, result.rows.size()),
      true_duplicates, true_skips, Summarize(position_error).max);
}

void BenchAlign(const DatasetManifest& manifest) {
  if (manifest.control_points.empty()) {
    std::printf("align: no control points in the dataset\n");
    return;
  }
  const std::vector<ControlPoint> points =
      ReadControlPoints(manifest.control_points);
  const Alignment a = AlignToGeo(points, manifest.geo_origin, {});
  if (!a.ok) {
    std::printf("align: FAILED: %s\n", a.error.c_str());
    return;
  }
  // vl-synth's world is ENU about geo_origin: the true transform is identity.
  const double angle_deg =
      Eigen::AngleAxisd(a.enu_from_model.rotation).angle() * 180.0 /
      3.14159265358979;
  std::printf(
      "align: %zu control points, rms %.4f m, max residual %.4f m; vs the true "
      "(identity) "
      "transform: scale %.6f, rotation %.4f deg, translation %.4f m\n",
      points.size(), a.rms_m,
      *std::max_element(a.residuals_m.begin(), a.residuals_m.end()),
      a.enu_from_model.scale, angle_deg, a.enu_from_model.translation.norm());
}

}  // namespace

int RunBench(const BenchArgs& args) {
  const DatasetManifest manifest = ReadDatasetManifest(args.dataset);
  ThreadPool pool(ResolveThreadCount(args.threads));
  std::printf("vl-annotate bench on %s (%s)\n", manifest.name.c_str(),
              manifest.file.c_str());
  BenchClicks(manifest);
  BenchMarks(manifest, &pool);
  BenchAlign(manifest);
  return 0;
}

}  // namespace vl::annotate
