#include "evaluation/report/tables.h"

#include <set>

namespace vl {
namespace {

using Figure = std::optional<double>;

Figure Megabytes(Figure bytes) {
  if (!bytes) return std::nullopt;
  return *bytes / 1e6;
}

template <typename T>
Figure Optional(const std::optional<T>& v) {
  if (!v) return std::nullopt;
  return static_cast<double>(*v);
}

std::string StatusText(RunStatus status, const std::string& error) {
  return status == RunStatus::kOk ? "ok" : "failed: " + error;
}

Figure Median(const std::optional<ErrorSummary>& e) {
  if (!e) return std::nullopt;
  return e->position_m.median;
}
Figure P95(const std::optional<ErrorSummary>& e) {
  if (!e) return std::nullopt;
  return e->position_m.p95;
}
Figure Coverage(const std::optional<ErrorSummary>& e) {
  if (!e) return std::nullopt;
  return e->coverage;
}

Figure FramesWithoutPose(const RunResult* run) {
  if (!run || !run->timing) return std::nullopt;
  return run->timing->frames - run->timing->frames_with_pose;
}

// A field of the run's timing (nullopt without a run or timing).
Figure TimingOf(const RunResult* run, double TimingSummary::*field) {
  if (!run || !run->timing) return std::nullopt;
  return (*run->timing).*field;
}

Figure Stage(const RunResult& run, const std::string& stage,
             double StageTiming::*field) {
  const auto it = run.timing->stages.find(stage);
  if (it == run.timing->stages.end()) return std::nullopt;
  return it->second.*field;
}

// The metric table's entries a method is shown beside vl with.
std::vector<const MetricDefinition*> MethodMetrics(const MetricTable& metrics) {
  std::vector<const MetricDefinition*> shown;
  for (const MetricDefinition& m : metrics) {
    if (m.key == "median_m" || m.key == "p95_m" || m.key == "coverage" ||
        m.key.rfind("bin_", 0) == 0 || m.key == "rpe_m_per_m" ||
        m.key == "jitter_median_m") {
      shown.push_back(&m);
    }
  }
  return shown;
}

// "1", or with repeats "seed 1 of 3; medians 0.075 / 0.090 / 0.195 m, p95
// 0.153 / 0.346 / 17.1 m" (by seed; "failed" for a failed run).
std::string PeerRunsText(const PeerResult& peer) {
  if (peer.repeats.empty()) return "1";
  std::string medians, p95s;
  for (const PeerRepeat& r : peer.repeats) {
    const std::string sep = medians.empty() ? "" : " / ";
    const bool ok = r.status == RunStatus::kOk;
    medians += sep + (ok ? FormatNumber(r.median_m) : "failed");
    p95s += sep + (ok ? FormatNumber(r.p95_m) : "failed");
  }
  return "seed " + std::to_string(peer.seed) + " of " +
         std::to_string(peer.repeats.size()) + "; medians " + medians +
         " m, p95 " + p95s + " m";
}

}  // namespace

ReportTable RunsTable(const ScenarioResult& results, const Baseline& baseline,
                      const MetricTable& metrics) {
  ReportTable t;
  t.header = {"run", "status"};
  for (const MetricDefinition& m : metrics) {
    if (m.summary) t.header.push_back(m.label);
  }
  for (const MetricDefinition& m : metrics) {
    if (m.summary && m.delta) t.header.push_back("Δ " + m.label);
  }
  for (const RunResult& run : results.runs) {
    const RunResult* base = baseline.Find(run.id);
    std::vector<std::string> row = {run.id, StatusText(run.status, run.error)};
    for (const MetricDefinition& m : metrics) {
      if (m.summary) row.push_back(FormatNumber(m.value(run), m.digits));
    }
    for (const MetricDefinition& m : metrics) {
      if (!m.summary || !m.delta) continue;
      row.push_back(FormatDelta(
          m.value(run), base ? m.value(*base) : std::nullopt, m.digits));
    }
    t.rows.push_back(row);
  }
  return t;
}

ReportTable PeerTable(const ScenarioResult& results,
                      const MetricTable& metrics) {
  const MetricDefinition& median = *FindMetric(metrics, "peer_median_ratio");
  const MetricDefinition& time = *FindMetric(metrics, "peer_time_ratio");
  ReportTable t;
  t.header = {"run",           "peer",        "vl median m",   "peer median m",
              median.label,    "vl p95 m",    "peer p95 m",    "vl coverage",
              "peer coverage", "vl ms/frame", "peer ms/frame", time.label,
              "peer status",   "peer runs"};
  for (const RunResult& run : results.runs) {
    if (!run.peer) continue;
    const PeerResult& peer = *run.peer;
    t.rows.push_back({run.id, peer.peer, FormatNumber(Median(run.errors)),
                      FormatNumber(Median(peer.errors)),
                      FormatNumber(median.value(run), median.digits),
                      FormatNumber(P95(run.errors)),
                      FormatNumber(P95(peer.errors)),
                      FormatNumber(Coverage(run.errors)),
                      FormatNumber(Coverage(peer.errors)),
                      FormatNumber(run.time_per_frame_ms, 1),
                      FormatNumber(peer.time_per_frame_ms, 1),
                      FormatNumber(time.value(run), time.digits),
                      StatusText(peer.status, peer.error), PeerRunsText(peer)});
  }
  return t;
}

ReportTable MethodsTable(const ScenarioResult& results,
                         const MetricTable& metrics) {
  const std::vector<const MetricDefinition*> shown = MethodMetrics(metrics);
  ReportTable t;
  t.header = {"run", "method"};
  for (const MetricDefinition* m : shown) {
    t.header.push_back("vl " + m->label);
    t.header.push_back("method " + m->label);
  }
  t.header.insert(t.header.end(),
                  {"median ratio", "coverage ratio", "method status"});
  for (const RunResult& run : results.runs) {
    for (const MethodResult& method : run.methods) {
      // The method's figures through the same metric table entries as vl's.
      RunResult as_run;
      as_run.errors = method.errors;
      std::vector<std::string> row = {run.id, method.name};
      for (const MetricDefinition* m : shown) {
        row.push_back(FormatNumber(m->value(run), m->digits));
        row.push_back(FormatNumber(m->value(as_run), m->digits));
      }
      row.push_back(FormatNumber(method.median_ratio, 2));
      row.push_back(FormatNumber(method.coverage_ratio, 2));
      row.push_back(StatusText(method.status, method.error));
      t.rows.push_back(row);
    }
  }
  return t;
}

ReportTable TimingTable(const ScenarioResult& results,
                        const Baseline& baseline) {
  std::set<std::string> stages;
  for (const RunResult& run : results.runs) {
    if (!run.timing) continue;
    for (const auto& [stage, s] : run.timing->stages) stages.insert(stage);
  }
  ReportTable t;
  t.header = {"run",
              "cores",
              "mode",
              "frames",
              "frames without pose",
              "poses/s",
              "latency median ms",
              "latency p95 ms"};
  for (const std::string& s : stages) {
    t.header.push_back(s + " median ms");
    t.header.push_back(s + " p95 ms");
  }
  t.header.insert(t.header.end(), {"Δ poses/s", "Δ frames without pose",
                                   "Δ latency median ms"});
  for (const RunResult& run : results.runs) {
    if (!run.timing) continue;
    const TimingSummary& timing = *run.timing;
    std::vector<std::string> row = {run.id,
                                    std::to_string(run.settings.cores),
                                    run.settings.mode,
                                    FormatNumber(timing.frames, 0),
                                    FormatNumber(FramesWithoutPose(&run), 0),
                                    FormatNumber(timing.poses_per_s, 2),
                                    FormatNumber(timing.latency_median_ms, 1),
                                    FormatNumber(timing.latency_p95_ms, 1)};
    for (const std::string& s : stages) {
      row.push_back(FormatNumber(Stage(run, s, &StageTiming::median_ms), 2));
      row.push_back(FormatNumber(Stage(run, s, &StageTiming::p95_ms), 2));
    }
    const RunResult* base = baseline.Find(run.id);
    row.push_back(FormatDelta(timing.poses_per_s,
                              TimingOf(base, &TimingSummary::poses_per_s), 2));
    row.push_back(
        FormatDelta(FramesWithoutPose(&run), FramesWithoutPose(base), 0));
    row.push_back(FormatDelta(timing.latency_median_ms,
                              TimingOf(base, &TimingSummary::latency_median_ms),
                              1));
    t.rows.push_back(row);
  }
  return t;
}

BuildsByDataset CollectBuilds(const std::vector<const RunResult*>& runs) {
  BuildsByDataset builds;
  for (const RunResult* run : runs) {
    if (!run->build) continue;
    const Compression& c = run->settings.compression;
    builds[run->dataset][{c.min_frames, c.descriptors}] = *run->build;
  }
  return builds;
}

ReportTable ModelStatisticsTable(const BuildsByDataset& builds,
                                 const BuildsByDataset& baseline) {
  ReportTable t;
  t.header = {
      "dataset",         "min_frames", "descriptor mode",   "points",
      "descriptors",     "model MB",   "registered_frames", "selected_frames",
      "alignment rms m", "Δ points",   "Δ model MB"};
  for (const auto& [dataset, by_setting] : builds) {
    for (const auto& [setting, b] : by_setting) {
      const BuildSummary* base = nullptr;
      if (const auto d = baseline.find(dataset); d != baseline.end()) {
        if (const auto it = d->second.find(setting); it != d->second.end()) {
          base = &it->second;
        }
      }
      const BuildSummary none;
      const BuildSummary& bb = base ? *base : none;
      t.rows.push_back(
          {dataset, std::to_string(setting.first), setting.second,
           FormatNumber(b.points, 0), FormatNumber(b.descriptors, 0),
           FormatNumber(Megabytes(b.model_bytes)),
           FormatNumber(b.registered_frames, 0),
           FormatNumber(b.selected_frames, 0), FormatNumber(b.alignment_rms_m),
           FormatDelta(b.points, bb.points, 0),
           FormatDelta(Megabytes(b.model_bytes), Megabytes(bb.model_bytes))});
    }
  }
  return t;
}

std::vector<const RunResult*> StorageRuns(const ScenarioResult& results) {
  std::vector<const RunResult*> runs;
  std::set<std::string> seen;
  for (const RunResult& run : results.runs) {
    if (!run.ok()) continue;
    if (seen.insert(run.dataset + "/" + run.query + "/" +
                    CompressionName(run.settings.compression))
            .second) {
      runs.push_back(&run);
    }
  }
  return runs;
}

ReportTable StorageTable(const std::vector<const RunResult*>& runs,
                         const Baseline& baseline) {
  ReportTable t;
  t.header = {"dataset",     "query",    "compression",       "points",
              "descriptors", "model MB", "median m",          "p95 m",
              "coverage",    "Δ points", "baseline model MB", "Δ model MB",
              "Δ median m"};
  for (const RunResult* run : runs) {
    const RunResult* base = baseline.Find(run->id);
    const auto points = [](const RunResult* r) -> Figure {
      return r && r->build ? r->build->points : std::nullopt;
    };
    const Figure bytes = Megabytes(Optional(run->model_bytes));
    const Figure base_bytes =
        base ? Megabytes(Optional(base->model_bytes)) : std::nullopt;
    t.rows.push_back(
        {run->dataset, run->query, CompressionName(run->settings.compression),
         FormatNumber(points(run), 0),
         FormatNumber(run->build ? run->build->descriptors : std::nullopt, 0),
         FormatNumber(bytes), FormatNumber(Median(run->errors)),
         FormatNumber(P95(run->errors)), FormatNumber(Coverage(run->errors)),
         FormatDelta(points(run), points(base), 0), FormatNumber(base_bytes),
         FormatDelta(bytes, base_bytes),
         FormatDelta(Median(run->errors),
                     base ? Median(base->errors) : std::nullopt)});
  }
  return t;
}

}  // namespace vl
