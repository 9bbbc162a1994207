#include "evaluation/report/report.h"

#include <map>
#include <set>
#include <string>
#include <vector>

#include "evaluation/report/baseline.h"
#include "evaluation/report/canvas.h"
#include "evaluation/report/document.h"
#include "evaluation/report/feasibility.h"
#include "evaluation/report/figures.h"
#include "evaluation/report/plotter.h"
#include "evaluation/report/tables.h"
#include "evaluation/results/metric_table.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

void RunsSection(ReportCanvas* canvas, const ScenarioResult& results,
                 const Baseline& baseline, const MetricTable& metrics) {
  ReportDocument& doc = canvas->document();
  doc.Heading("All runs");
  doc.Paragraph(
      "Position error (m) of the filtered trajectory against ground truth; "
      "coverage is the fraction of ground-truth frames with a pose; rpe is "
      "the relative pose error of consecutive poses per metre travelled, "
      "jitter the frame-to-frame change of the error. Delta columns compare "
      "with the baseline run of the same id.");
  doc.Table("runs", RunsTable(results, baseline, metrics));
}

void PeerSection(ReportCanvas* canvas, const ScenarioResult& results,
                 const MetricTable& metrics) {
  const ReportTable table = PeerTable(results, metrics);
  if (table.rows.empty()) return;
  ReportDocument& doc = canvas->document();
  doc.Heading("Peer baseline");
  doc.Paragraph(
      "The same queries localized by the peer's own tools on the same survey "
      "frames (COLMAP: feature_extractor, sequential or exhaustive matcher "
      "and mapper for the survey; feature_extractor, matches_importer and "
      "image_registrator for the queries), aligned to the survey ground "
      "truth the same way. Time per query frame is wall clock of the whole "
      "query step (vl: the vl-localize process; COLMAP: extraction, "
      "matching and registration), mapping excluded. Ratios are vl / peer. "
      "With several peer runs (peer_repeat, each map made afresh with its "
      "own seed), the run with the median of their median errors stands for "
      "the peer, and every run's median and p95 are listed.");
  doc.Table("peer", table);
}

void MethodsSection(ReportCanvas* canvas, const ScenarioResult& results,
                    const MetricTable& metrics) {
  const ReportTable table = MethodsTable(results, metrics);
  if (table.rows.empty()) return;
  ReportDocument& doc = canvas->document();
  doc.Heading("Other methods");
  doc.Paragraph(
      "Trajectories of the same queries made by other systems (the "
      "scenario's methods: file entries), scored against the same ground "
      "truth by the same evaluator. Ratios are vl / method.");
  doc.Table("methods", table);
}

// A run's own page, DIR/report/runs/ID.html (self-contained like the main
// one): its trajectory coloured by error, height and error over time and
// latency histogram. Its warnings join the main page's.
void RunPage(ReportCanvas* canvas, const GnuplotPlotter& plotter,
             const fs::path& root, const RunResult& run,
             const Baseline& baseline) {
  ReportDocument doc("vl-bench run: " + run.id, canvas->document().assets());
  ReportCanvas page(&doc, &plotter, root);
  doc.Paragraph("Dataset " + run.dataset + ", query " + run.query +
                ", settings " + SettingLabel(run.settings) +
                ". Back to the report: ../../report.html.");
  if (TrajectoryFigure(&page, run.id + "_trajectory", run, baseline)) {
    HeightOverTimeFigure(&page, run.id + "_height", run);
    ErrorOverTimeFigure(&page, run.id + "_time", run);
  }
  LatencyHistogramFigure(&page, run.id + "_latency", run);
  WriteFileAtomic(canvas->document().assets() / "runs" / (run.id + ".html"),
                  doc.Html());
  canvas->Absorb(page);
}

// Per dataset and query (finished runs, in run order): the position and
// rotation CDFs, recall curves and box plots per setting of all its runs,
// and a link to each run's page.
void AccuracySections(ReportCanvas* canvas, const GnuplotPlotter& plotter,
                      const fs::path& root, const ScenarioResult& results,
                      const Baseline& baseline) {
  std::map<std::string, std::vector<const RunResult*>> groups;
  std::vector<std::string> order;
  for (const RunResult& run : results.runs) {
    if (!run.ok()) continue;
    const std::string group = run.dataset + " / " + run.query;
    if (!groups.count(group)) order.push_back(group);
    groups[group].push_back(&run);
  }
  // Figure files are numbered by the figures drawn before them.
  const auto name = [canvas](const std::string& prefix) {
    return prefix + "_" + std::to_string(canvas->figures());
  };
  const fs::path pages = canvas->document().assets() / "runs";
  fs::remove_all(pages);
  EnsureWritableDirectory(pages);
  for (const std::string& group : order) {
    const std::vector<const RunResult*>& runs = groups[group];
    canvas->document().Heading("Accuracy: " + group);
    ErrorCdfFigure(canvas, name("cdf"), group, runs, baseline);
    RotationCdfFigure(canvas, name("rotation_cdf"), group, runs);
    RecallFigure(canvas, name("recall"), group, runs);
    SettingsBoxFigure(canvas, name("settings_box"), group, runs);
    canvas->document().Paragraph(
        "Each run's trajectory coloured by error, height and error over "
        "time, and latency histogram, on its own page:");
    std::vector<std::pair<std::string, std::string>> links;
    for (const RunResult* run : runs) {
      RunPage(canvas, plotter, root, *run, baseline);
      links.push_back({"report/runs/" + run->id + ".html", run->id});
    }
    canvas->document().Links(links);
  }
}

std::vector<const RunResult*> Pointers(const ScenarioResult& results) {
  std::vector<const RunResult*> runs;
  for (const RunResult& run : results.runs) runs.push_back(&run);
  return runs;
}

void ModelSection(ReportCanvas* canvas, const ScenarioResult& results,
                  const Baseline& baseline) {
  canvas->document().Heading("Model statistics");
  const BuildsByDataset builds = CollectBuilds(Pointers(results));
  if (builds.empty()) {
    canvas->document().Paragraph(
        "No build reports (vl-build --report) in these results.");
    return;
  }
  std::vector<const RunResult*> base_runs;
  for (const auto& [id, run] : baseline.runs) base_runs.push_back(&run);
  PointsKeptFigure(canvas, builds);
  ObservationsFigure(canvas, builds);
  canvas->document().Table(
      "model_statistics",
      ModelStatisticsTable(builds, CollectBuilds(base_runs)));
}

void StorageSection(ReportCanvas* canvas, const ScenarioResult& results,
                    const Baseline& baseline) {
  canvas->document().Heading("Storage and accuracy");
  const std::vector<const RunResult*> runs = StorageRuns(results);
  if (runs.empty()) {
    canvas->document().Paragraph("No finished runs.");
    return;
  }
  StorageFigure(canvas, runs);
  canvas->document().Table("storage", StorageTable(runs, baseline));
}

void TimingSection(ReportCanvas* canvas, const ScenarioResult& results,
                   const Baseline& baseline) {
  ReportDocument& doc = canvas->document();
  doc.Heading("Timing per core budget");
  doc.Paragraph(
      "Milliseconds per frame and stage from vl-localize --timing (median / "
      "p95); runs never overlap and each is pinned to its core budget. "
      "Frames without a pose are the video frames vl-localize gave no pose "
      "(in realtime mode, those dropped or missed to keep up).");
  const ReportTable table = TimingTable(results, baseline);
  if (table.rows.empty()) {
    doc.Paragraph("No timing files in these results.");
    return;
  }
  doc.Table("timing", table);
}

// Timings compare only between runs on one processor model. On a cluster the
// runs of one dataset and query, the rows the timing and peer tables set side
// by side, may land on different nodes; each such group is warned about,
// naming which run ran on what.
void CpuModelWarnings(ReportCanvas* canvas, const ScenarioResult& results) {
  // Dataset / query -> CPU model -> runs.
  std::map<std::string, std::map<std::string, std::vector<std::string>>> groups;
  std::vector<std::string> order;
  for (const RunResult& run : results.runs) {
    if (!run.ok()) continue;
    const std::string group = run.dataset + " / " + run.query;
    if (!groups.count(group)) order.push_back(group);
    auto& models = groups[group];
    if (!run.cpu_model.empty()) models[run.cpu_model].push_back(run.id);
    if (run.peer && !run.peer->cpu_model.empty()) {
      models[run.peer->cpu_model].push_back(run.id + " (peer)");
    }
  }
  for (const std::string& group : order) {
    const auto& models = groups[group];
    if (models.size() < 2) continue;
    std::string where;
    for (const auto& [cpu, ids] : models) {
      where += (where.empty() ? "" : "; ") + cpu + ":";
      for (const std::string& id : ids) where += " " + id;
    }
    canvas->Warn("the timed runs of " + group + " ran on " +
                 std::to_string(models.size()) +
                 " CPU models, so their timings do not compare: " + where);
  }
}

// How real-time runs emulate a device and are scored (docs/realtime.md).
constexpr const char* kEmulation =
    "Real-time runs play the query by the clock. Slowdown S emulates a "
    "device S times slower than this machine by running the clock S times "
    "faster, so that every stage's cost relative to the frame interval grows "
    "by S; poses per second and milliseconds are on the device's clock. "
    "Frames are decoded before the clock starts (a device's camera hands "
    "them over decoded), and --cores N pins the run to N CPUs, its thread "
    "pools sized from that affinity mask. The emulation scales compute "
    "only: memory bandwidth, caches and video decoding are this machine's, "
    "and a device's thermal throttling and other load are not modelled. "
    "Live scoring takes, at every ground-truth time t, the pose the device "
    "had published by t on its own clock, against the ground truth at t; "
    "availability is the fraction of ground-truth times with a published "
    "pose younger than 0.5 s. Each figure is the median over the setting's "
    "repeats (min and max in feasibility.csv); the reference work's phone "
    "estimate, 4 poses/s at 10x, is drawn as a point.";

// Per dataset and query run at two slowdowns or more, the real-time runs
// against slowdown; and the table of all of them (nothing without real-time
// runs).
void FeasibilitySection(ReportCanvas* canvas, const ScenarioResult& results,
                        const MetricTable& metrics) {
  const std::vector<FeasibilitySetting> settings = FeasibilitySettings(results);
  if (settings.empty()) return;
  ReportDocument& doc = canvas->document();
  doc.Heading("Feasibility: live accuracy and pose rate against slowdown");
  doc.Paragraph(kEmulation);
  std::map<std::string, std::vector<const FeasibilitySetting*>> groups;
  std::vector<std::string> order;
  for (const FeasibilitySetting& s : settings) {
    const std::string group = s.dataset + " / " + s.query;
    if (!groups.count(group)) order.push_back(group);
    groups[group].push_back(&s);
  }
  for (const std::string& group : order) {
    std::set<double> slowdowns;
    for (const FeasibilitySetting* s : groups[group])
      slowdowns.insert(s->settings.slowdown);
    // A line needs two slowdowns; with one, the table says it all.
    if (slowdowns.size() < 2) continue;
    FeasibilityFigure(canvas,
                      "feasibility_" + std::to_string(canvas->figures()), group,
                      groups[group], metrics);
  }
  doc.Table("feasibility", FeasibilityTable(settings, metrics));
}

std::string BaselineText(const Baseline& baseline) {
  if (baseline.file.empty()) return "none";
  return baseline.file.string() + " (" + std::to_string(baseline.runs.size()) +
         " runs)";
}

}  // namespace

void ReportOptions::Check() const {
  CheckOption(!gnuplot.empty(), "report needs a gnuplot program name");
}

ReportOutput WriteReport(const ScenarioResult& results, const fs::path& dir,
                         const ReportOptions& options) {
  options.Check();
  const fs::path root = fs::absolute(dir);
  const fs::path assets = root / "report";
  EnsureWritableDirectory(assets);
  ReportDocument doc("vl-bench report: " + results.scenario, assets);
  const GnuplotPlotter plotter(options.gnuplot, assets);
  ReportCanvas canvas(&doc, &plotter, root);
  std::vector<std::string> baseline_warnings;
  const Baseline baseline =
      LoadBaseline(options.baseline, results.scenario, &baseline_warnings);
  for (const std::string& w : baseline_warnings) canvas.Warn(w);
  const MetricTable metrics = RunMetricTable(ScoringOptions(results));
  doc.Paragraph(std::to_string(results.runs.size()) +
                " runs. Baseline: " + BaselineText(baseline) + ".");
  RunsSection(&canvas, results, baseline, metrics);
  PeerSection(&canvas, results, metrics);
  MethodsSection(&canvas, results, metrics);
  AccuracySections(&canvas, plotter, root, results, baseline);
  ModelSection(&canvas, results, baseline);
  StorageSection(&canvas, results, baseline);
  TimingSection(&canvas, results, baseline);
  CpuModelWarnings(&canvas, results);
  FeasibilitySection(&canvas, results, metrics);
  if (!canvas.warnings().empty()) {
    doc.Heading("Warnings");
    for (const std::string& w : canvas.warnings()) doc.Paragraph(w);
  }
  ReportOutput output;
  output.html = root / "report.html";
  output.md = root / "report.md";
  output.figures = canvas.figures();
  output.run_figures = canvas.absorbed_figures();
  output.warnings = canvas.warnings();
  WriteFileAtomic(output.html, doc.Html());
  WriteFileAtomic(output.md, doc.Markdown());
  return output;
}

}  // namespace vl
