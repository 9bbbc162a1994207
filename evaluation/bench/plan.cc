#include "evaluation/bench/plan.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "localizer/base/cpu_affinity.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

// Every combination of `values` with `settings`, the new axis innermost.
template <typename T>
void Multiply(std::vector<RunSettings>* settings, const std::vector<T>& values,
              T RunSettings::*field) {
  std::vector<RunSettings> product;
  for (const RunSettings& s : *settings) {
    for (const T& v : values) {
      product.push_back(s);
      product.back().*field = v;
    }
  }
  *settings = std::move(product);
}

int AllCpus() { return AllowedCpuCount(); }

// Writes the folds of a leave-one-out dataset, keyed by the survey's files
// so that a re-import gets fresh folds.
void PrepareFolds(const PlanContext& context, const ScenarioDataset& d,
                  PreparedDataset* p) {
  const Sequence& survey = p->contents->survey;
  std::string key_text =
      p->input.manifest.string() + "\n" + ReadFile(p->input.manifest);
  for (const fs::path& f : {survey.times, survey.ground_truth}) {
    if (!f.empty()) key_text += "\n" + ReadFile(f);
  }
  const std::string key = ContentHash(key_text);
  const fs::path dir = context.bench_dir / "cache" / "datasets" /
                       (SafeName(d.name) + "-loo-" + key);
  p->folds = WriteLeaveOneOutFolds(*p->contents, dir);
  for (const LeaveOneOutFold& f : p->folds) {
    PreparedDataset fold;
    fold.input.manifest = f.manifest;
    fold.input.hash = ContentHash(key + " " + std::to_string(f.index));
    fold.contents = ReadDatasetManifest(f.manifest);
    p->fold_datasets.push_back(fold);
  }
}

PreparedDataset PrepareDataset(const PlanContext& context, int index,
                               const DatasetJobs& jobs,
                               const std::vector<JobOutcome>& outcomes) {
  const ScenarioDataset& d = context.scenario.datasets[index];
  PreparedDataset p;
  if (d.synthetic) {
    const int j = jobs.job_of[index];
    if (j < 0 || !outcomes[j].ok()) {
      p.error = j < 0 ? jobs.errors[index] : outcomes[j].error;
      return p;
    }
    p.input = {jobs.jobs[j].output / "dataset.yaml", jobs.jobs[j].key};
    p.input.self_calibration = d.synthetic->import == "self-calibration";
  } else {
    p.input.manifest = d.manifest;
  }
  try {
    p.contents = ReadDatasetManifest(p.input.manifest);
    if (!d.synthetic) p.input.hash = ContentHash(ReadFile(p.input.manifest));
    if (d.leave_one_out) PrepareFolds(context, d, &p);
  } catch (const Error& e) {
    p = PreparedDataset();
    p.error = e.what();
  }
  return p;
}

// Builds the plan's models, runs and peers in run order, so that each job
// comes after those it depends on.
class SweepPlanner {
 public:
  SweepPlanner(const PlanContext& context, BenchPlan* plan)
      : context_(context), plan_(*plan) {}

  void AddRuns(int dataset);

 private:
  int ModelFor(int dataset, const Compression& c);
  PlannedModel PlanModel(const std::string& name, const PreparedDataset& p,
                         const Compression& c);
  void PlanLocalization(PlannedRun* run);
  void PlanLeaveOneOut(PlannedRun* run);
  int PeerFor(int dataset, const std::string& query);
  std::optional<ToolRef> Localizer(std::string* error) const {
    return context_.tools.Find("vl-localize", error);
  }
  int AddJob(Job job) {
    job.rerun = context_.rerun && job.kind == JobKind::kLocalize;
    plan_.jobs.push_back(std::move(job));
    return static_cast<int>(plan_.jobs.size()) - 1;
  }

  const PlanContext& context_;
  BenchPlan& plan_;
  std::map<std::pair<int, std::string>, int> models_;  // (dataset, mfN-D).
  std::map<std::pair<int, int>, int> peer_maps_;  // (dataset, repeat) -> job.
  std::map<std::pair<int, std::string>, int> peers_;  // (dataset, query).
};

void SweepPlanner::AddRuns(int di) {
  const ScenarioDataset& d = context_.scenario.datasets[di];
  const PreparedDataset& p = plan_.datasets[di];
  std::vector<std::string> queries = d.queries;
  if (d.leave_one_out) queries = {kLeaveOneOutQuery};
  if (queries.empty() && p.contents) {
    for (const Sequence& q : p.contents->queries) queries.push_back(q.name);
  }
  if (queries.empty()) queries.push_back("(all)");
  for (const std::string& q : queries) {
    for (const RunSettings& s :
         ExpandSweep(context_.scenario.SweepOf(di), context_.scenario.build,
                     d.leave_one_out, context_.scenario.repeat)) {
      PlannedRun run;
      run.dataset = di;
      run.query = q;
      run.settings = s;
      run.id = RunId(d.name, q, s);
      run.model = ModelFor(di, s.compression);
      const PlannedModel& m = plan_.models[run.model];
      if (!m.folds.empty()) {
        PlanLeaveOneOut(&run);
      } else if (!m.error.empty()) {
        run.error = m.error;
      } else {
        PlanLocalization(&run);
      }
      plan_.runs.push_back(run);
    }
  }
}

int SweepPlanner::ModelFor(int di, const Compression& c) {
  const auto key = std::make_pair(di, CompressionName(c));
  if (const auto it = models_.find(key); it != models_.end()) return it->second;
  const ScenarioDataset& d = context_.scenario.datasets[di];
  const PreparedDataset& p = plan_.datasets[di];
  PlannedModel m;
  if (!d.leave_one_out || p.input.manifest.empty()) {
    m = PlanModel(d.name, p, c);
  } else {
    std::string keys;
    for (std::size_t i = 0; i < p.folds.size(); ++i) {
      char fold[32];
      std::snprintf(fold, sizeof(fold), "-fold-%03d", p.folds[i].index);
      m.folds.push_back(PlanModel(d.name + fold, p.fold_datasets[i], c));
      keys += m.folds.back().input.key + "\n";
    }
    m.input.key = ContentHash(keys);
  }
  plan_.models.push_back(m);
  return models_[key] = static_cast<int>(plan_.models.size()) - 1;
}

PlannedModel SweepPlanner::PlanModel(const std::string& name,
                                     const PreparedDataset& p,
                                     const Compression& c) {
  PlannedModel m;
  if (p.input.manifest.empty()) {
    m.error = p.error;
    return m;
  }
  const std::optional<ToolRef> build =
      context_.tools.Find("vl-build", &m.error);
  if (!build) return m;
  Job job = BuildJob(name, p.input, context_.scenario.build, c, AllCpus(),
                     *build, context_.bench_dir);
  m.input = {job.output / "model.vlm", job.key};
  m.report = job.output / "build.json";
  m.job = AddJob(std::move(job));
  return m;
}

void SweepPlanner::PlanLocalization(PlannedRun* run) {
  const PreparedDataset& p = plan_.datasets[run->dataset];
  const PlannedModel& m = plan_.models[run->model];
  const std::optional<ToolRef> localize = Localizer(&run->error);
  if (!localize) return;
  const Sequence* query = nullptr;
  for (const Sequence& q : p.contents->queries) {
    if (q.name == run->query) query = &q;
  }
  if (!query) {
    run->error = "dataset has no query " + run->query;
    return;
  }
  if (query->ground_truth.empty()) {
    run->error = "query " + run->query + " has no ground truth";
    return;
  }
  Job job = LocalizeJob(run->id, p.input, run->query, m.input, run->settings,
                        *localize, context_.bench_dir / "runs" / run->id,
                        context_.bench_dir);
  job.depends_on = {m.job};
  run->key = job.key;
  run->localize_job = AddJob(std::move(job));
  if (context_.scenario.peer == "colmap") {
    run->peer = PeerFor(run->dataset, run->query);
  }
}

void SweepPlanner::PlanLeaveOneOut(PlannedRun* run) {
  const PreparedDataset& p = plan_.datasets[run->dataset];
  const PlannedModel& m = plan_.models[run->model];
  const std::optional<ToolRef> localize = Localizer(&run->error);
  if (!localize) return;
  if (p.contents->survey.ground_truth.empty()) {
    run->error = "leave-one-out needs the survey's ground truth";
    return;
  }
  std::string keys;
  for (std::size_t i = 0; i < p.folds.size(); ++i) {
    const PlannedModel& fm = m.folds[i];
    if (!fm.error.empty()) {
      run->fold_jobs.push_back(-1);
      continue;
    }
    const fs::path dir = context_.bench_dir / "runs" / run->id / "folds" /
                         p.folds[i].manifest.parent_path().filename();
    Job job = LocalizeJob(run->id + " " + p.folds[i].image,
                          p.fold_datasets[i].input, kLeftOutQuery, fm.input,
                          run->settings, *localize, dir, context_.bench_dir);
    job.depends_on = {fm.job};
    keys += job.key + "\n";
    run->fold_jobs.push_back(AddJob(std::move(job)));
  }
  run->key = ContentHash(keys);
}

int SweepPlanner::PeerFor(int di, const std::string& query_name) {
  const auto key = std::make_pair(di, query_name);
  if (const auto it = peers_.find(key); it != peers_.end()) return it->second;
  const PreparedDataset& p = plan_.datasets[di];
  const Sequence& query = p.contents->Query(query_name);
  PlannedPeer peer;
  PeerOptions options;
  options.frame_step = context_.scenario.build.frame_step;
  options.refine_intrinsics = context_.scenario.build.refine_intrinsics;
  options.threads = AllCpus();
  try {
    const std::optional<ToolRef> colmap =
        context_.tools.Find(options.colmap, &peer.error);
    for (int r = 0; colmap && r < context_.scenario.peer_repeat; ++r) {
      options.seed = static_cast<unsigned>(r);
      const auto map_key = std::make_pair(di, r);
      if (!peer_maps_.count(map_key)) {
        peer_maps_[map_key] =
            AddJob(PeerMapJob(context_.scenario.datasets[di].name, *p.contents,
                              p.input, options, *colmap, context_.bench_dir));
      }
      const int map_job = peer_maps_[map_key];
      Job job = PeerQueryJob(*p.contents, query, plan_.jobs[map_job], options,
                             *colmap);
      job.depends_on = {map_job};
      const fs::path dir = job.output;
      peer.repeats.push_back({AddJob(std::move(job)), options.seed, dir});
    }
  } catch (const Error& e) {
    peer.repeats.clear();
    peer.error = e.what();
  }
  plan_.peers.push_back(peer);
  return peers_[key] = static_cast<int>(plan_.peers.size()) - 1;
}

}  // namespace

DatasetJobs PlanDatasets(const PlanContext& context) {
  DatasetJobs jobs;
  for (const ScenarioDataset& d : context.scenario.datasets) {
    jobs.job_of.push_back(-1);
    jobs.errors.emplace_back();
    if (!d.synthetic) continue;
    const std::optional<ToolRef> synth =
        context.tools.Find("vl-synth", &jobs.errors.back());
    if (!synth) continue;
    // Datasets imported from one recording share its vl-synth job.
    Job job = SynthJob(d.name, *d.synthetic, *synth, context.bench_dir);
    const auto same =
        std::find_if(jobs.jobs.begin(), jobs.jobs.end(),
                     [&](const Job& other) { return other.key == job.key; });
    jobs.job_of.back() = static_cast<int>(same - jobs.jobs.begin());
    if (same == jobs.jobs.end()) jobs.jobs.push_back(std::move(job));
    if (d.synthetic->import.empty()) continue;
    const std::optional<ToolRef> data =
        context.tools.Find("vl-data", &jobs.errors.back());
    if (!data) {
      jobs.job_of.back() = -1;
      continue;
    }
    const int synth_index = jobs.job_of.back();
    jobs.jobs.push_back(ImportJob(d.name, *d.synthetic, jobs.jobs[synth_index],
                                  synth_index, *data, context.bench_dir));
    jobs.job_of.back() = static_cast<int>(jobs.jobs.size()) - 1;
  }
  return jobs;
}

std::vector<PreparedDataset> PrepareDatasets(
    const PlanContext& context, const DatasetJobs& jobs,
    const std::vector<JobOutcome>& outcomes) {
  std::vector<PreparedDataset> prepared;
  for (std::size_t i = 0; i < context.scenario.datasets.size(); ++i) {
    prepared.push_back(
        PrepareDataset(context, static_cast<int>(i), jobs, outcomes));
  }
  return prepared;
}

std::vector<RunSettings> ExpandSweep(const Sweep& sweep,
                                     const BuildSettings& build,
                                     bool leave_one_out, int repeat) {
  RunSettings base;
  base.build = build;
  base.leave_one_out = leave_one_out;
  std::vector<RunSettings> settings = {base};
  Multiply(&settings, sweep.compression, &RunSettings::compression);
  Multiply(&settings, sweep.cores, &RunSettings::cores);
  Multiply(&settings, sweep.mode, &RunSettings::mode);
  Multiply(&settings, sweep.gate, &RunSettings::gate);
  // Slowdown, publish and repeats apply to real-time runs only: offline runs
  // are made once, at slowdown 1.
  std::vector<RunSettings> expanded;
  for (const RunSettings& s : settings) {
    if (s.mode != "realtime") {
      expanded.push_back(s);
      continue;
    }
    for (double slowdown : sweep.slowdown) {
      for (const std::string& publish : sweep.publish) {
        for (int r = 0; r < repeat; ++r) {
          expanded.push_back(s);
          expanded.back().slowdown = slowdown;
          expanded.back().publish = publish;
          expanded.back().repeat = r;
        }
      }
    }
  }
  return expanded;
}

std::string RunId(const std::string& dataset, const std::string& query,
                  const RunSettings& settings) {
  std::string id = dataset + "_" + query + "_" +
                   CompressionName(settings.compression) + "_c" +
                   std::to_string(settings.cores) + "_" + settings.mode;
  if (!settings.gate.empty()) id += "_" + settings.gate;
  // Slowdown 1 and the first repeat keep the ids runs had before either.
  if (settings.slowdown != 1.0) id += "_x" + FormatThreshold(settings.slowdown);
  if (!settings.publish.empty()) id += "_" + settings.publish;
  if (settings.repeat > 0) id += "_r" + std::to_string(settings.repeat);
  return SafeName(id);
}

BenchPlan PlanSweep(const PlanContext& context,
                    std::vector<PreparedDataset> datasets) {
  BenchPlan plan;
  plan.datasets = std::move(datasets);
  SweepPlanner planner(context, &plan);
  for (std::size_t i = 0; i < context.scenario.datasets.size(); ++i) {
    planner.AddRuns(static_cast<int>(i));
  }
  return plan;
}

}  // namespace vl
