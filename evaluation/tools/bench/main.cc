// vl-bench SCENARIO.yaml [--out DIR] [--executor local|slurm]: runs a
// scenario's sweep with vl-synth, vl-build and vl-localize, writes
// DIR/results.json, DIR/report.html and DIR/report.md, and exits 3 when an
// expectation of the scenario fails.
// vl-bench merge RESULTS.json... --out DIR: one report of separate runs.
// vl-bench publish DIR... --out SITE_DIR: a static site of reports.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "evaluation/bench/gate.h"
#include "evaluation/bench/runner.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/report/report.h"
#include "evaluation/report/site.h"
#include "evaluation/results/merge.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/command_line.h"
#include "localizer/base/file_util.h"
#include "localizer/base/tool_main.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExpectationFailed = 3;

struct Flags {
  std::string scenario_file;
  std::string out_dir;
  std::string tools_dir;
  std::string baseline;
  std::string log_level = "warn";
  bool rerun = false;
  std::string executor = "local";
  bool resume = false;
  vl::SlurmOptions slurm;
  bool no_report = false;
  bool report_only = false;
};

void AddSlurmFlags(CLI::App* app, vl::SlurmOptions* s) {
  const char* group = "Slurm (--executor slurm)";
  app->add_option("--partition", s->partition, "sbatch --partition")
      ->group(group);
  app->add_option("--account", s->account, "sbatch --account")->group(group);
  app->add_option("--time", s->time,
                  "sbatch --time per job (e.g. 30 or 2:00:00)")
      ->group(group);
  app->add_option("--mem", s->memory, "sbatch --mem per job (e.g. 8G)")
      ->capture_default_str()
      ->group(group);
  app->add_option("--sbatch-arg", s->sbatch_args,
                  "More sbatch arguments, one per flag (e.g. "
                  "--sbatch-arg=--qos=short); repeatable")
      ->allow_extra_args(false)
      ->group(group);
  app->add_option("--cpus", s->default_cpus,
                  "sbatch --cpus-per-task of dataset and model jobs (0 = the "
                  "CPUs vl-bench may use)")
      ->capture_default_str()
      ->group(group);
  app->add_option("--poll", s->poll_s,
                  "Longest wait between two looks at the queue, seconds (a job "
                  "whose Slurm log is closed is looked at at once)")
      ->capture_default_str()
      ->group(group);
}

void AddFlags(CLI::App* app, Flags* f) {
  app->add_option("scenario", f->scenario_file, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--out", f->out_dir,
                  "Output folder (default: out/bench/<scenario name>)");
  app->add_option("--tools-dir", f->tools_dir,
                  "Folder holding vl-synth, vl-build and vl-localize "
                  "(default: next to vl-bench, then PATH)");
  app->add_option("--baseline", f->baseline,
                  "Baseline results.json to compare with (default: "
                  "reports/baseline/results.json beside the scenarios "
                  "folder, if present)");
  app->add_flag("--rerun", f->rerun,
                "Redo runs that already have a result (generated datasets "
                "and models stay cached in DIR/cache/: delete it to redo "
                "them)");
  app->add_option("--executor", f->executor,
                  "Where jobs run: local (this machine, one at a time) or "
                  "slurm (sbatch jobs; DIR on a filesystem the nodes share)")
      ->check(CLI::IsMember({"local", "slurm"}));
  app->add_flag("--resume", f->resume,
                "Pick up after an earlier vl-bench on DIR died: with slurm, "
                "wait for the jobs it left queued or running instead of "
                "refusing to start (finished jobs are never rerun either "
                "way)");
  AddSlurmFlags(app, &f->slurm);
  app->add_flag("--no-report", f->no_report, "Skip report.html / report.md");
  app->add_flag("--report-only", f->report_only,
                "Re-render the report and re-check expectations from an "
                "existing DIR/results.json, running nothing");
  app->add_option("--log-level", f->log_level, "warn, info or debug");
}

void WriteReportFor(const vl::Scenario& scenario,
                    const vl::ScenarioResult& results, const Flags& flags,
                    const fs::path& out) {
  vl::ReportOptions report;
  if (!flags.baseline.empty()) {
    report.baseline = flags.baseline;
  } else {
    const auto guess = scenario.file.parent_path().parent_path() / "reports" /
                       "baseline" / "results.json";
    if (fs::exists(guess)) report.baseline = guess;
  }
  const vl::ReportOutput output = vl::WriteReport(results, out, report);
  for (const auto& w : output.warnings) {
    std::fprintf(stderr, "vl-bench: report: %s\n", w.c_str());
  }
  std::printf("report: %s (%d figures)\n", output.html.c_str(), output.figures);
}

// Prints the failures of the scenario's expectations; true if there are.
bool GateFails(const vl::Scenario& scenario,
               const vl::ScenarioResult& results) {
  const auto failures = vl::CheckExpectations(scenario, results);
  for (const auto& f : failures) {
    std::printf("EXPECTATION FAILED: %s\n", f.Describe().c_str());
  }
  if (failures.empty() && !scenario.expect.empty()) {
    std::printf("all %zu expectations met\n", scenario.expect.size());
  }
  return !failures.empty();
}

// vl-bench merge RESULTS.json... --out DIR.
int Merge(int argc, char** argv) {
  CLI::App app{
      "Merges the results.json of separate vl-bench runs (other machines, "
      "other days) into DIR/results.json and one report."};
  app.name("vl-bench merge");
  std::vector<std::string> inputs;
  std::string out, baseline;
  app.add_option("results", inputs, "results.json files")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "Output folder")->required();
  app.add_option("--baseline", baseline, "Baseline results.json to compare");
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  const vl::ScenarioResult merged =
      vl::MergeResults({inputs.begin(), inputs.end()});
  vl::EnsureWritableDirectory(out);
  vl::WriteScenarioResult(fs::path(out) / "results.json", merged);
  vl::ReportOptions report;
  report.baseline = baseline;
  const vl::ReportOutput output = vl::WriteReport(merged, out, report);
  for (const auto& w : output.warnings) {
    std::fprintf(stderr, "vl-bench: report: %s\n", w.c_str());
  }
  std::printf("merged %zu runs of %zu results into %s\n", merged.runs.size(),
              inputs.size(), (fs::path(out) / "results.json").c_str());
  std::printf("report: %s (%d figures)\n", output.html.c_str(), output.figures);
  return 0;
}

// vl-bench publish DIR... --out SITE_DIR.
int Publish(int argc, char** argv) {
  CLI::App app{
      "Publishes vl-bench output folders as a static site: an index of the "
      "reports with the trend of each scenario's key figures across commits."};
  app.name("vl-bench publish");
  std::vector<std::string> dirs;
  std::string out;
  app.add_option("dirs", dirs, "vl-bench output folders (with results.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "Site folder")->required();
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  const vl::SiteOutput site = vl::PublishSite({dirs.begin(), dirs.end()}, out);
  std::printf("site: %s (%d reports)\n", site.index.c_str(), site.reports);
  return 0;
}

int Main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "merge") return Merge(argc - 1, argv + 1);
  if (command == "publish") return Publish(argc - 1, argv + 1);
  CLI::App app{
      "Runs a benchmark scenario (every combination of its sweep), writes "
      "results.json, report.html and report.md, and checks its expectations "
      "(exit 3 when one fails)."};
  Flags flags;
  AddFlags(&app, &flags);
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(flags.log_level);
  const vl::Scenario scenario = vl::ReadScenario(flags.scenario_file);
  const fs::path out = flags.out_dir.empty()
                           ? fs::path("out") / "bench" / scenario.name
                           : fs::path(flags.out_dir);
  vl::ScenarioResult results;
  if (flags.report_only) {
    results = vl::ReadScenarioResult(out / "results.json");
  } else {
    vl::BenchOptions options;
    options.out_dir = out;
    options.tools_dir = flags.tools_dir;
    options.rerun = flags.rerun;
    options.executor = flags.executor;
    options.resume = flags.resume;
    options.slurm = flags.slurm;
    options.progress = vl::ConsoleProgress();
    results = vl::RunScenario(scenario, options);
  }
  int failed_runs = 0;
  for (const vl::RunResult& run : results.runs) {
    if (run.ok()) continue;
    ++failed_runs;
    std::fprintf(stderr, "vl-bench: run %s failed: %s\n", run.id.c_str(),
                 run.error.c_str());
  }
  if (!flags.no_report) WriteReportFor(scenario, results, flags, out);
  std::printf("results: %s (%zu runs, %d failed)\n",
              (out / "results.json").c_str(), results.runs.size(), failed_runs);
  if (GateFails(scenario, results)) return kExpectationFailed;
  return failed_runs > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-bench", [&] { return Main(argc, argv); });
}
