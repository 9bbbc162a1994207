#include "evaluation/bench/collect.h"

#include <algorithm>
#include <map>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "evaluation/results/evaluate.h"
#include "evaluation/results/provenance.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"

namespace vl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Reads a JSON file, or nullopt (logged) if it is missing or malformed.
std::optional<json> TryReadJson(const fs::path& path) {
  if (path.empty() || !fs::exists(path)) return std::nullopt;
  try {
    return json::parse(ReadFile(path));
  } catch (const std::exception& e) {
    spdlog::warn("ignoring {}: {}", path.string(), e.what());
    return std::nullopt;
  }
}

template <typename T>
std::optional<T> NumberIn(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<T>();
}

// The distinct non-empty `values`, in first-seen order, joined by ", ".
std::string JoinDistinct(const std::vector<std::string>& values) {
  std::vector<std::string> seen;
  std::string joined;
  for (const std::string& v : values) {
    if (v.empty() || std::find(seen.begin(), seen.end(), v) != seen.end()) {
      continue;
    }
    seen.push_back(v);
    joined += (joined.empty() ? "" : ", ") + v;
  }
  return joined;
}

void Fail(const std::string& error, RunResult* result) {
  result->status = RunStatus::kFailed;
  result->error = error;
}

class Collector {
 public:
  Collector(const PlanContext& context, const BenchPlan& plan,
            const std::vector<JobOutcome>& outcomes)
      : context_(context), plan_(plan), outcomes_(outcomes) {
    evaluation_ = context.scenario.Evaluation();
  }

  RunResult Collect(const PlannedRun& run);

 private:
  void CollectLocalization(const PlannedRun& run, RunResult* result);
  void CollectLeaveOneOut(const PlannedRun& run, RunResult* result);
  FoldResult CollectFold(const PlannedRun& run, std::size_t i,
                         std::vector<fs::path>* fold_dirs);
  // The evaluation of `dir`'s outputs, files made relative to the bench.
  void Evaluate(const fs::path& ground_truth, const fs::path& dir,
                RunResult* result) const;
  void AddBuild(const PlannedModel& model, RunResult* result) const;
  void AddPeer(const PlannedRun& run, RunResult* result);
  void AddMethods(const PlannedRun& run, RunResult* result) const;
  // One repeat of the peer: its query job's record and evaluation.
  PeerResult PeerRun(const PlannedPeer::Repeat& repeat,
                     const fs::path& ground_truth) const;
  const PeerResult& PeerOf(int index, const fs::path& ground_truth);
  fs::path Relative(const fs::path& p) const {
    return fs::relative(p, context_.bench_dir);
  }
  fs::path RunDir(const PlannedRun& run) const {
    return context_.bench_dir / "runs" / run.id;
  }

  const PlanContext& context_;
  const BenchPlan& plan_;
  const std::vector<JobOutcome>& outcomes_;
  TrajectoryEvaluationOptions evaluation_;
  std::map<int, PeerResult> peers_;
};

RunResult Collector::Collect(const PlannedRun& run) {
  RunResult result;
  result.id = run.id;
  result.dataset = context_.scenario.datasets[run.dataset].name;
  result.query = run.query;
  result.settings = run.settings;
  result.files.manifest = plan_.datasets[run.dataset].input.manifest;
  result.key = run.key;
  result.model_hash = plan_.models[run.model].input.key;
  result.localizer_hash = context_.tools.Hash("vl-localize");
  if (!run.error.empty()) {
    Fail(run.error, &result);
  } else if (!run.fold_jobs.empty()) {
    CollectLeaveOneOut(run, &result);
  } else {
    CollectLocalization(run, &result);
  }
  if (result.ok()) AddMethods(run, &result);
  if (!result.ok()) spdlog::warn("run {} failed: {}", run.id, result.error);
  return result;
}

void Collector::Evaluate(const fs::path& ground_truth, const fs::path& dir,
                         RunResult* result) const {
  const RunEvaluation e = EvaluateRun(ground_truth, dir, evaluation_);
  result->errors = e.errors;
  result->raw = e.raw;
  result->timing = e.timing;
  result->live = e.live;
  result->files.ground_truth = e.files.ground_truth;
  for (const auto& [from, to] :
       {std::pair{&e.files.trajectory, &result->files.trajectory},
        {&e.files.errors_csv, &result->files.errors_csv},
        {&e.files.raw_errors_csv, &result->files.raw_errors_csv},
        {&e.files.diagnostics, &result->files.diagnostics},
        {&e.files.timing_file, &result->files.timing_file}}) {
    if (!from->empty()) *to = Relative(dir / *from);
  }
}

void Collector::CollectLocalization(const PlannedRun& run, RunResult* result) {
  const JobOutcome& o = outcomes_[run.localize_job];
  const fs::path dir = RunDir(run);
  if (o.state != JobState::kSkipped) {
    result->wall_s = o.wall_s;
    result->node = o.node;
    result->cpu_model = o.cpu_model;
    result->files.log = Relative(dir / "localize.log");
  }
  if (!o.ok()) return Fail(o.error, result);
  const Sequence& query =
      plan_.datasets[run.dataset].contents->Query(run.query);
  try {
    Evaluate(query.ground_truth, dir, result);
  } catch (const Error& e) {
    return Fail(e.what(), result);
  }
  AddBuild(plan_.models[run.model], result);
  result->status = RunStatus::kOk;
  if (run.peer >= 0) AddPeer(run, result);
}

void Collector::AddBuild(const PlannedModel& model, RunResult* result) const {
  if (const auto report = TryReadJson(model.report)) {
    result->build = SummarizeBuild(*report);
    result->model_bytes = NumberIn<std::int64_t>(*report, "model_bytes");
    result->files.build_report = Relative(model.report);
  }
  if (!result->model_bytes) {
    result->model_bytes =
        static_cast<std::int64_t>(fs::file_size(model.input.file));
  }
}

FoldResult Collector::CollectFold(const PlannedRun& run, std::size_t i,
                                  std::vector<fs::path>* fold_dirs) {
  const PreparedDataset& p = plan_.datasets[run.dataset];
  const PlannedModel& fm = plan_.models[run.model].folds[i];
  const fs::path fold_dir =
      RunDir(run) / "folds" / p.folds[i].manifest.parent_path().filename();
  FoldResult f;
  f.image = p.folds[i].image;
  f.t = p.folds[i].t;
  f.dir = Relative(fold_dir);
  f.model_hash = fm.input.key;
  const int j = run.fold_jobs[i];
  const std::string model_error =
      j < 0 ? fm.error
            : (outcomes_[j].state == JobState::kSkipped ? outcomes_[j].error
                                                        : "");
  if (!model_error.empty()) {
    f.status = FoldStatus::kFailed;
    f.error = model_error;
    spdlog::warn("leave-one-out {} without {}: {}", run.id, f.image,
                 model_error);
    return f;
  }
  const JobOutcome& o = outcomes_[j];
  f.wall_s = o.wall_s;
  f.log = Relative(fold_dir / "localize.log");
  // vl-localize fails when no frame localized: for one image, that is a
  // miss, not a broken run.
  f.status = o.ok() ? FoldStatus::kOk : FoldStatus::kNoPose;
  if (!o.ok()) f.error = "vl-localize: " + o.exit;
  fold_dirs->push_back(fold_dir);
  if (const auto build = TryReadJson(fm.report)) {
    f.registered_frames = NumberIn<int>(*build, "registered_frames");
    f.model_bytes = NumberIn<std::int64_t>(*build, "model_bytes");
    if (const auto a = build->find("alignment"); a != build->end()) {
      f.alignment_rms_m = NumberIn<double>(*a, "rms_m");
    }
  }
  return f;
}

void Collector::CollectLeaveOneOut(const PlannedRun& run, RunResult* result) {
  const fs::path dir = RunDir(run);
  EnsureWritableDirectory(dir);
  for (const char* merged : {"trajectory.txt", "frames.csv", "timing.json",
                             "errors.csv", "errors_raw.csv"}) {
    fs::remove(dir / merged);
  }
  std::vector<fs::path> fold_dirs;
  double wall_s = 0.0;
  std::vector<double> bytes;
  for (std::size_t i = 0; i < run.fold_jobs.size(); ++i) {
    result->folds.push_back(CollectFold(run, i, &fold_dirs));
    const FoldResult& f = result->folds.back();
    wall_s += f.wall_s.value_or(0.0);
    if (f.model_bytes) bytes.push_back(static_cast<double>(*f.model_bytes));
  }
  result->wall_s = wall_s;
  std::vector<std::string> nodes, cpu_models;
  for (int j : run.fold_jobs) {
    if (j < 0) continue;
    nodes.push_back(outcomes_[j].node);
    cpu_models.push_back(outcomes_[j].cpu_model);
  }
  result->node = JoinDistinct(nodes);
  result->cpu_model = JoinDistinct(cpu_models);
  try {
    MergeFoldOutputs(fold_dirs, dir);
    Evaluate(plan_.datasets[run.dataset].contents->survey.ground_truth, dir,
             result);
  } catch (const Error& e) {
    return Fail(e.what(), result);
  }
  // The model a user would keep is the full one; the folds' sizes are
  // alike, so report their median.
  if (!bytes.empty()) {
    result->model_bytes = static_cast<std::int64_t>(Percentile(bytes, 0.5));
  }
  result->status = RunStatus::kOk;
}

// Each file method's trajectory of the run's query, scored against the
// ground truth the run was scored against.
void Collector::AddMethods(const PlannedRun& run, RunResult* result) const {
  for (const ScenarioMethod& method : context_.scenario.methods) {
    if (!method.IsFile()) continue;
    MethodResult m;
    m.name = method.name;
    const TrajectoryFile file = method.For(result->dataset, result->query);
    const fs::path errors_csv = RunDir(run) / (method.name + "-errors.csv");
    try {
      if (!fs::exists(file.path)) {
        throw FileError(file.path.string(), "no such file");
      }
      const fs::path gt = context_.bench_dir / result->files.ground_truth;
      m.errors = EvaluateTrajectoryFile(gt, file, evaluation_, errors_csv);
      m.status = RunStatus::kOk;
      m.files.trajectory = file.path;
      m.files.ground_truth = result->files.ground_truth;
      m.files.errors_csv = Relative(errors_csv);
    } catch (const Error& e) {
      m.error = e.what();
      spdlog::warn("method {} on run {}: {}", method.name, run.id, m.error);
    }
    if (m.errors && result->errors && m.errors->position_m.median > 0) {
      m.median_ratio =
          result->errors->position_m.median / m.errors->position_m.median;
    }
    if (m.errors && result->errors && m.errors->coverage > 0) {
      m.coverage_ratio = result->errors->coverage / m.errors->coverage;
    }
    result->methods.push_back(m);
  }
}

PeerResult Collector::PeerRun(const PlannedPeer::Repeat& repeat,
                              const fs::path& ground_truth) const {
  const fs::path& dir = repeat.dir;
  PeerResult peer;
  const JobOutcome& o = outcomes_[repeat.job];
  try {
    if (const auto record = TryReadJson(dir / "peer.json")) {
      peer = PeerResultFromJson(*record);
    }
    peer.node = o.node;
    peer.cpu_model = o.cpu_model;
    if (o.ok()) {
      const RunEvaluation e = EvaluateRun(ground_truth, dir, evaluation_);
      peer.errors = e.errors;
      peer.files.trajectory = Relative(dir / e.files.trajectory);
      peer.files.errors_csv = Relative(dir / e.files.errors_csv);
      peer.files.ground_truth = e.files.ground_truth;
      peer.status = RunStatus::kOk;
    }
  } catch (const std::exception& e) {
    peer.status = RunStatus::kFailed;
    peer.error = e.what();
  }
  if (!o.ok()) peer.status = RunStatus::kFailed;
  if (!o.ok() && peer.error.empty()) peer.error = o.error;
  if (peer.status != RunStatus::kOk) {
    spdlog::warn("COLMAP peer failed: {}", peer.error);
  }
  peer.seed = static_cast<int>(repeat.seed);
  return peer;
}

const PeerResult& Collector::PeerOf(int index, const fs::path& ground_truth) {
  if (const auto it = peers_.find(index); it != peers_.end()) return it->second;
  const PlannedPeer& planned = plan_.peers[index];
  if (planned.repeats.empty()) {
    PeerResult& peer = peers_[index];
    peer.error = planned.error;
    spdlog::warn("COLMAP peer failed: {}", peer.error);
    return peer;
  }
  std::vector<PeerResult> runs;
  for (const PlannedPeer::Repeat& repeat : planned.repeats) {
    runs.push_back(PeerRun(repeat, ground_truth));
  }
  return peers_[index] = MedianPeerRun(runs);
}

void Collector::AddPeer(const PlannedRun& run, RunResult* result) {
  const Sequence& query =
      plan_.datasets[run.dataset].contents->Query(run.query);
  const PeerResult& peer = PeerOf(run.peer, query.ground_truth);
  result->peer = peer;
  if (result->timing && result->timing->frames > 0 && result->wall_s) {
    result->time_per_frame_ms =
        1000.0 * *result->wall_s / result->timing->frames;
  }
  if (peer.status != RunStatus::kOk) return;
  PeerRatio ratio;
  const double peer_median = peer.errors ? peer.errors->position_m.median : 0;
  if (peer_median > 0 && result->errors) {
    ratio.median = result->errors->position_m.median / peer_median;
  }
  if (peer.time_per_frame_ms > 0 && result->time_per_frame_ms) {
    ratio.time_per_frame = *result->time_per_frame_ms / peer.time_per_frame_ms;
  }
  const double peer_coverage = peer.errors ? peer.errors->coverage : 0;
  if (peer_coverage > 0 && result->errors) {
    ratio.coverage = result->errors->coverage / peer_coverage;
  }
  result->peer_ratio = ratio;
}

}  // namespace

ScenarioResult CollectResults(const PlanContext& context, const BenchPlan& plan,
                              const std::vector<JobOutcome>& outcomes) {
  ScenarioResult results;
  results.scenario = context.scenario.name;
  results.scenario_file = context.scenario.file;
  results.provenance = CurrentProvenance(context.scenario.file.parent_path());
  Collector collector(context, plan, outcomes);
  for (const PlannedRun& run : plan.runs) {
    results.runs.push_back(collector.Collect(run));
  }
  return results;
}

}  // namespace vl
