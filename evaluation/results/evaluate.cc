#include "evaluation/results/evaluate.h"

#include <cctype>
#include <cmath>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geometry/tum.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

void WriteErrorsCsv(const fs::path& path, const TrajectoryEvaluation& e) {
  CsvWriter csv({"t", "gt_x", "gt_y", "gt_z", "est_x", "est_y", "est_z",
                 "position_m", "rotation_deg"});
  const auto g = [](double v) { return FormatGeneral(v, 9); };
  for (const PosePair& p : e.pairs) {
    const Eigen::Vector3d& gt = p.gt.translation;
    const Eigen::Vector3d& est = p.estimate.translation;
    csv.AddRow({g(p.gt_t), g(gt.x()), g(gt.y()), g(gt.z()), g(est.x()),
                g(est.y()), g(est.z()), g(p.position_m),
                std::isnan(p.rotation_deg) ? "" : g(p.rotation_deg)});
  }
  csv.Write(path);
}

// The raw (unfiltered) poses of vl-localize's diagnostics, when it has the
// columns t, raw_tx..raw_qw; rows without a raw pose are skipped.
std::optional<Trajectory> RawTrajectory(const CsvTable& diagnostics) {
  const char* kColumns[] = {"t",      "raw_tx", "raw_ty", "raw_tz",
                            "raw_qx", "raw_qy", "raw_qz", "raw_qw"};
  for (const char* c : kColumns) {
    if (!diagnostics.Has(c)) return std::nullopt;
  }
  Trajectory raw;
  for (int i = 0; i < diagnostics.size(); ++i) {
    double v[8];
    bool ok = true;
    for (int k = 0; k < 8; ++k) {
      v[k] = diagnostics.Values(kColumns[k])[i];
      ok = ok && std::isfinite(v[k]);
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!ok || q.norm() < 0.5) continue;
    StampedPose p;
    p.t = v[0];
    p.world_from_cam = Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]));
    raw.push_back(p);
  }
  return raw;
}

// The poses a real-time run published (frames.csv published_t, t,
// pub_tx..pub_tz), when it has the columns; rows without one are skipped.
std::optional<std::vector<PublishedPose>> PublishedPoses(
    const CsvTable& diagnostics) {
  const char* kColumns[] = {"published_t", "t", "pub_tx", "pub_ty", "pub_tz"};
  for (const char* c : kColumns) {
    if (!diagnostics.Has(c)) return std::nullopt;
  }
  std::vector<PublishedPose> poses;
  for (int i = 0; i < diagnostics.size(); ++i) {
    double v[5];
    bool ok = true;
    for (int k = 0; k < 5; ++k) {
      v[k] = diagnostics.Values(kColumns[k])[i];
      ok = ok && std::isfinite(v[k]);
    }
    if (ok) poses.push_back({v[0], v[1], Eigen::Vector3d(v[2], v[3], v[4])});
  }
  return poses;
}

LiveSummary SummarizeLive(const LiveMetrics& m) {
  return {m.position_m, m.age_ms, m.availability};
}

// Scores `estimate` and writes its per-frame errors to `errors_csv`.
ErrorSummary Score(const Trajectory& gt, const Trajectory& estimate,
                   const TrajectoryEvaluationOptions& options,
                   const fs::path& errors_csv) {
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, estimate, options);
  WriteErrorsCsv(errors_csv, e);
  return SummarizeEvaluation(e, options.recall);
}

}  // namespace

RunEvaluation EvaluateRun(const fs::path& ground_truth, const fs::path& run_dir,
                          const TrajectoryEvaluationOptions& options,
                          const LiveOptions& live) {
  options.Check();
  live.Check();
  RunEvaluation e;
  const Trajectory gt = ReadTum(ground_truth);
  const fs::path trajectory = run_dir / "trajectory.txt";
  const Trajectory estimate =
      fs::exists(trajectory) ? ReadTum(trajectory) : Trajectory();
  e.errors = Score(gt, estimate, options, run_dir / "errors.csv");
  e.files.trajectory = "trajectory.txt";
  e.files.ground_truth = fs::absolute(ground_truth);
  e.files.errors_csv = "errors.csv";
  const fs::path timing = run_dir / "timing.json";
  if (fs::exists(timing)) {
    e.timing = ReadTiming(timing);
    e.files.timing_file = "timing.json";
  }
  const fs::path diagnostics = run_dir / "frames.csv";
  if (!fs::exists(diagnostics)) return e;
  e.files.diagnostics = "frames.csv";
  const CsvTable frames = ReadCsv(diagnostics, {.allow_short_rows = true});
  if (const auto raw = RawTrajectory(frames)) {
    e.raw = Score(gt, *raw, options, run_dir / "errors_raw.csv");
    e.files.raw_errors_csv = "errors_raw.csv";
  }
  if (e.timing && e.timing->realtime) {
    if (auto published = PublishedPoses(frames)) {
      e.live =
          SummarizeLive(ComputeLiveMetrics(gt, std::move(*published), live));
    }
  }
  return e;
}

ErrorSummary EvaluateTrajectoryFile(const fs::path& ground_truth,
                                    const TrajectoryFile& estimate,
                                    const TrajectoryEvaluationOptions& options,
                                    const fs::path& errors_csv) {
  const LoadedTrajectory loaded = ReadTrajectoryFile(estimate);
  TrajectoryEvaluationOptions keyed = options;
  keyed.key = PairingKey(PoseKey::kTime, loaded.key, estimate.path);
  return Score(ReadTum(ground_truth), loaded.poses, keyed, errors_csv);
}

ScenarioResult ScoringResults(const ScoringResult& scored,
                              const ErrorMetricsOptions& recall,
                              const fs::path& dir) {
  EnsureWritableDirectory(dir);
  ScenarioResult results;
  results.scenario = "vl-eval";
  for (const ScoredEstimate& s : scored.estimates) {
    RunResult run;
    run.id = s.name;
    for (char& c : run.id) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' &&
          c != '_' && c != '.') {
        c = '_';
      }
    }
    run.dataset = scored.ground_truth.stem().string();
    run.query = run.id;
    run.files.trajectory = fs::absolute(s.file);
    run.files.ground_truth = fs::absolute(scored.ground_truth);
    if (s.evaluation.ok()) {
      run.status = RunStatus::kOk;
      run.errors = SummarizeEvaluation(s.evaluation, recall);
      WriteErrorsCsv(dir / (run.id + "-errors.csv"), s.evaluation);
      run.files.errors_csv = run.id + "-errors.csv";
    } else {
      run.error = s.evaluation.message;
    }
    results.runs.push_back(run);
  }
  return results;
}

}  // namespace vl
