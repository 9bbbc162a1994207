// vl-eval GROUND_TRUTH ESTIMATE...: scores trajectories made by any system
// against ground truth with evo's definitions (docs/evaluation.md).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "evaluation/report/report.h"
#include "evaluation/results/evaluate.h"
#include "evaluation/results/result_json.h"
#include "evaluation/scoring/scoring.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/tool_main.h"

namespace {

struct Arguments {
  std::string ground_truth;
  std::vector<std::string> estimates;
  std::string format = "tum";
  std::string gt_format;  // Empty: as --format.
  std::vector<std::string> times;
  std::vector<std::string> align_with;
  std::string align = "none";
  std::string delta_unit = "f";
  std::string bins;
  std::string json;
  std::string report;
  std::string log_level = "warn";
};

// DIR/results.json, report.html and report.md of the scored estimates, as
// vl-bench writes them.
void WriteEvaluationReport(const vl::ScoringResult& result,
                           const vl::TrajectoryEvaluationOptions& options,
                           const std::string& dir) {
  const vl::ScenarioResult runs =
      vl::ScoringResults(result, options.recall, dir);
  vl::WriteScenarioResult(std::filesystem::path(dir) / "results.json", runs);
  const vl::ReportOutput output =
      vl::WriteReport(runs, dir, vl::ReportOptions{});
  for (const auto& w : output.warnings) {
    std::fprintf(stderr, "vl-eval: report: %s\n", w.c_str());
  }
  std::printf("report: %s (%d figures)\n", output.html.c_str(), output.figures);
}

// "0.25:2,0.5:5" -> {{0.25, 2}, {0.5, 5}}.
std::vector<vl::AccuracyBin> ParseBins(const std::string& text) {
  std::vector<vl::AccuracyBin> bins;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    vl::AccuracyBin bin;
    char colon = 0;
    std::istringstream pair(item);
    if (!(pair >> bin.position_m >> colon >> bin.rotation_deg) ||
        colon != ':' || !pair.eof()) {
      throw vl::UsageError("--bins: '" + item + "' is not METRES:DEGREES");
    }
    bins.push_back(bin);
  }
  return bins;
}

// Assigns --times files to the KITTI inputs in command-line order.
vl::ScoringRequest MakeRequest(const Arguments& a,
                               const vl::TrajectoryEvaluationOptions& options) {
  vl::ScoringRequest request;
  request.options = options;
  const vl::TrajectoryFormat format = vl::ParseTrajectoryFormat(a.format);
  const vl::TrajectoryFormat gt_format =
      a.gt_format.empty() ? format : vl::ParseTrajectoryFormat(a.gt_format);
  std::size_t next_times = 0;
  auto file = [&](const std::string& path, vl::TrajectoryFormat f) {
    vl::TrajectoryFile t{path, f, {}};
    if (f == vl::TrajectoryFormat::kKitti && next_times < a.times.size()) {
      t.times = a.times[next_times++];
    }
    return t;
  };
  request.ground_truth = file(a.ground_truth, gt_format);
  for (const std::string& e : a.estimates) {
    request.estimates.push_back(file(e, format));
  }
  if (next_times < a.times.size()) {
    throw vl::UsageError("--times: more times files than KITTI inputs");
  }
  if (!a.align_with.empty()) {
    request.align_with = {{a.align_with[0], gt_format, {}},
                          {a.align_with[1], format, {}}};
  }
  return request;
}

void AddOptions(CLI::App& app, Arguments& a,
                vl::TrajectoryEvaluationOptions& o) {
  app.add_option("ground_truth", a.ground_truth, "Ground-truth trajectory")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("estimates", a.estimates, "Estimated trajectories")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--format", a.format,
                 "Format of the estimates: tum, kitti, colmap (images.txt) "
                 "or vlnet")
      ->capture_default_str();
  app.add_option("--gt-format", a.gt_format,
                 "Format of the ground truth (default: --format)");
  app.add_option("--times", a.times,
                 "Times file of a KITTI input, one per KITTI file in "
                 "command-line order (ground truth first); untimed KITTI "
                 "files pair line by line")
      ->check(CLI::ExistingFile);
  app.add_option("--align", a.align, "none, se3 (evo -a) or sim3 (evo -as)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "se3", "sim3"}));
  app.add_option("--align-first", o.align_first_n,
                 "Fit the alignment to the first N pairs (-1: all)")
      ->capture_default_str();
  app.add_option("--align-with", a.align_with,
                 "Fit the alignment on this GROUND_TRUTH ESTIMATE pair of "
                 "files and apply it to every estimate")
      ->expected(2)
      ->check(CLI::ExistingFile);
  app.add_option("--max-dt", o.max_dt_s,
                 "Largest time difference of a pose pair, seconds")
      ->capture_default_str();
  app.add_flag("--interpolate", o.interpolate,
               "Interpolate the ground truth at each estimate's time");
  app.add_option("--delta", o.delta, "RPE pair spacing, in --delta-unit")
      ->capture_default_str();
  app.add_option("--delta-unit", a.delta_unit,
                 "f (frames), m (metres travelled) or s (seconds)")
      ->capture_default_str()
      ->check(CLI::IsMember({"f", "m", "s"}));
  app.add_option("--bins", a.bins,
                 "Recall bins METRES:DEGREES,... (default 0.25:2,0.5:5,5:10)");
  app.add_option("--json", a.json, "Write the figures as JSON");
  app.add_option("--report", a.report,
                 "Write results.json, report.html and report.md (vl-bench's "
                 "report) into this folder");
  app.add_option("--log-level", a.log_level, "warn, info or debug")
      ->capture_default_str();
}

int Main(int argc, char** argv) {
  CLI::App app{
      "Scores estimated trajectories against ground truth (evo's APE, RPE "
      "and alignment; jitter; recall bins)."};
  Arguments a;
  vl::TrajectoryEvaluationOptions options;
  AddOptions(app, a, options);
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(a.log_level);
  options.align = a.align == "sim3"  ? vl::TrajectoryAlignment::kSim3
                  : a.align == "se3" ? vl::TrajectoryAlignment::kSe3
                                     : vl::TrajectoryAlignment::kNone;
  options.delta_unit = a.delta_unit == "m"   ? vl::DeltaUnit::kMetres
                       : a.delta_unit == "s" ? vl::DeltaUnit::kSeconds
                                             : vl::DeltaUnit::kFrames;
  if (!a.bins.empty()) options.recall.bins = ParseBins(a.bins);
  const vl::ScoringRequest request = MakeRequest(a, options);
  const vl::ScoringResult result = vl::ScoreTrajectories(request);
  if (!a.json.empty()) {
    vl::WriteFileAtomic(a.json,
                        vl::ScoringJson(result, options).dump(2) + "\n");
  }
  std::cout << vl::ScoringTable(result);
  if (!a.report.empty()) WriteEvaluationReport(result, options, a.report);
  for (const vl::ScoredEstimate& s : result.estimates) {
    if (!s.evaluation.ok()) {
      throw vl::Error(s.file.string() + ": " + s.evaluation.message);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-eval", [&] { return Main(argc, argv); });
}
