// vl-bench SCENARIO.yaml [--out DIR]: runs a scenario's sweep with vl-synth,
// vl-build and vl-localize, writes DIR/results.json, DIR/report.html and
// DIR/report.md, and exits 3 when an expectation of the scenario fails.
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "evaluation/bench/gate.h"
#include "evaluation/bench/runner.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/report/report.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/tool_main.h"

namespace {

constexpr int kExpectationFailed = 3;

int Main(int argc, char** argv) {
  CLI::App app{
      "Runs a benchmark scenario (every combination of its sweep), writes "
      "results.json, report.html and report.md, and checks its expectations "
      "(exit 3 when one fails)."};
  std::string scenario_file;
  std::string out_dir;
  std::string tools_dir;
  std::string baseline;
  std::string log_level = "warn";
  bool rerun = false;
  bool no_report = false;
  bool report_only = false;
  app.add_option("scenario", scenario_file, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir,
                 "Output folder (default: out/bench/<scenario name>)");
  app.add_option("--tools-dir", tools_dir,
                 "Folder holding vl-synth, vl-build and vl-localize (default: "
                 "next to vl-bench, then PATH)");
  app.add_option("--baseline", baseline,
                 "Baseline results.json to compare with (default: "
                 "reports/baseline/results.json beside the scenarios folder, "
                 "if present)");
  app.add_flag("--rerun", rerun,
               "Redo runs that already have a result (generated datasets and "
               "models stay cached in DIR/cache/: delete it to redo them)");
  app.add_flag("--no-report", no_report, "Skip report.html / report.md");
  app.add_flag("--report-only", report_only,
               "Re-render the report and re-check expectations from an "
               "existing DIR/results.json, running nothing");
  app.add_option("--log-level", log_level, "warn, info or debug");
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(log_level);
  const vl::Scenario scenario = vl::ReadScenario(scenario_file);
  const std::filesystem::path out =
      out_dir.empty() ? std::filesystem::path("out") / "bench" / scenario.name
                      : std::filesystem::path(out_dir);

  nlohmann::json results;
  if (report_only) {
    const auto file = out / "results.json";
    try {
      results = nlohmann::json::parse(vl::ReadFile(file));
    } catch (const nlohmann::json::exception& e) {
      throw vl::FileError(file.string(), e.what());
    }
  } else {
    vl::BenchOptions options;
    options.out_dir = out;
    options.tools_dir = tools_dir;
    options.rerun = rerun;
    options.progress = vl::ConsoleProgress();
    results = vl::RunScenario(scenario, options);
  }

  int failed_runs = 0;
  for (const auto& run : results["runs"]) {
    if (run.value("status", "") != "ok") {
      ++failed_runs;
      std::fprintf(stderr, "vl-bench: run %s failed: %s\n",
                   run.value("id", "?").c_str(),
                   run.value("error", "?").c_str());
    }
  }
  if (!no_report) {
    vl::ReportOptions report;
    if (!baseline.empty()) {
      report.baseline = baseline;
    } else {
      const auto guess = scenario.file.parent_path().parent_path() / "reports" /
                         "baseline" / "results.json";
      if (std::filesystem::exists(guess)) report.baseline = guess;
    }
    const vl::ReportOutput output = vl::WriteReport(results, out, report);
    for (const auto& w : output.warnings) {
      std::fprintf(stderr, "vl-bench: report: %s\n", w.c_str());
    }
    std::printf("report: %s (%d figures)\n", output.html.c_str(),
                output.figures);
  }
  std::printf("results: %s (%zu runs, %d failed)\n",
              (out / "results.json").c_str(), results["runs"].size(),
              failed_runs);

  const auto failures = vl::CheckExpectations(scenario, results);
  for (const auto& f : failures) {
    std::printf("EXPECTATION FAILED: %s\n", f.Describe().c_str());
  }
  if (!failures.empty()) return kExpectationFailed;
  if (!scenario.expect.empty()) {
    std::printf("all %zu expectations met\n", scenario.expect.size());
  }
  return failed_runs > 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-bench", [&] { return Main(argc, argv); });
}
