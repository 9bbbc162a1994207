#include "evaluation/report/feasibility.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <tuple>

#include "evaluation/report/plotter.h"
#include "localizer/base/error.h"

namespace vl {
namespace {

// The reference work's estimate of a phone: 4 poses per second at about
// 10x slower than a server core.
constexpr double kReferenceSlowdown = 10.0;
constexpr double kReferencePosesPerS = 4.0;

const MetricDefinition& Metric(const MetricTable& metrics,
                               const std::string& key) {
  const MetricDefinition* m = FindMetric(metrics, key);
  if (m == nullptr) throw Error("report: no metric " + key);
  return *m;
}

// Sort key: dataset, query, compression, cores descending, publish,
// slowdown.
auto Order(const FeasibilitySetting& s) {
  return std::make_tuple(s.dataset, s.query, s.settings.compression.min_frames,
                         s.settings.compression.descriptors, -s.settings.cores,
                         s.settings.publish, s.settings.slowdown);
}

// The data file of one line of one panel: slowdown, median, min, max.
std::string LineData(const std::vector<const FeasibilitySetting*>& settings,
                     const MetricDefinition& metric) {
  std::ostringstream out;
  out << "# slowdown median min max (" << metric.key << ")\n";
  for (const FeasibilitySetting* s : settings) {
    if (const std::optional<Spread> v = SpreadOf(metric, s->repeats)) {
      out << s->settings.slowdown << ' ' << v->median << ' ' << v->min << ' '
          << v->max << '\n';
    }
  }
  return out.str();
}

}  // namespace

std::string FeasibilitySetting::Line() const {
  std::string line = CompressionName(settings.compression) + " c" +
                     std::to_string(settings.cores);
  if (!settings.publish.empty()) line += " " + settings.publish;
  return line;
}

std::vector<FeasibilitySetting> FeasibilitySettings(
    const ScenarioResult& results) {
  std::vector<const RunResult*> runs;
  for (const RunResult& run : results.runs) {
    if (run.ok() && run.settings.mode == "realtime") runs.push_back(&run);
  }
  std::vector<FeasibilitySetting> settings;
  for (const std::vector<const RunResult*>& group : RepeatGroups(runs)) {
    const RunResult& first = *group.front();
    settings.push_back({first.dataset, first.query, first.settings, group});
  }
  std::stable_sort(
      settings.begin(), settings.end(),
      [](const FeasibilitySetting& a, const FeasibilitySetting& b) {
        return Order(a) < Order(b);
      });
  return settings;
}

const std::vector<std::string>& FeasibilityFigures() {
  static const std::vector<std::string> kFigures = {
      "live_median_m", "live_p95_m", "availability",     "device_poses_per_s",
      "age_median_ms", "median_m",   "late_matches_lost"};
  return kFigures;
}

ReportTable FeasibilityTable(const std::vector<FeasibilitySetting>& settings,
                             const MetricTable& metrics) {
  ReportTable t;
  t.header = {"dataset", "query",    "compression", "cores",
              "publish", "slowdown", "repeats"};
  for (const std::string& key : FeasibilityFigures()) {
    const std::string& label = Metric(metrics, key).label;
    t.header.insert(t.header.end(), {label, label + " min", label + " max"});
  }
  for (const FeasibilitySetting& s : settings) {
    std::vector<std::string> row = {s.dataset,
                                    s.query,
                                    CompressionName(s.settings.compression),
                                    std::to_string(s.settings.cores),
                                    s.settings.publish,
                                    FormatThreshold(s.settings.slowdown),
                                    std::to_string(s.repeats.size())};
    for (const std::string& key : FeasibilityFigures()) {
      const MetricDefinition& m = Metric(metrics, key);
      const std::optional<Spread> v = SpreadOf(m, s.repeats);
      for (double Spread::*part :
           {&Spread::median, &Spread::min, &Spread::max}) {
        row.push_back(FormatNumber(
            v ? std::optional<double>((*v).*part) : std::nullopt, m.digits));
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void FeasibilityFigure(ReportCanvas* canvas, const std::string& name,
                       const std::string& group,
                       const std::vector<const FeasibilitySetting*>& settings,
                       const MetricTable& metrics) {
  std::map<std::string, std::vector<const FeasibilitySetting*>> lines;
  for (const FeasibilitySetting* s : settings) lines[s->Line()].push_back(s);
  // Per panel: the figure it draws and its y label.
  const std::vector<std::pair<std::string, std::string>> panels = {
      {"live_median_m", "live median error (m)"},
      {"live_p95_m", "live p95 error (m)"},
      {"availability", "availability (fraction of times)"},
      {"device_poses_per_s", "poses per device second"}};
  std::ostringstream script;
  script << "set multiplot layout 2,2 title "
         << GnuplotQuote("Feasibility: " + group)
         << " noenhanced\nset xlabel 'device slowdown'\nset logscale x\n"
            "set grid\nset key top right noenhanced font ',8'\n"
            "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const MetricDefinition& metric = Metric(metrics, panels[p].first);
    script << "set ylabel " << GnuplotQuote(panels[p].second) << "\nplot ";
    int line = 0;
    for (const auto& [label, members] : lines) {
      const std::filesystem::path data = canvas->plotter().WriteData(
          name + "_" + std::to_string(p) + "_" + std::to_string(line) + ".dat",
          LineData(members, metric));
      script << (line ? ", " : "") << GnuplotQuote(data.string())
             << " using 1:2:3:4 with yerrorlines lw 2 lc " << line + 1
             << " title " << GnuplotQuote(label);
      ++line;
    }
    if (metric.key == "device_poses_per_s") {
      script << ", '-' using 1:2 with points pt 7 ps 2 lc rgb 'black' title "
                "'reference estimate (4/s at 10x)'\n"
             << kReferenceSlowdown << ' ' << kReferencePosesPerS << "\ne";
    }
    script << '\n';
  }
  script << "unset multiplot\n";
  canvas->AddPlot(name, "Feasibility, " + group, script.str());
}

}  // namespace vl
