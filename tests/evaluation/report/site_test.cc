#include "evaluation/report/site.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "evaluation/report/document.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

// A vl-bench output folder of scenario ci at `commit` and `date` whose
// same-day runs have median errors `medians`.
fs::path Output(const fs::path& dir, const std::string& commit,
                const std::string& date, std::vector<double> medians) {
  fs::create_directories(dir);
  ScenarioResult r;
  r.scenario = "ci";
  r.provenance = Provenance{commit, date, "box (2 cpus)"};
  for (std::size_t i = 0; i < medians.size(); ++i) {
    RunResult run;
    run.id = "run" + std::to_string(i);
    run.dataset = "street";
    run.query = "same-day";
    run.status = RunStatus::kOk;
    ErrorSummary e;
    e.position_m.median = medians[i];
    e.coverage = 1.0;
    run.errors = e;
    r.runs.push_back(run);
  }
  WriteScenarioResult(dir / "results.json", r);
  WriteFileAtomic(dir / "report.html", "<html>" + commit + "</html>");
  return dir;
}

TEST(SiteTest, TwoCommitsMakeAnIndexWithTheirTrend) {
  const fs::path dir = fs::temp_directory_path() / "vl_site_test";
  fs::remove_all(dir);
  const fs::path a =
      Output(dir / "a", "aaaaaaaa11", "2026-01-01T10:00:00Z", {0.1, 0.3, 0.2});
  const fs::path b =
      Output(dir / "b", "bbbbbbbb22", "2026-01-02T10:00:00Z", {0.15});
  const SiteOutput site = PublishSite({a, b}, dir / "site");
  EXPECT_EQ(site.reports, 2);
  const std::string index = ReadFile(site.index);
  EXPECT_NE(index.find("aaaaaaaa11"), std::string::npos);
  EXPECT_NE(index.find("bbbbbbbb22"), std::string::npos);
  // Newest first.
  EXPECT_LT(index.find("bbbbbbbb22"), index.find("aaaaaaaa11"));
  EXPECT_TRUE(fs::exists(dir / "site" / "ci" / "2026-01-01T100000Z_aaaaaaaa" /
                         "report.html"));
  EXPECT_NE(index.find("ci/2026-01-02T100000Z_bbbbbbbb/report.html"),
            std::string::npos);
  const CsvTable trend = ReadCsv(dir / "site" / "ci" / "trend.csv");
  std::vector<double> medians;
  for (const CsvRow& row : trend.rows()) {
    if (trend.Text(row, trend.Column("figure")) == "median_m") {
      medians.push_back(trend.Number(row, trend.Column("value")));
    }
  }
  // The median of each report's runs, newest first.
  ASSERT_EQ(medians.size(), 2u);
  EXPECT_DOUBLE_EQ(medians[0], 0.15);
  EXPECT_DOUBLE_EQ(medians[1], 0.2);
  // Publishing another report adds to the site.
  const fs::path c =
      Output(dir / "c", "cccccccc33", "2026-01-03T10:00:00Z", {0.12});
  EXPECT_EQ(PublishSite({c}, dir / "site").reports, 3);
  EXPECT_THROW(PublishSite({dir / "none"}, dir / "site"), FileError);
  fs::remove_all(dir);
}

TEST(SiteTest, HtmlEscape) {
  EXPECT_EQ(HtmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
}

}  // namespace
}  // namespace vl
