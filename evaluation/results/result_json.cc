#include "evaluation/results/result_json.h"

#include <algorithm>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The number at `path` of keys under `j`, if every key is there and the
// value is a number.
std::optional<double> NumberAt(const json& j,
                               std::initializer_list<const char*> path) {
  const json* node = &j;
  for (const char* key : path) {
    if (!node->is_object()) return std::nullopt;
    const auto it = node->find(key);
    if (it == node->end()) return std::nullopt;
    node = &*it;
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

// Reads j[key] into *value when present and not null.
template <typename T>
void Read(const json& j, const char* key, T* value) {
  const auto it = j.find(key);
  if (it != j.end() && !it->is_null()) *value = it->get<T>();
}

template <typename T>
void Read(const json& j, const char* key, std::optional<T>* value) {
  const auto it = j.find(key);
  if (it != j.end() && !it->is_null()) *value = it->get<T>();
}

void Read(const json& j, const char* key, fs::path* value) {
  const auto it = j.find(key);
  if (it != j.end() && !it->is_null()) *value = it->get<std::string>();
}

template <typename T>
void Write(const std::optional<T>& value, const char* key, json* j) {
  if (value) (*j)[key] = *value;
}

void Write(const fs::path& value, const char* key, json* j) {
  if (!value.empty()) (*j)[key] = value.string();
}

json StatsJson(const SummaryStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"median", s.median},
          {"p68", s.p68},     {"p90", s.p90},   {"p95", s.p95},
          {"max", s.max},     {"rmse", s.rmse}};
}

SummaryStats StatsFromJson(const json& j) {
  SummaryStats s;
  Read(j, "count", &s.count);
  Read(j, "mean", &s.mean);
  Read(j, "median", &s.median);
  Read(j, "p68", &s.p68);
  Read(j, "p90", &s.p90);
  Read(j, "p95", &s.p95);
  Read(j, "max", &s.max);
  Read(j, "rmse", &s.rmse);
  return s;
}

json MotionJson(const MotionErrors& m) {
  return {{"rpe_m", StatsJson(m.rpe_m)},
          {"rpe_deg", StatsJson(m.rpe_deg)},
          {"rpe_m_per_m", m.rpe_m_per_m},
          {"rpe_deg_per_m", m.rpe_deg_per_m},
          {"rpe_m_per_s", m.rpe_m_per_s},
          {"rpe_deg_per_s", m.rpe_deg_per_s},
          {"jitter_m", StatsJson(m.jitter_m)},
          {"jitter_deg", StatsJson(m.jitter_deg)}};
}

MotionErrors MotionFromJson(const json& j) {
  MotionErrors m;
  m.rpe_m = StatsFromJson(j.value("rpe_m", json::object()));
  m.rpe_deg = StatsFromJson(j.value("rpe_deg", json::object()));
  Read(j, "rpe_m_per_m", &m.rpe_m_per_m);
  Read(j, "rpe_deg_per_m", &m.rpe_deg_per_m);
  Read(j, "rpe_m_per_s", &m.rpe_m_per_s);
  Read(j, "rpe_deg_per_s", &m.rpe_deg_per_s);
  m.jitter_m = StatsFromJson(j.value("jitter_m", json::object()));
  m.jitter_deg = StatsFromJson(j.value("jitter_deg", json::object()));
  return m;
}

// Adds the summary's keys to the object `j` (a run's errors sit at its top).
void WriteErrors(const ErrorSummary& e, json* j) {
  (*j)["position_error_m"] = StatsJson(e.position_m);
  (*j)["rotation_error_deg"] = StatsJson(e.rotation_deg);
  (*j)["coverage"] = e.coverage;
  (*j)["gt_frames"] = e.gt_frames;
  (*j)["matched_frames"] = e.matched_frames;
  json within = json::object();
  for (const ThresholdFraction& w : e.within) {
    within[FormatThreshold(w.threshold_m)] = w.fraction;
  }
  (*j)["within_m"] = within;
  json bins = json::array();
  for (const BinFraction& b : e.bins) {
    bins.push_back({{"position_m", b.bin.position_m},
                    {"rotation_deg", b.bin.rotation_deg},
                    {"fraction", b.fraction}});
  }
  (*j)["bins"] = bins;
  if (e.motion) (*j)["motion"] = MotionJson(*e.motion);
}

json FilesJson(const RunFiles& f) {
  json j = json::object();
  Write(f.ground_truth, "ground_truth", &j);
  Write(f.trajectory, "trajectory", &j);
  Write(f.errors_csv, "errors_csv", &j);
  Write(f.raw_errors_csv, "raw_errors_csv", &j);
  Write(f.diagnostics, "diagnostics", &j);
  Write(f.timing_file, "timing_file", &j);
  Write(f.log, "log", &j);
  Write(f.build_report, "build_report", &j);
  return j;
}

RunFiles FilesFromJson(const json& j) {
  RunFiles f;
  Read(j, "manifest", &f.manifest);
  Read(j, "ground_truth", &f.ground_truth);
  Read(j, "trajectory", &f.trajectory);
  Read(j, "errors_csv", &f.errors_csv);
  Read(j, "raw_errors_csv", &f.raw_errors_csv);
  Read(j, "diagnostics", &f.diagnostics);
  Read(j, "timing_file", &f.timing_file);
  Read(j, "log", &f.log);
  Read(j, "build_report", &f.build_report);
  return f;
}

// Timing keys at the top of a run: timing_ms, poses_per_s, latency_ms,
// frames, frames_with_pose.
void WriteTiming(const TimingSummary& t, json* j) {
  json stages = json::object();
  for (const auto& [name, s] : t.stages) {
    stages[name] = {{"count", s.count},
                    {"mean", s.mean_ms},
                    {"median", s.median_ms},
                    {"p95", s.p95_ms},
                    {"max", s.max_ms}};
  }
  (*j)["timing_ms"] = stages;
  (*j)["poses_per_s"] = t.poses_per_s;
  (*j)["latency_ms"] = {{"median", t.latency_median_ms},
                        {"p95", t.latency_p95_ms}};
  (*j)["frames"] = t.frames;
  (*j)["frames_with_pose"] = t.frames_with_pose;
  if (!t.realtime) return;
  (*j)["device_poses_per_s"] = t.device_poses_per_s;
  (*j)["frames_dropped"] = t.frames_dropped;
  (*j)["late_matches"] = {{"count", t.late_matches},
                          {"discarded", t.late_matches_discarded}};
}

std::optional<TimingSummary> TimingFromJson(const json& j) {
  if (!j.contains("timing_ms")) return std::nullopt;
  TimingSummary t;
  for (const auto& [name, s] : j.at("timing_ms").items()) {
    StageTiming& stage = t.stages[name];
    Read(s, "count", &stage.count);
    Read(s, "mean", &stage.mean_ms);
    Read(s, "median", &stage.median_ms);
    Read(s, "p95", &stage.p95_ms);
    Read(s, "max", &stage.max_ms);
  }
  Read(j, "poses_per_s", &t.poses_per_s);
  if (const auto latency = j.find("latency_ms"); latency != j.end()) {
    Read(*latency, "median", &t.latency_median_ms);
    Read(*latency, "p95", &t.latency_p95_ms);
  }
  Read(j, "frames", &t.frames);
  Read(j, "frames_with_pose", &t.frames_with_pose);
  if (const auto late = j.find("late_matches"); late != j.end()) {
    t.realtime = true;
    Read(*late, "count", &t.late_matches);
    Read(*late, "discarded", &t.late_matches_discarded);
    Read(j, "device_poses_per_s", &t.device_poses_per_s);
    Read(j, "frames_dropped", &t.frames_dropped);
  }
  return t;
}

json SettingsJson(const RunSettings& s) {
  json j = {{"min_frames", s.compression.min_frames},
            {"descriptors", s.compression.descriptors},
            {"cores", s.cores},
            {"mode", s.mode},
            {"slowdown", s.slowdown},
            {"repeat", s.repeat},
            {"frame_step", s.build.frame_step},
            {"window", s.build.window},
            {"align", s.build.align}};
  if (!s.gate.empty()) j["gate"] = s.gate;
  if (s.build.force) j["force"] = true;
  if (!s.build.priors.empty()) j["priors"] = s.build.priors;
  if (s.build.prior_sigma_m > 0.0) j["prior_sigma_m"] = s.build.prior_sigma_m;
  if (!s.build.orient.empty()) j["orient"] = s.build.orient;
  if (!s.build.gps_offset.empty()) j["gps_offset"] = s.build.gps_offset;
  if (s.build.sift_contrast > 0.0) j["sift_contrast"] = s.build.sift_contrast;
  if (s.build.ratio > 0.0) j["ratio"] = s.build.ratio;
  if (s.build.refine_intrinsics) j["refine_intrinsics"] = true;
  if (!s.publish.empty()) j["publish"] = s.publish;
  if (s.leave_one_out) j["leave_one_out"] = true;
  return j;
}

RunSettings SettingsFromJson(const json& j) {
  RunSettings s;
  Read(j, "min_frames", &s.compression.min_frames);
  Read(j, "descriptors", &s.compression.descriptors);
  Read(j, "cores", &s.cores);
  Read(j, "mode", &s.mode);
  Read(j, "gate", &s.gate);
  Read(j, "slowdown", &s.slowdown);
  Read(j, "publish", &s.publish);
  Read(j, "repeat", &s.repeat);
  Read(j, "frame_step", &s.build.frame_step);
  Read(j, "window", &s.build.window);
  Read(j, "align", &s.build.align);
  Read(j, "force", &s.build.force);
  Read(j, "priors", &s.build.priors);
  Read(j, "prior_sigma_m", &s.build.prior_sigma_m);
  Read(j, "orient", &s.build.orient);
  Read(j, "gps_offset", &s.build.gps_offset);
  Read(j, "sift_contrast", &s.build.sift_contrast);
  Read(j, "ratio", &s.build.ratio);
  Read(j, "refine_intrinsics", &s.build.refine_intrinsics);
  Read(j, "leave_one_out", &s.leave_one_out);
  return s;
}

const char* FoldStatusName(FoldStatus s) {
  switch (s) {
    case FoldStatus::kOk:
      return "ok";
    case FoldStatus::kNoPose:
      return "no_pose";
    case FoldStatus::kFailed:
      break;
  }
  return "failed";
}

FoldStatus FoldStatusFromName(const std::string& name) {
  if (name == "ok") return FoldStatus::kOk;
  if (name == "no_pose") return FoldStatus::kNoPose;
  return FoldStatus::kFailed;
}

json FoldJson(const FoldResult& f) {
  json j = {{"image", f.image},
            {"t", f.t},
            {"dir", f.dir.string()},
            {"model_hash", f.model_hash},
            {"status", FoldStatusName(f.status)}};
  if (!f.error.empty()) j["error"] = f.error;
  Write(f.wall_s, "wall_s", &j);
  Write(f.log, "log", &j);
  Write(f.registered_frames, "registered_frames", &j);
  Write(f.model_bytes, "model_bytes", &j);
  Write(f.alignment_rms_m, "alignment_rms_m", &j);
  return j;
}

FoldResult FoldFromJson(const json& j) {
  FoldResult f;
  Read(j, "image", &f.image);
  Read(j, "t", &f.t);
  Read(j, "dir", &f.dir);
  Read(j, "model_hash", &f.model_hash);
  f.status = FoldStatusFromName(j.value("status", ""));
  Read(j, "error", &f.error);
  Read(j, "wall_s", &f.wall_s);
  Read(j, "log", &f.log);
  Read(j, "registered_frames", &f.registered_frames);
  Read(j, "model_bytes", &f.model_bytes);
  Read(j, "alignment_rms_m", &f.alignment_rms_m);
  return f;
}

json PeerRatioJson(const PeerRatio& r) {
  json j = json::object();
  Write(r.median, "median", &j);
  Write(r.time_per_frame, "time_per_frame", &j);
  Write(r.coverage, "coverage", &j);
  return j;
}

PeerRatio PeerRatioFromJson(const json& j) {
  PeerRatio r;
  Read(j, "median", &r.median);
  Read(j, "time_per_frame", &r.time_per_frame);
  Read(j, "coverage", &r.coverage);
  return r;
}

RunStatus StatusFromJson(const json& j) {
  return j.value("status", "") == "ok" ? RunStatus::kOk : RunStatus::kFailed;
}

json MethodJson(const MethodResult& m) {
  json j = {{"name", m.name},
            {"status", m.status == RunStatus::kOk ? "ok" : "failed"}};
  if (!m.error.empty()) j["error"] = m.error;
  if (m.errors) WriteErrors(*m.errors, &j);
  Write(m.median_ratio, "median_ratio", &j);
  Write(m.coverage_ratio, "coverage_ratio", &j);
  j.update(FilesJson(m.files));
  return j;
}

MethodResult MethodFromJson(const json& j) {
  MethodResult m;
  Read(j, "name", &m.name);
  m.status = StatusFromJson(j);
  Read(j, "error", &m.error);
  m.errors = ErrorSummaryFromJson(j);
  Read(j, "median_ratio", &m.median_ratio);
  Read(j, "coverage_ratio", &m.coverage_ratio);
  m.files = FilesFromJson(j);
  return m;
}

// results.json "live" (docs/realtime.md): position_error_m and age_ms with
// the keys of every summary, and availability.
json LiveJson(const LiveSummary& live) {
  return {{"position_error_m", StatsJson(live.position_m)},
          {"age_ms", StatsJson(live.age_ms)},
          {"availability", live.availability}};
}

LiveSummary LiveFromJson(const json& j) {
  LiveSummary live;
  if (const auto p = j.find("position_error_m"); p != j.end()) {
    live.position_m = StatsFromJson(*p);
  }
  if (const auto a = j.find("age_ms"); a != j.end()) {
    live.age_ms = StatsFromJson(*a);
  }
  Read(j, "availability", &live.availability);
  return live;
}

// The figures of a run beyond its identity: errors, timing, build, peer,
// methods, live.
void WriteRunFigures(const RunResult& run, json* j) {
  if (run.errors) WriteErrors(*run.errors, j);
  if (run.raw) (*j)["raw"] = ToJson(*run.raw);
  if (run.timing) WriteTiming(*run.timing, j);
  if (run.live) (*j)["live"] = LiveJson(*run.live);
  if (run.build) (*j)["build"] = run.build->report;
  Write(run.model_bytes, "model_bytes", j);
  Write(run.wall_s, "wall_s", j);
  if (!run.node.empty()) (*j)["node"] = run.node;
  if (!run.cpu_model.empty()) (*j)["cpu_model"] = run.cpu_model;
  Write(run.time_per_frame_ms, "time_per_frame_ms", j);
  if (run.peer) (*j)["peer"] = ToJson(*run.peer);
  if (run.peer_ratio) (*j)["peer_ratio"] = PeerRatioJson(*run.peer_ratio);
  if (!run.methods.empty()) {
    json methods = json::array();
    for (const MethodResult& m : run.methods) methods.push_back(MethodJson(m));
    (*j)["methods"] = methods;
  }
  if (!run.folds.empty()) {
    json folds = json::array();
    for (const FoldResult& f : run.folds) folds.push_back(FoldJson(f));
    (*j)["folds"] = folds;
  }
}

void ReadRunFigures(const json& j, RunResult* run) {
  run->errors = ErrorSummaryFromJson(j);
  if (const auto raw = j.find("raw"); raw != j.end() && raw->is_object()) {
    run->raw = ErrorSummaryFromJson(*raw);
  }
  run->timing = TimingFromJson(j);
  if (const auto live = j.find("live"); live != j.end() && live->is_object()) {
    run->live = LiveFromJson(*live);
  }
  if (const auto build = j.find("build"); build != j.end()) {
    run->build = SummarizeBuild(*build);
  }
  Read(j, "model_bytes", &run->model_bytes);
  Read(j, "wall_s", &run->wall_s);
  Read(j, "node", &run->node);
  Read(j, "cpu_model", &run->cpu_model);
  Read(j, "time_per_frame_ms", &run->time_per_frame_ms);
  if (const auto peer = j.find("peer"); peer != j.end() && peer->is_object()) {
    run->peer = PeerResultFromJson(*peer);
  }
  if (const auto r = j.find("peer_ratio"); r != j.end() && r->is_object()) {
    run->peer_ratio = PeerRatioFromJson(*r);
  }
  for (const json& m : j.value("methods", json::array())) {
    run->methods.push_back(MethodFromJson(m));
  }
  for (const json& f : j.value("folds", json::array())) {
    run->folds.push_back(FoldFromJson(f));
  }
}

// Schema 1 (unversioned) to 2: runs lose the per-run "version" (a result is
// redone when its job's key changes, not by a version) and gain "key", which
// stays empty for them.
void UpgradeFromSchema1(json* j) {
  if (!j->contains("runs") || !j->at("runs").is_array()) return;
  for (json& run : j->at("runs")) {
    if (run.is_object()) run.erase("version");
  }
}

ScenarioResult FromJson(const json& j) {
  ScenarioResult results;
  Read(j, "scenario", &results.scenario);
  Read(j, "scenario_file", &results.scenario_file);
  if (const auto p = j.find("provenance"); p != j.end() && p->is_object()) {
    Provenance provenance;
    Read(*p, "commit", &provenance.commit);
    Read(*p, "date", &provenance.date);
    Read(*p, "machine", &provenance.machine);
    results.provenance = provenance;
  }
  for (const json& run : j.value("runs", json::array())) {
    results.runs.push_back(RunResultFromJson(run));
  }
  return results;
}

}  // namespace

BuildSummary SummarizeBuild(const json& report) {
  BuildSummary b;
  b.report = report;
  b.points = NumberAt(report, {"points"});
  b.descriptors = NumberAt(report, {"descriptors"});
  b.model_bytes = NumberAt(report, {"model_bytes"});
  b.registered_frames = NumberAt(report, {"registered_frames"});
  b.selected_frames = NumberAt(report, {"selected_frames"});
  b.alignment_rms_m = NumberAt(report, {"alignment", "rms_m"});
  // Older build reports call the histogram observations_per_point.
  for (const char* key : {"observations_histogram", "observations_per_point"}) {
    const auto it = report.is_object() ? report.find(key) : report.end();
    if (!report.is_object() || it == report.end() || !it->is_array() ||
        it->empty()) {
      continue;
    }
    for (const json& v : *it) {
      b.observations_histogram.push_back(v.is_number() ? v.get<double>() : 0);
    }
    break;
  }
  return b;
}

json ToJson(const ErrorSummary& errors) {
  json j = json::object();
  WriteErrors(errors, &j);
  return j;
}

std::optional<ErrorSummary> ErrorSummaryFromJson(const json& j) {
  if (!j.is_object() || !j.contains("position_error_m")) return std::nullopt;
  ErrorSummary e;
  e.position_m = StatsFromJson(j.at("position_error_m"));
  if (j.contains("rotation_error_deg")) {
    e.rotation_deg = StatsFromJson(j.at("rotation_error_deg"));
  }
  Read(j, "coverage", &e.coverage);
  Read(j, "gt_frames", &e.gt_frames);
  Read(j, "matched_frames", &e.matched_frames);
  const json within = j.value("within_m", json::object());
  for (const auto& [threshold, fraction] : within.items()) {
    e.within.push_back({std::stod(threshold), fraction.get<double>()});
  }
  std::sort(e.within.begin(), e.within.end(),
            [](const ThresholdFraction& a, const ThresholdFraction& b) {
              return a.threshold_m < b.threshold_m;
            });
  for (const json& b : j.value("bins", json::array())) {
    e.bins.push_back(
        {{b.value("position_m", 0.0), b.value("rotation_deg", 0.0)},
         b.value("fraction", 0.0)});
  }
  if (const auto m = j.find("motion"); m != j.end() && m->is_object()) {
    e.motion = MotionFromJson(*m);
  }
  return e;
}

namespace {

json PeerRepeatJson(const PeerRepeat& r) {
  json j = {{"seed", r.seed},
            {"status", r.status == RunStatus::kOk ? "ok" : "failed"},
            {"alignment_rms_m", r.alignment_rms_m}};
  if (!r.error.empty()) j["error"] = r.error;
  Write(r.median_m, "median_m", &j);
  Write(r.p95_m, "p95_m", &j);
  Write(r.coverage, "coverage", &j);
  return j;
}

PeerRepeat PeerRepeatFromJson(const json& j) {
  PeerRepeat r;
  Read(j, "seed", &r.seed);
  r.status = StatusFromJson(j);
  Read(j, "error", &r.error);
  Read(j, "alignment_rms_m", &r.alignment_rms_m);
  Read(j, "median_m", &r.median_m);
  Read(j, "p95_m", &r.p95_m);
  Read(j, "coverage", &r.coverage);
  return r;
}

}  // namespace

json ToJson(const PeerResult& p) {
  json j = {{"peer", p.peer},
            {"status", p.status == RunStatus::kOk ? "ok" : "failed"},
            {"survey_images", p.survey_images},
            {"survey_registered", p.survey_registered},
            {"map_s", p.map_s},
            {"alignment_rms_m", p.alignment_rms_m},
            {"frames", p.frames},
            {"frames_with_pose", p.frames_with_pose},
            {"query_s",
             {{"extract", p.extract_s},
              {"match", p.match_s},
              {"register", p.register_s}}},
            {"time_per_frame_ms", p.time_per_frame_ms}};
  if (!p.error.empty()) j["error"] = p.error;
  if (p.errors) WriteErrors(*p.errors, &j);
  j.update(FilesJson(p.files));
  if (!p.node.empty()) j["node"] = p.node;
  if (!p.cpu_model.empty()) j["cpu_model"] = p.cpu_model;
  if (!p.repeats.empty()) {
    j["seed"] = p.seed;
    json& repeats = j["repeats"] = json::array();
    for (const PeerRepeat& r : p.repeats) repeats.push_back(PeerRepeatJson(r));
  }
  return j;
}

PeerResult PeerResultFromJson(const json& j) {
  PeerResult p;
  Read(j, "peer", &p.peer);
  p.status = StatusFromJson(j);
  Read(j, "error", &p.error);
  Read(j, "survey_images", &p.survey_images);
  Read(j, "survey_registered", &p.survey_registered);
  Read(j, "map_s", &p.map_s);
  Read(j, "alignment_rms_m", &p.alignment_rms_m);
  Read(j, "frames", &p.frames);
  Read(j, "frames_with_pose", &p.frames_with_pose);
  Read(j, "node", &p.node);
  Read(j, "cpu_model", &p.cpu_model);
  if (const auto q = j.find("query_s"); q != j.end()) {
    Read(*q, "extract", &p.extract_s);
    Read(*q, "match", &p.match_s);
    Read(*q, "register", &p.register_s);
  }
  Read(j, "time_per_frame_ms", &p.time_per_frame_ms);
  p.errors = ErrorSummaryFromJson(j);
  p.files = FilesFromJson(j);
  Read(j, "seed", &p.seed);
  if (const auto r = j.find("repeats"); r != j.end() && r->is_array()) {
    for (const json& repeat : *r)
      p.repeats.push_back(PeerRepeatFromJson(repeat));
  }
  return p;
}

json ToJson(const RunResult& run) {
  json j = {{"id", run.id},
            {"dataset", run.dataset},
            {"query", run.query},
            {"setting", SettingLabel(run.settings)},
            {"settings", SettingsJson(run.settings)},
            {"status", run.status == RunStatus::kOk ? "ok" : "failed"},
            {"manifest", run.files.manifest.string()},
            {"key", run.key},
            {"model_hash", run.model_hash},
            {"localizer_hash", run.localizer_hash}};
  if (!run.error.empty()) j["error"] = run.error;
  j.update(FilesJson(run.files));
  WriteRunFigures(run, &j);
  return j;
}

RunResult RunResultFromJson(const json& j) {
  RunResult run;
  Read(j, "id", &run.id);
  Read(j, "dataset", &run.dataset);
  Read(j, "query", &run.query);
  if (const auto s = j.find("settings"); s != j.end()) {
    run.settings = SettingsFromJson(*s);
  }
  run.status = StatusFromJson(j);
  Read(j, "error", &run.error);
  Read(j, "key", &run.key);
  Read(j, "model_hash", &run.model_hash);
  Read(j, "localizer_hash", &run.localizer_hash);
  run.files = FilesFromJson(j);
  ReadRunFigures(j, &run);
  return run;
}

json ToJson(const ScenarioResult& results) {
  json runs = json::array();
  for (const RunResult& run : results.runs) runs.push_back(ToJson(run));
  json j = {{"schema_version", kResultsSchemaVersion},
            {"scenario", results.scenario},
            {"scenario_file", results.scenario_file.string()}};
  if (const auto& p = results.provenance) {
    j["provenance"] = {
        {"commit", p->commit}, {"date", p->date}, {"machine", p->machine}};
  }
  j["runs"] = runs;
  return j;
}

ScenarioResult ParseScenarioResult(const std::string& text,
                                   const std::string& source) {
  try {
    json j = json::parse(text);
    if (!j.is_object()) throw FileError(source, "results are not an object");
    const int schema = j.value("schema_version", 1);
    if (schema < 1 || schema > kResultsSchemaVersion) {
      throw FileError(source, "schema_version " + std::to_string(schema) +
                                  " is not one this vl-bench reads (1 to " +
                                  std::to_string(kResultsSchemaVersion) + ")");
    }
    if (schema == 1) UpgradeFromSchema1(&j);
    return FromJson(j);
  } catch (const json::exception& e) {
    throw FileError(source, std::string("bad results: ") + e.what());
  } catch (const std::logic_error&) {
    throw FileError(source, "a within_m threshold is not a number");
  }
}

ScenarioResult ReadScenarioResult(const fs::path& path) {
  return ParseScenarioResult(ReadFile(path), path.string());
}

void WriteScenarioResult(const fs::path& path, const ScenarioResult& results) {
  WriteFileAtomic(path, ToJson(results).dump(2) + "\n");
}

}  // namespace vl
