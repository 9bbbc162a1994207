// The per-run pages and the group figures of the report, each checked
// against the run's own data: gnuplot draws every figure without a warning
// (canvas warnings include gnuplot's) and each figure's CSV holds the numbers
// the run's errors and diagnostics give.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "evaluation/report/document.h"
#include "localizer/base/csv.h"
#include "tests/evaluation/report/report_fixture.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

using FiguresTest = testing::ReportFixture;

using testing::Count;

// The assets whose names start with `prefix` and end with ".csv".
std::vector<fs::path> Csvs(const fs::path& assets, const std::string& prefix) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(assets)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".csv") {
      found.push_back(entry.path());
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

TEST_F(FiguresTest, EveryRunHasItsOwnSelfContainedPage) {
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const std::string main = ReadFile(out.html);
  int runs = 0;
  for (const RunResult& run : results_.runs) {
    SCOPED_TRACE(run.id);
    const fs::path page = dir_ / "out" / "report" / "runs" / (run.id + ".html");
    ASSERT_TRUE(fs::exists(page));
    const std::string html = ReadFile(page);
    // Trajectory, height, error over time, latency histogram: embedded.
    EXPECT_EQ(Count(html, "src=\"data:image/png;base64,iVBORw0KGgo"), 4);
    EXPECT_NE(html.find("Height over time"), std::string::npos);
    EXPECT_NE(html.find("Latency histogram"), std::string::npos);
    EXPECT_NE(main.find("href=\"report/runs/" + run.id + ".html\""),
              std::string::npos);
    ++runs;
  }
  EXPECT_EQ(out.run_figures, 4 * runs);
  // The main page keeps only the group figures: none of a single run's.
  EXPECT_EQ(main.find("Height over time"), std::string::npos);
}

TEST_F(FiguresTest, RecallCurvesHoldEachRunsFractionsWithinItsThresholds) {
  Render();
  const std::vector<fs::path> csvs = Csvs(dir_ / "out" / "report", "recall_");
  ASSERT_EQ(csvs.size(), 2u);  // One per query.
  int checked = 0;
  for (const fs::path& path : csvs) {
    const CsvTable recall = ReadCsv(path);
    const std::vector<double>& thresholds = recall.Values("threshold_m");
    EXPECT_DOUBLE_EQ(thresholds.front(), 0.01);
    EXPECT_DOUBLE_EQ(thresholds.back(), 10.0);
    for (const RunResult& run : results_.runs) {
      if (!recall.Has(run.id)) continue;
      const std::vector<double>& fraction = recall.Values(run.id);
      EXPECT_TRUE(std::is_sorted(fraction.begin(), fraction.end()));
      ASSERT_FALSE(run.errors->within.empty());
      for (const ThresholdFraction& w : run.errors->within) {
        const auto at =
            std::find(thresholds.begin(), thresholds.end(), w.threshold_m);
        ASSERT_NE(at, thresholds.end()) << w.threshold_m;
        EXPECT_NEAR(fraction[at - thresholds.begin()], w.fraction, 1e-9)
            << run.id << " within " << w.threshold_m;
        ++checked;
      }
      // Every frame is within 10 m: the curve ends at the coverage.
      EXPECT_NEAR(fraction.back(), run.errors->coverage, 1e-9);
    }
  }
  EXPECT_GT(checked, 0);
}

TEST_F(FiguresTest, RotationCdfTableMatchesTheRunsSummaries) {
  Render();
  const fs::path assets = dir_ / "out" / "report";
  std::map<std::string, const RunResult*> by_id;
  for (const RunResult& run : results_.runs) by_id[run.id] = &run;
  int rows = 0;
  for (const fs::path& path : Csvs(assets, "rotation_cdf_")) {
    const CsvTable t = ReadCsv(path);
    for (const CsvRow& row : t.rows()) {
      const RunResult& run = *by_id.at(t.Text(row, t.Column("run")));
      // The fake localizer rotates every pose 1 degree.
      EXPECT_NEAR(t.Number(row, t.Column("median deg")), 1.0, 0.01);
      EXPECT_EQ(t.Text(row, t.Column("median deg")),
                FormatNumber(run.errors->rotation_deg.median, 2));
      EXPECT_EQ(t.Number(row, t.Column("frames")), run.errors->matched_frames);
      ++rows;
    }
  }
  EXPECT_EQ(rows, static_cast<int>(results_.runs.size()));
}

TEST_F(FiguresTest, SettingsBoxMedianIsTheRunsMedian) {
  Render();
  std::vector<fs::path> csvs = Csvs(dir_ / "out" / "report", "settings_box_");
  ASSERT_EQ(csvs.size(), 2u);
  // The first query's runs, in run order, are the first box table's rows.
  // Named by the figures drawn before: the first query's is numbered lower.
  std::sort(csvs.begin(), csvs.end(), [](const fs::path& a, const fs::path& b) {
    const auto n = [](const fs::path& p) {
      return std::stoi(p.stem().string().substr(13));
    };
    return n(a) < n(b);
  });
  const CsvTable t = ReadCsv(csvs.front());
  std::vector<const RunResult*> first;
  for (const RunResult& run : results_.runs) {
    if (run.query == results_.runs.front().query) first.push_back(&run);
  }
  ASSERT_EQ(t.size(), static_cast<int>(first.size()));
  for (int i = 0; i < t.size(); ++i) {
    const CsvRow& row = t.rows()[i];
    EXPECT_EQ(t.Text(row, t.Column("setting")),
              SettingLabel(first[i]->settings));
    EXPECT_EQ(t.Text(row, t.Column("median m")),
              FormatNumber(first[i]->errors->position_m.median));
    EXPECT_EQ(t.Number(row, t.Column("frames")),
              first[i]->errors->matched_frames);
  }
}

// Errors rising by `step` m a frame over 20 frames, along x = y.
std::string RampErrors(double step) {
  std::string csv =
      "t,gt_x,gt_y,gt_z,est_x,est_y,est_z,position_m,rotation_deg\n";
  for (int i = 0; i < 20; ++i) {
    const std::string y = std::to_string(i);
    csv += y + "," + y + "," + y + ",0," + y + "," + y + ",0," +
           std::to_string(step * i) + ",1\n";
  }
  return csv;
}

// The trajectory figure circles each method's frames above its own p95,
// vl's and the peer's, and lists them in NAME_tails.csv: vl's errors rise
// 0.05 m a frame, the peer's 0.1 m, so that above p95s of 0.875 m and 1.75 m
// each has its last two frames as tails.
TEST_F(FiguresTest, TrajectoryListsEachMethodsTailFramesAboveItsP95) {
  RunResult& run = results_.runs.front();
  testing::WriteText(dir_ / "vl_errors.csv", RampErrors(0.05));
  testing::WriteText(dir_ / "peer_errors.csv", RampErrors(0.1));
  run.files.errors_csv = dir_ / "vl_errors.csv";
  run.errors->position_m.p95 = 0.875;
  PeerResult peer;
  peer.status = RunStatus::kOk;
  peer.errors = ErrorSummary();
  peer.errors->position_m.p95 = 1.75;
  peer.files.errors_csv = dir_ / "peer_errors.csv";
  run.peer = peer;
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  const fs::path assets = dir_ / "out" / "report";
  const CsvTable tails = ReadCsv(assets / (run.id + "_trajectory_tails.csv"));
  std::map<std::string, std::vector<std::string>> by_method;
  for (const CsvRow& row : tails.rows()) {
    const std::string method = tails.Text(row, tails.Column("method"));
    by_method[method].push_back(tails.Text(row, tails.Column("t")) + "@" +
                                tails.Text(row, tails.Column("p95_m")));
  }
  EXPECT_EQ(by_method["vl"],
            (std::vector<std::string>{"18@0.875", "19@0.875"}));
  EXPECT_EQ(by_method["colmap"],
            (std::vector<std::string>{"18@1.750", "19@1.750"}));
  // Both methods' tails are drawn from their own data files: a header and
  // two frames each.
  for (const char* method : {"vl", "colmap"}) {
    const std::string dat =
        ReadFile(assets / (run.id + "_trajectory_" + method + "_tails.dat"));
    EXPECT_EQ(Count(dat, "\n"), 3) << method;
  }
}

TEST_F(FiguresTest, LatencyHistogramCountsEveryFrameWithALatency) {
  Render();
  const RunResult& run = results_.runs.front();
  const CsvTable diagnostics =
      ReadCsv(dir_ / "out" / run.files.diagnostics, {.allow_short_rows = true});
  int with_latency = 0;
  for (double v : diagnostics.Values("latency_ms")) {
    with_latency += std::isfinite(v);
  }
  ASSERT_GT(with_latency, 0);
  const CsvTable hist =
      ReadCsv(dir_ / "out" / "report" / (run.id + "_latency.csv"));
  double frames = 0;
  for (double v : hist.Values("frames")) frames += v;
  EXPECT_EQ(frames, with_latency);
  // The fake latencies are 20 + 3 (n mod 7) ms: 20 to 38.
  EXPECT_EQ(hist.Values("from_ms").front(), 20.0);
  EXPECT_GT(hist.Values("to_ms").back(), 38.0);
  EXPECT_LE(hist.Values("from_ms").back(), 38.0);
}

TEST_F(FiguresTest, RunsWithoutLatenciesHaveNoHistogram) {
  for (RunResult& run : results_.runs) run.files.diagnostics.clear();
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report" /
                          (results_.runs.front().id + "_latency.csv")));
  EXPECT_EQ(out.run_figures, 3 * static_cast<int>(results_.runs.size()));
}

}  // namespace
}  // namespace vl
