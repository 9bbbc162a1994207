#include "evaluation/report/report.h"

#include <regex>

#include "tests/evaluation/report/report_fixture.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

using ReportTest = testing::ReportFixture;

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto p = text.find(needle); p != std::string::npos;
       p = text.find(needle, p + 1)) {
    ++n;
  }
  return n;
}

TEST(ReportOptionsTest, DefaultsAreValid) {
  EXPECT_NO_THROW(ReportOptions().Check());
}

TEST_F(ReportTest, WritesSelfContainedHtmlAndMarkdown) {
  const ReportOutput out = Render();
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
  // Per query (2): CDF, trajectory, over time; then points kept,
  // observations per point, model size vs accuracy.
  EXPECT_EQ(out.figures, 9);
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
  EXPECT_EQ(Count(md, "](report/"),
            out.figures + Count(md, "Numbers: [report/"));
  for (const auto& entry : fs::directory_iterator(dir_ / "out" / "report")) {
    EXPECT_GT(fs::file_size(entry.path()), 0u) << entry.path();
  }
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report" / "runs.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report" / "timing.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report" / "storage.csv"));
}

TEST_F(ReportTest, PeerColumnsAndCdfSeriesBesideVl) {
  for (auto& run : results_["runs"]) {
    run["time_per_frame_ms"] = 12.5;
    run["peer"] = {{"peer", "colmap"},
                   {"status", "ok"},
                   {"position_error_m", {{"median", 0.375}, {"p95", 0.5}}},
                   {"coverage", 0.625},
                   {"time_per_frame_ms", 1250.0},
                   {"errors_csv", run["errors_csv"]}};
    run["peer_ratio"] = {{"median", 0.5}, {"time_per_frame", 0.01}};
  }
  const ReportOutput out = Render();
  const std::string md = ReadFile(out.md);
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
  for (auto& run : results_["runs"]) run.erase("errors_csv");
  ReportOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  const ReportOutput out = WriteReport(results_, dir_ / "out", options);
  EXPECT_EQ(out.figures, 0);
  EXPECT_FALSE(out.warnings.empty());
  EXPECT_TRUE(fs::exists(out.html));
  EXPECT_NE(ReadFile(out.html).find("Warnings"), std::string::npos);
}

}  // namespace
}  // namespace vl
