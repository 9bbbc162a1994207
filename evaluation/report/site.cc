#include "evaluation/report/site.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <string>

#include "evaluation/report/document.h"
#include "evaluation/results/metric_table.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

struct Published {
  fs::path dir;  // Relative to the site.
  ScenarioResult results;
};

// "<YYYY-MM-DDThhmmssZ>_<commit>": sorts by date; names the report's folder.
std::string FolderName(const ScenarioResult& r) {
  const Provenance p = r.provenance.value_or(Provenance{});
  std::string date = p.date.empty() ? "undated" : p.date;
  date.erase(std::remove(date.begin(), date.end(), ':'), date.end());
  const std::string commit = p.commit.empty() ? "nocommit" : p.commit;
  return date + "_" + commit.substr(0, 8);
}

void CopyReport(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const char* file : {"results.json", "report.html", "report.md"}) {
    if (fs::exists(from / file)) {
      fs::copy_file(from / file, to / file,
                    fs::copy_options::overwrite_existing);
    }
  }
  if (fs::is_directory(from / "report")) {
    fs::copy(
        from / "report", to / "report",
        fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
}

// Every report already in the site: SITE/<scenario>/<folder>/results.json.
std::vector<Published> ScanSite(const fs::path& site) {
  std::vector<Published> found;
  for (const auto& scenario : fs::directory_iterator(site)) {
    if (!scenario.is_directory()) continue;
    for (const auto& report : fs::directory_iterator(scenario.path())) {
      const fs::path results = report.path() / "results.json";
      if (!fs::exists(results)) continue;
      found.push_back(
          {fs::relative(report.path(), site), ReadScenarioResult(results)});
    }
  }
  // Newest first.
  std::sort(found.begin(), found.end(),
            [](const Published& a, const Published& b) {
              return a.dir.filename() > b.dir.filename();
            });
  return found;
}

// The key figures of one report: (dataset/query, metric key) -> the median
// over its ok runs.
std::map<std::pair<std::string, std::string>, double> KeyFigures(
    const ScenarioResult& results, const MetricTable& table) {
  std::map<std::pair<std::string, std::string>, std::vector<double>> values;
  for (const RunResult& run : results.runs) {
    if (!run.ok()) continue;
    for (const MetricDefinition& m : table) {
      if (!m.delta) continue;
      if (const auto v = m.value(run)) {
        values[{run.dataset + "/" + run.query, m.key}].push_back(*v);
      }
    }
  }
  std::map<std::pair<std::string, std::string>, double> figures;
  for (const auto& [key, v] : values) figures[key] = Percentile(v, 0.5);
  return figures;
}

// One scenario's reports (newest first) and its trend table; writes its
// trend.csv.
std::string ScenarioSection(const std::string& scenario,
                            const std::vector<const Published*>& reports,
                            const fs::path& site) {
  const MetricTable table =
      RunMetricTable(ScoringOptions(reports.front()->results));
  std::vector<std::map<std::pair<std::string, std::string>, double>> figures;
  std::vector<std::pair<std::string, std::string>> columns;
  for (const Published* p : reports) {
    figures.push_back(KeyFigures(p->results, table));
    for (const auto& [key, v] : figures.back()) {
      if (std::find(columns.begin(), columns.end(), key) == columns.end()) {
        columns.push_back(key);
      }
    }
  }
  std::sort(columns.begin(), columns.end());
  CsvWriter csv({"date", "commit", "machine", "group", "figure", "value"});
  std::ostringstream html;
  html << "<h2>" << HtmlEscape(scenario) << "</h2>\n<table><tr><th>date</th>"
       << "<th>commit</th><th>machine</th><th>runs</th>";
  for (const auto& [group, key] : columns) {
    html << "<th>" << HtmlEscape(group) << "<br>" << HtmlEscape(key) << "</th>";
  }
  html << "<th>report</th></tr>\n";
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const ScenarioResult& r = reports[i]->results;
    const Provenance p = r.provenance.value_or(Provenance{});
    const auto ok =
        std::count_if(r.runs.begin(), r.runs.end(),
                      [](const RunResult& run) { return run.ok(); });
    html << "<tr><td>" << HtmlEscape(p.date) << "</td><td><code>"
         << HtmlEscape(p.commit.substr(0, 12)) << "</code></td><td>"
         << HtmlEscape(p.machine) << "</td><td>" << ok << "/" << r.runs.size()
         << "</td>";
    for (const auto& column : columns) {
      const auto it = figures[i].find(column);
      const MetricDefinition* m = FindMetric(table, column.second);
      html << "<td>";
      if (it != figures[i].end()) {
        html << FormatNumber(it->second, m ? m->digits : 3);
        csv.AddRow({p.date, p.commit, p.machine, column.first, column.second,
                    FormatNumber(it->second, 9)});
      }
      html << "</td>";
    }
    const std::string link = (reports[i]->dir / "report.html").generic_string();
    html << "<td><a href=\"" << HtmlEscape(link) << "\">report</a></td></tr>\n";
  }
  html << "</table>\n<p>Key figures: the median over each report's runs of "
          "a dataset and query; numbers in <a href=\""
       << HtmlEscape(scenario) << "/trend.csv\">trend.csv</a>.</p>\n";
  csv.Write(site / scenario / "trend.csv");
  return html.str();
}

}  // namespace

SiteOutput PublishSite(const std::vector<fs::path>& report_dirs,
                       const fs::path& site_dir) {
  SiteOutput out;
  EnsureWritableDirectory(site_dir);
  for (const fs::path& dir : report_dirs) {
    const ScenarioResult r = ReadScenarioResult(dir / "results.json");
    CopyReport(dir, site_dir / r.scenario / FolderName(r));
  }
  const std::vector<Published> published = ScanSite(site_dir);
  std::map<std::string, std::vector<const Published*>> by_scenario;
  for (const Published& p : published) {
    by_scenario[p.results.scenario].push_back(&p);
  }
  std::ostringstream html;
  html << "<!doctype html>\n<html><head><meta charset=\"utf-8\">"
          "<title>vl-bench reports</title><style>body{font-family:sans-serif;"
          "margin:2em}table{border-collapse:collapse}td,th{border:1px solid "
          "#ccc;padding:2px 6px;text-align:right}</style></head><body>\n"
          "<h1>vl-bench reports</h1>\n";
  for (const auto& [scenario, reports] : by_scenario) {
    html << ScenarioSection(scenario, reports, site_dir);
  }
  html << "</body></html>\n";
  out.index = site_dir / "index.html";
  WriteFileAtomic(out.index, html.str());
  out.reports = static_cast<int>(published.size());
  return out;
}

}  // namespace vl
