#include "evaluation/bench/runner.h"

#include "evaluation/bench/collect.h"
#include "evaluation/bench/jobs.h"
#include "evaluation/bench/plan.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;

void BenchOptions::Check() const {
  CheckOption(!out_dir.empty(), "bench needs an output folder");
  CheckOption(executor == "local" || executor == "slurm",
              "--executor must be local or slurm, not '" + executor + "'");
  if (executor == "slurm") slurm.Check();
}

ScenarioResult RunScenario(const Scenario& scenario,
                           const BenchOptions& options, Executor& executor) {
  scenario.Check();
  options.Check();
  const fs::path bench_dir = fs::absolute(options.out_dir);
  EnsureWritableDirectory(bench_dir);
  const ToolSet tools(options.tools_dir);
  const PlanContext context{scenario, tools, bench_dir, options.rerun};
  const DatasetJobs dataset_jobs = PlanDatasets(context);
  const std::vector<JobOutcome> dataset_outcomes =
      executor.Execute(dataset_jobs.jobs);
  const BenchPlan plan = PlanSweep(
      context, PrepareDatasets(context, dataset_jobs, dataset_outcomes));
  const std::vector<JobOutcome> outcomes = executor.Execute(plan.jobs);
  const ScenarioResult results = CollectResults(context, plan, outcomes);
  WriteScenarioResult(bench_dir / "results.json", results);
  return results;
}

std::unique_ptr<Executor> MakeExecutor(const BenchOptions& options) {
  options.Check();
  const fs::path bench_dir = fs::absolute(options.out_dir);
  if (options.executor == "slurm") {
    SlurmOptions slurm = options.slurm;
    slurm.resume = options.resume;
    return std::make_unique<SlurmExecutor>(bench_dir, slurm, options.progress);
  }
  return std::make_unique<LocalExecutor>(bench_dir, options.progress);
}

ScenarioResult RunScenario(const Scenario& scenario,
                           const BenchOptions& options) {
  const std::unique_ptr<Executor> executor = MakeExecutor(options);
  return RunScenario(scenario, options, *executor);
}

}  // namespace vl
