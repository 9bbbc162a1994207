#include "evaluation/report/report.h"

#include <algorithm>
#include <regex>
#include <set>

#include "evaluation/report/tables.h"
#include "evaluation/results/metric_table.h"
#include "localizer/base/csv.h"
#include "tests/evaluation/report/report_fixture.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

using ReportTest = testing::ReportFixture;

using testing::Count;

TEST(ReportOptionsTest, DefaultsAreValid) {
  EXPECT_NO_THROW(ReportOptions().Check());
}

TEST_F(ReportTest, WritesSelfContainedHtmlAndMarkdown) {
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  // Per query (2): position and rotation CDFs, recall curves, box plots per
  // setting; then points kept, observations per point, model size vs
  // accuracy. Each run's own figures are on its page.
  EXPECT_EQ(out.figures, 11);
  const std::string html = ReadFile(out.html);
  EXPECT_EQ(Count(html, "<img "), out.figures);
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,iVBORw0KGgo"),
            out.figures);
  // Nothing is fetched from elsewhere.
  EXPECT_FALSE(std::regex_search(
      html, std::regex("(src|href)\\s*=\\s*\"(https?:|//|file:)")));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // Tables with the numbers and the change against the baseline.
  EXPECT_NE(html.find("street_same-day_mf0-all_c2_offline"), std::string::npos);
  EXPECT_NE(html.find("<td>-0.050</td>"), std::string::npos);
  EXPECT_NE(html.find("extract median ms"), std::string::npos);
  const std::string md = ReadFile(out.md);
  EXPECT_EQ(Count(md, "](report/"), out.figures +
                                        Count(md, "Numbers: [report/") +
                                        Count(md, "](report/runs/"));
  EXPECT_EQ(Count(md, "](report/runs/"),
            static_cast<int>(results_.runs.size()));
  for (const auto& entry :
       fs::recursive_directory_iterator(dir_ / "out" / "report")) {
    if (entry.is_directory()) continue;
    EXPECT_GT(fs::file_size(entry.path()), 0u) << entry.path();
  }
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report" / "runs.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report" / "timing.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report" / "storage.csv"));
}

// An other method's summary whose median is `median` m.
MethodResult Method(const std::string& name, double median,
                    const fs::path& errors_csv) {
  MethodResult m;
  m.name = name;
  m.status = RunStatus::kOk;
  m.errors = ErrorSummary();
  m.errors->position_m.median = median;
  m.errors->coverage = 0.625;
  m.files.errors_csv = errors_csv;
  return m;
}

TEST_F(ReportTest, FileMethodsTableAndCdfSeriesBesideVl) {
  for (RunResult& run : results_.runs) {
    MethodResult orb = Method("orb", 0.375, run.files.errors_csv);
    orb.median_ratio = 0.25;
    MethodResult hloc;
    hloc.name = "hloc";
    hloc.error = "no such file";
    run.methods = {orb, hloc};
  }
  const ReportOutput out = Render();
  // gnuplot drew every CDF with the methods' series (their colours parse).
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const std::string md = ReadFile(out.md);
  EXPECT_NE(md.find("## Other methods"), std::string::npos);
  EXPECT_NE(md.find("| vl median m | method median m |"), std::string::npos);
  EXPECT_NE(md.find("| method rpe m/m |"), std::string::npos);
  EXPECT_NE(md.find("| 0.375 |"), std::string::npos);
  EXPECT_NE(md.find("| 0.25 |"), std::string::npos);
  EXPECT_NE(md.find("failed: no such file"), std::string::npos);
  // Two rows per run, the method's figures from its own summary.
  const CsvTable methods = ReadCsv(dir_ / "out" / "report" / "methods.csv");
  ASSERT_EQ(methods.size(), 2 * results_.runs.size());
  const CsvRow& row = methods.rows()[0];
  EXPECT_EQ(methods.Text(row, methods.Column("method")), "orb");
  EXPECT_EQ(methods.Number(row, methods.Column("method median m")), 0.375);
  EXPECT_EQ(methods.Number(row, methods.Column("method coverage")), 0.625);
  EXPECT_NE(methods.Number(row, methods.Column("vl median m")), 0.375);
  // Each CDF has the method's series once, beside vl's.
  const std::string cdf = ReadFile(dir_ / "out" / "report" / "cdf_0.csv");
  EXPECT_EQ(Count(cdf, ",orb,"), 1) << cdf;
  EXPECT_EQ(Count(cdf, ",hloc,"), 0) << cdf;
}

TEST_F(ReportTest, NoMethodsNoMethodsSection) {
  const ReportOutput out = Render();
  EXPECT_EQ(ReadFile(out.md).find("Other methods"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report" / "methods.csv"));
}

// The fixture's runs as real-time runs at each of `slowdowns`.
std::vector<RunResult> RealTimeRuns(const std::vector<RunResult>& offline,
                                    const std::vector<double>& slowdowns) {
  std::vector<RunResult> runs;
  for (const RunResult& run : offline) {
    for (double slowdown : slowdowns) {
      RunResult rt = run;
      rt.id += "_x" + FormatThreshold(slowdown);
      rt.settings.mode = "realtime";
      rt.settings.slowdown = slowdown;
      LiveSummary live;
      live.position_m.median = 0.1 * slowdown;
      live.position_m.p95 = 0.3 * slowdown;
      live.age_ms.median = 50 * slowdown;
      live.availability = 1.0 - 0.05 * slowdown;
      rt.live = live;
      if (!rt.timing) rt.timing = TimingSummary();
      rt.timing->realtime = true;
      rt.timing->slowdown = slowdown;
      rt.timing->device_poses_per_s = 30 / slowdown;
      rt.timing->late_matches = 10;
      runs.push_back(rt);
    }
  }
  return runs;
}

// Real-time runs add the feasibility section: one figure per dataset and
// query against slowdown, with its numbers in feasibility.csv.
TEST_F(ReportTest, FeasibilityFigureOfRealTimeRuns) {
  std::set<std::string> groups;
  for (const RunResult& run : results_.runs)
    groups.insert(run.dataset + "/" + run.query);
  const std::vector<RunResult> runs = RealTimeRuns(results_.runs, {1.0, 10.0});
  results_.runs = runs;
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const std::string md = ReadFile(out.md);
  EXPECT_NE(md.find("## Feasibility"), std::string::npos);
  // One row per setting: each run at both slowdowns.
  EXPECT_EQ(Count(md, "](report/feasibility_"),
            static_cast<int>(groups.size()));
  const CsvTable csv = ReadCsv(dir_ / "out" / "report" / "feasibility.csv");
  EXPECT_EQ(csv.size(), static_cast<int>(runs.size()));
  EXPECT_EQ(csv.Values("device poses/s")[1], 3.0);
  EXPECT_EQ(csv.Values("live median m")[1], 1.0);
}

// Real-time runs at one slowdown have no line to draw: the table only, and
// no plotting warnings.
TEST_F(ReportTest, FeasibilityTableOnlyAtOneSlowdown) {
  results_.runs = RealTimeRuns(results_.runs, {1.0});
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const std::string md = ReadFile(out.md);
  EXPECT_NE(md.find("## Feasibility"), std::string::npos);
  EXPECT_EQ(Count(md, "](report/feasibility_"), 0);
  const CsvTable csv = ReadCsv(dir_ / "out" / "report" / "feasibility.csv");
  EXPECT_EQ(csv.size(), static_cast<int>(results_.runs.size()));
}

TEST_F(ReportTest, PeerColumnsAndCdfSeriesBesideVl) {
  for (RunResult& run : results_.runs) {
    run.time_per_frame_ms = 12.5;
    PeerResult peer;
    peer.peer = "colmap";
    peer.status = RunStatus::kOk;
    peer.errors = ErrorSummary();
    peer.errors->position_m.median = 0.375;
    peer.errors->position_m.p95 = 0.5;
    peer.errors->coverage = 0.625;
    peer.time_per_frame_ms = 1250.0;
    peer.files.errors_csv = run.files.errors_csv;
    run.peer = peer;
    run.peer_ratio = PeerRatio{0.5, 0.01, std::nullopt};
  }
  // The first run's peer ran three times; the others once.
  PeerResult& repeated = *results_.runs[0].peer;
  repeated.seed = 2;
  repeated.repeats = {{0, RunStatus::kOk, "", 0.1, 0.25, 0.75, 1.0},
                      {1, RunStatus::kFailed, "mapper failed", 0.0,
                       std::nullopt, std::nullopt, std::nullopt},
                      {2, RunStatus::kOk, "", 0.1, 0.375, 0.5, 0.625}};
  const ReportOutput out = Render();
  const std::string md = ReadFile(out.md);
  EXPECT_NE(md.find("| peer runs |"), std::string::npos);
  EXPECT_NE(md.find("| seed 2 of 3; medians 0.250 / failed / 0.375 m, p95 "
                    "0.750 / failed / 0.500 m |"),
            std::string::npos)
      << md;
  EXPECT_EQ(Count(md, "| ok | 1 |"),
            static_cast<int>(results_.runs.size()) - 1);
  EXPECT_NE(md.find("## Peer baseline"), std::string::npos);
  EXPECT_NE(md.find("| peer median m |"), std::string::npos);
  EXPECT_NE(md.find("| 0.375 |"), std::string::npos);
  EXPECT_NE(md.find("| 1250.0 |"), std::string::npos);
  EXPECT_NE(md.find("| 0.010 |"), std::string::npos);
  // Each CDF has the COLMAP series once (the runs of a query share it)
  // beside every run's filtered and raw ones.
  const std::string cdf = ReadFile(dir_ / "out" / "report" / "cdf_0.csv");
  EXPECT_EQ(Count(cdf, ",colmap,"), 1) << cdf;
  EXPECT_GT(Count(cdf, ",filtered,"), 1) << cdf;
}

TEST_F(ReportTest, WarnsWhenTimedRunsRanOnDifferentCpuModels) {
  EXPECT_TRUE(Render().warnings.empty());
  // The runs of one query ran on two processor models (or its peer did).
  int n = 0;
  for (RunResult& run : results_.runs) {
    if (run.query == "same-day") {
      run.cpu_model = n++ == 0 ? "Xeon Gold 6130" : "EPYC 7302";
    } else {
      run.cpu_model = "EPYC 7302";
    }
  }
  const ReportOutput out = Render();
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_NE(out.warnings[0].find("street / same-day ran on 2 CPU models"),
            std::string::npos)
      << out.warnings[0];
  EXPECT_NE(out.warnings[0].find("Xeon Gold 6130: street_same-day"),
            std::string::npos)
      << out.warnings[0];
  EXPECT_NE(ReadFile(out.html).find("do not compare"), std::string::npos);
  for (RunResult& run : results_.runs) {
    run.cpu_model = "EPYC 7302";
    PeerResult peer;
    peer.status = RunStatus::kOk;
    peer.cpu_model = "M1";
    run.peer = peer;
  }
  EXPECT_EQ(Render().warnings.size(), 2u);  // Each query with its peer.
}

TEST_F(ReportTest, BaselineOfAnotherScenarioIsNotCompared) {
  nlohmann::json other = nlohmann::json::parse(ReadFile(baseline_));
  other["scenario"] = "outdoor";
  WriteFileAtomic(baseline_, other.dump());
  const ReportOutput out = Render();
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_NE(out.warnings[0].find("scenario 'outdoor'"), std::string::npos);
  EXPECT_EQ(ReadFile(out.html).find("<td>-0.050</td>"), std::string::npos);
}

TEST_F(ReportTest, BaselineOfTheSameScenarioIsFoundBesideAnother) {
  // reports/baseline/results.json is ci's; fake's is in fake/ beside it.
  const nlohmann::json own = nlohmann::json::parse(ReadFile(baseline_));
  fs::create_directories(dir_ / "fake");
  WriteFileAtomic(dir_ / "fake" / "results.json", own.dump());
  nlohmann::json other = own;
  other["scenario"] = "ci";
  for (auto& run : other["runs"]) run["position_error_m"]["median"] = 9.0;
  WriteFileAtomic(baseline_, other.dump());
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const std::string md = ReadFile(out.md);
  EXPECT_NE(md.find((dir_ / "fake" / "results.json").string()),
            std::string::npos);
  EXPECT_NE(ReadFile(out.html).find("<td>-0.050</td>"), std::string::npos);
  fs::remove_all(dir_ / "fake");
  EXPECT_NE(Render().warnings.at(0).find("is of scenario 'ci'"),
            std::string::npos);
}

TEST_F(ReportTest, MissingRunFilesAndGnuplotAreWarningsNotFailures) {
  for (RunResult& run : results_.runs) run.files.errors_csv.clear();
  ReportOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  const ReportOutput out = WriteReport(results_, dir_ / "out", options);
  EXPECT_EQ(out.figures, 0);
  EXPECT_FALSE(out.warnings.empty());
  EXPECT_TRUE(fs::exists(out.html));
  EXPECT_NE(ReadFile(out.html).find("Warnings"), std::string::npos);
}

// The runs table's columns are the metric table's summary entries (with
// the thresholds and bins the runs were scored with) and its delta ones.
TEST_F(ReportTest, RunsTableColumnsComeFromTheMetricTable) {
  const MetricTable metrics = RunMetricTable(ScoringOptions(results_));
  const ReportTable table = RunsTable(results_, Baseline(), metrics);
  std::size_t column = 2;
  for (const MetricDefinition& m : metrics) {
    if (!m.summary) continue;
    SCOPED_TRACE(m.key);
    ASSERT_LT(column, table.header.size());
    EXPECT_EQ(table.header[column], m.label);
    EXPECT_EQ(table.rows[0][column],
              FormatNumber(m.value(results_.runs[0]), m.digits));
    ++column;
  }
  EXPECT_EQ(table.header[column], "Δ median m");
  // Runs scored with other thresholds and bins get their columns.
  for (RunResult& run : results_.runs) {
    run.errors->within = {{2.5, 0.7}};
    run.errors->bins = {{{1.0, 3.0}, 0.6}};
  }
  const ReportTable custom =
      RunsTable(results_, Baseline(), RunMetricTable(ScoringOptions(results_)));
  const auto at = [&](const std::string& label) {
    const auto it =
        std::find(custom.header.begin(), custom.header.end(), label);
    return it == custom.header.end() ? -1 : it - custom.header.begin();
  };
  ASSERT_GE(at("within 2.5m"), 0);
  ASSERT_GE(at("1m/3deg"), 0);
  EXPECT_LT(at("within 0.25m"), 0);
  EXPECT_EQ(custom.rows[0][at("within 2.5m")], "0.700");
  EXPECT_EQ(custom.rows[0][at("1m/3deg")], "0.600");
}

// The committed baselines are of the unversioned form: read as the
// baseline, their runs are compared figure by figure.
TEST_F(ReportTest, BaselineOfTheUnversionedFormIsCompared) {
  const fs::path old = vl::testing_util::SourceDir() / "reports" / "baseline";
  const ScenarioResult ci = ReadScenarioResult(old / "results.json");
  ReportOptions options;
  options.baseline = old / "results.json";
  options.gnuplot = "/nonexistent/gnuplot";
  WriteReport(ci, dir_ / "out", options);
  const std::string runs = ReadFile(dir_ / "out" / "report" / "runs.csv");
  EXPECT_NE(runs.find(ci.runs[0].id), std::string::npos);
  // Δ median, p95, rmse and coverage of a run against itself.
  EXPECT_NE(runs.find(",+0.000,+0.000,+0.000,+0.000\n"), std::string::npos)
      << runs;
  // A scenario found beside it (reports/baseline/outdoor/results.json).
  ScenarioResult outdoor = ReadScenarioResult(old / "outdoor" / "results.json");
  const ReportOutput out = WriteReport(outdoor, dir_ / "out", options);
  EXPECT_NE(ReadFile(out.md).find((old / "outdoor" / "results.json").string()),
            std::string::npos);
  EXPECT_NE(ReadFile(dir_ / "out" / "report" / "runs.csv")
                .find(",+0.000,+0.000,+0.000,+0.000\n"),
            std::string::npos);
}

// A failed run's error text with commas and quotes stays in its cell.
TEST_F(ReportTest, RunsCsvKeepsAnErrorWithACommaInItsCell) {
  RunResult& failed = results_.runs[1];
  failed.status = RunStatus::kFailed;
  failed.error = "vl-localize failed (exit 1), see \"a,b\".log";
  failed.errors.reset();
  Render();
  const CsvTable runs = ReadCsv(dir_ / "out" / "report" / "runs.csv");
  ASSERT_EQ(runs.size(), static_cast<int>(results_.runs.size()));
  const int status = runs.Column("status");
  const int median = runs.Column("median m");
  ASSERT_GE(status, 0);
  EXPECT_EQ(runs.Text(runs.rows()[1], status), "failed: " + failed.error);
  EXPECT_EQ(runs.Text(runs.rows()[1], median), "");
  EXPECT_EQ(runs.Text(runs.rows()[0], status), "ok");
  EXPECT_EQ(runs.Text(runs.rows()[2], runs.Column("run")), results_.runs[2].id);
}

}  // namespace
}  // namespace vl
