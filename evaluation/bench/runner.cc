#include "evaluation/bench/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include <spdlog/spdlog.h>

#include "evaluation/bench/subprocess.h"
#include "evaluation/metrics/diagnostics.h"
#include "evaluation/metrics/metrics.h"
#include "evaluation/metrics/timing.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/stats.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geometry/tum.h"

namespace vl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Bumped when the meaning of a run's result changes, so old results are redone.
constexpr int kResultVersion = 1;

std::string SafeName(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.')
               ? c
               : '_';
  }
  return out;
}

std::string CompressionName(const Compression& c) {
  return "mf" + std::to_string(c.min_frames) + "-" + c.descriptors;
}

json Stats(const SummaryStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"median", s.median},
          {"p68", s.p68},     {"p90", s.p90},   {"p95", s.p95},
          {"max", s.max},     {"rmse", s.rmse}};
}

std::string FormatThreshold(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

json MetricsJson(const ErrorMetrics& m, const ErrorMetricsOptions& options) {
  json j = {{"position_error_m", Stats(m.position_m)},
            {"rotation_error_deg", Stats(m.rotation_deg)},
            {"coverage", m.coverage},
            {"gt_frames", m.gt_frames},
            {"matched_frames", m.matched_frames}};
  json within = json::object();
  for (std::size_t i = 0; i < m.within_m.size(); ++i) {
    within[FormatThreshold(options.position_thresholds_m[i])] = m.within_m[i];
  }
  j["within_m"] = within;
  json bins = json::array();
  for (std::size_t i = 0; i < m.within_bin.size(); ++i) {
    bins.push_back({{"position_m", options.bins[i].position_m},
                    {"rotation_deg", options.bins[i].rotation_deg},
                    {"fraction", m.within_bin[i]}});
  }
  j["bins"] = bins;
  return j;
}

void WriteErrorsCsv(const fs::path& path, const Association& a) {
  std::ostringstream out;
  out.precision(9);
  out << "t,gt_x,gt_y,gt_z,est_x,est_y,est_z,position_m,rotation_deg\n";
  for (const PoseError& p : a.pairs) {
    out << p.t << ',' << p.gt_position.x() << ',' << p.gt_position.y() << ','
        << p.gt_position.z() << ',' << p.estimate_position.x() << ','
        << p.estimate_position.y() << ',' << p.estimate_position.z() << ','
        << p.position_m << ',';
    if (!std::isnan(p.rotation_deg)) out << p.rotation_deg;
    out << '\n';
  }
  WriteFileAtomic(path, out.str());
}

// The raw (unfiltered) poses of vl-localize's diagnostics, when it has the
// columns t, raw_tx..raw_qw; rows without a raw pose are skipped.
std::optional<Trajectory> RawTrajectory(const CsvTable& diagnostics) {
  const char* kColumns[] = {"t",      "raw_tx", "raw_ty", "raw_tz",
                            "raw_qx", "raw_qy", "raw_qz", "raw_qw"};
  for (const char* c : kColumns) {
    if (!diagnostics.Has(c)) return std::nullopt;
  }
  Trajectory raw;
  for (int i = 0; i < diagnostics.rows; ++i) {
    double v[8];
    bool ok = true;
    for (int k = 0; k < 8; ++k) {
      v[k] = diagnostics.Column(kColumns[k])[i];
      ok = ok && std::isfinite(v[k]);
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!ok || q.norm() < 0.5) continue;
    StampedPose p;
    p.t = v[0];
    p.world_from_cam = Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]));
    raw.push_back(p);
  }
  return raw;
}

json TimingJson(const TimingSummary& t) {
  json stages = json::object();
  for (const auto& [name, s] : t.stages) {
    stages[name] = {{"count", s.count},
                    {"mean", s.mean_ms},
                    {"median", s.median_ms},
                    {"p95", s.p95_ms},
                    {"max", s.max_ms}};
  }
  return stages;
}

// Reads a JSON file, or nullopt (logged) if it is missing or malformed.
std::optional<json> TryReadJson(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  try {
    return json::parse(ReadFile(path));
  } catch (const std::exception& e) {
    spdlog::warn("ignoring {}: {}", path.string(), e.what());
    return std::nullopt;
  }
}

class Runner {
 public:
  Runner(const Scenario& scenario, const BenchOptions& options)
      : scenario_(scenario),
        options_(options),
        out_(fs::absolute(options.out_dir)) {}

  json Run();

 private:
  struct Prepared {
    fs::path manifest;  // Empty if the dataset could not be prepared.
    std::string error;
    std::optional<DatasetManifest> contents;
  };
  struct Model {
    fs::path file;
    fs::path report;
    std::string hash;
    std::string error;
  };

  fs::path Tool(const std::string& name, std::string* error) const;
  Prepared PrepareDataset(const ScenarioDataset& d);
  Model BuildModel(const ScenarioDataset& d, const Prepared& p,
                   const Compression& c);
  json RunOne(const RunSpec& spec, const Prepared& p, const Model& m);
  json BaseResult(const RunSpec& spec, const Prepared& p, const Model& m) const;
  std::string Relative(const fs::path& p) const {
    return fs::relative(p, out_).string();
  }

  const Scenario& scenario_;
  const BenchOptions& options_;
  fs::path out_;
};

fs::path Runner::Tool(const std::string& name, std::string* error) const {
  const fs::path path = FindTool(name, options_.tools_dir);
  if (path.empty()) {
    *error =
        name + " not found " +
        (options_.tools_dir.empty() ? std::string("next to vl-bench or on PATH")
                                    : "in " + options_.tools_dir.string());
  }
  return path;
}

Runner::Prepared Runner::PrepareDataset(const ScenarioDataset& d) {
  Prepared p;
  if (!d.synthetic) {
    p.manifest = d.manifest;
  } else {
    const SyntheticDataset& s = *d.synthetic;
    std::ostringstream key;
    key << "world=" << s.world << " seed=" << s.seed << " quick=" << s.quick
        << " length_m=" << s.length_m << " size=" << s.size;
    const fs::path dir = out_ / "cache" / "datasets" /
                         (SafeName(d.name) + "-" + ContentHash(key.str()));
    p.manifest = dir / "dataset.yaml";
    if (!fs::exists(p.manifest)) {
      std::string error;
      const fs::path synth = Tool("vl-synth", &error);
      if (synth.empty()) {
        p.error = error;
        p.manifest.clear();
        return p;
      }
      // Generated beside and renamed into place, so an interrupted
      // generation is never mistaken for a finished one.
      const fs::path tmp = dir.string() + ".tmp";
      fs::remove_all(tmp);
      fs::create_directories(dir.parent_path());
      ProcessOptions po;
      po.argv = {synth.string(),
                 "--world",
                 s.world,
                 "--out",
                 tmp.string(),
                 "--seed",
                 std::to_string(s.seed)};
      if (s.quick) po.argv.push_back("--quick");
      if (s.length_m > 0) {
        po.argv.insert(po.argv.end(),
                       {"--length-m", FormatThreshold(s.length_m)});
      }
      if (!s.size.empty()) po.argv.insert(po.argv.end(), {"--size", s.size});
      po.log_file = dir.string() + ".log";
      spdlog::info("generating dataset {} ({})", d.name, key.str());
      const ProcessResult r = RunProcess(po);
      if (!r.ok() || !fs::exists(tmp / "dataset.yaml")) {
        p.error = "vl-synth failed (" + r.Describe() + "), see " +
                  po.log_file.string();
        p.manifest.clear();
        return p;
      }
      fs::remove_all(dir);
      fs::rename(tmp, dir);
    }
  }
  try {
    p.contents = ReadDatasetManifest(p.manifest);
  } catch (const Error& e) {
    p.error = e.what();
    p.manifest.clear();
  }
  return p;
}

Runner::Model Runner::BuildModel(const ScenarioDataset& d, const Prepared& p,
                                 const Compression& c) {
  Model m;
  if (p.manifest.empty()) {
    m.error = p.error;
    return m;
  }
  const BuildSettings& b = scenario_.build;
  std::ostringstream key;
  // The path too: regenerated synthetic datasets can have identical
  // manifests in different folders.
  key << p.manifest.string() << "\n"
      << ReadFile(p.manifest) << "\nframe_step=" << b.frame_step
      << " window=" << b.window << " align=" << b.align
      << " min_frames=" << c.min_frames << " descriptors=" << c.descriptors;
  m.hash = ContentHash(key.str());
  const fs::path dir =
      out_ / "cache" / "models" /
      (SafeName(d.name) + "-" + CompressionName(c) + "-" + m.hash);
  m.file = dir / "model.vlm";
  m.report = dir / "build.json";
  if (fs::exists(m.file)) return m;
  std::string error;
  const fs::path build = Tool("vl-build", &error);
  if (build.empty()) {
    m.error = error;
    return m;
  }
  const fs::path tmp = dir.string() + ".tmp";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  ProcessOptions po;
  po.argv = {build.string(),
             "--dataset",
             p.manifest.string(),
             "--out",
             (tmp / "model.vlm").string(),
             "--align",
             b.align,
             "--frame-step",
             std::to_string(b.frame_step),
             "--window",
             std::to_string(b.window),
             "--min-frames",
             std::to_string(std::max(1, c.min_frames)),
             "--descriptors",
             c.descriptors,
             "--report",
             (tmp / "build.json").string(),
             "--threads",
             std::to_string(std::max<std::size_t>(1, AllowedCpus().size()))};
  // Every point is seen in >= 1 frame, so min_frames 0 (the scenario's "no
  // filtering") is vl-build's 1.
  po.log_file = tmp / "build.log";
  spdlog::info("building model for {} {}", d.name, CompressionName(c));
  const ProcessResult r = RunProcess(po);
  if (!r.ok() || !fs::exists(tmp / "model.vlm")) {
    m.error = "vl-build failed (" + r.Describe() + "), see " +
              (dir.string() + ".log");
    std::error_code ec;
    fs::copy_file(po.log_file, dir.string() + ".log",
                  fs::copy_options::overwrite_existing, ec);
    fs::remove_all(tmp);
    return m;
  }
  fs::remove_all(dir);
  fs::rename(tmp, dir);
  return m;
}

json Runner::BaseResult(const RunSpec& spec, const Prepared& p,
                        const Model& m) const {
  const ScenarioDataset& d = scenario_.datasets[spec.dataset];
  json settings = {{"min_frames", spec.compression.min_frames},
                   {"descriptors", spec.compression.descriptors},
                   {"cores", spec.cores},
                   {"mode", spec.mode},
                   {"frame_step", scenario_.build.frame_step},
                   {"window", scenario_.build.window},
                   {"align", scenario_.build.align}};
  json result = {{"version", kResultVersion},
                 {"id", spec.id},
                 {"dataset", d.name},
                 {"query", spec.query},
                 {"setting", CompressionName(spec.compression) + " c" +
                                 std::to_string(spec.cores) + " " + spec.mode},
                 {"settings", settings},
                 {"manifest", p.manifest.string()},
                 {"model_hash", m.hash}};
  return result;
}

json Runner::RunOne(const RunSpec& spec, const Prepared& p, const Model& m) {
  const fs::path dir = out_ / "runs" / spec.id;
  json result = BaseResult(spec, p, m);
  const auto fail = [&](const std::string& error) {
    result["status"] = "failed";
    result["error"] = error;
    return result;
  };
  if (!m.error.empty()) return fail(m.error);
  std::string error;
  const fs::path localize = Tool("vl-localize", &error);
  if (localize.empty()) return fail(error);
  const Sequence* query = nullptr;
  for (const Sequence& q : p.contents->queries) {
    if (q.name == spec.query) query = &q;
  }
  if (!query) return fail("dataset has no query " + spec.query);
  if (query->ground_truth.empty()) {
    return fail("query " + spec.query + " has no ground truth");
  }
  fs::remove_all(dir);
  EnsureWritableDirectory(dir);
  ProcessOptions po;
  po.argv = {localize.string(),
             "--model",
             m.file.string(),
             "--dataset",
             p.manifest.string(),
             "--query",
             spec.query,
             "--out",
             (dir / "trajectory.txt").string(),
             "--diagnostics",
             (dir / "frames.csv").string(),
             "--timing",
             (dir / "timing.json").string(),
             "--threads",
             std::to_string(spec.cores),
             "--cores",
             std::to_string(spec.cores)};
  if (spec.mode == "realtime") po.argv.push_back("--realtime");
  po.log_file = dir / "localize.log";
  po.cpus = spec.cores;
  const ProcessResult r = RunProcess(po);
  result["wall_s"] = r.wall_s;
  result["log"] = Relative(po.log_file);
  if (!r.ok()) {
    return fail("vl-localize failed (" + r.Describe() + "), see " +
                po.log_file.string());
  }
  try {
    result.update(EvaluateRun(query->ground_truth, dir, scenario_.max_dt_s));
  } catch (const Error& e) {
    return fail(e.what());
  }
  for (const char* key : {"trajectory", "errors_csv", "raw_errors_csv",
                          "diagnostics", "timing_file"}) {
    if (result.contains(key)) {
      result[key] = Relative(dir / result[key].get<std::string>());
    }
  }
  if (const auto build = TryReadJson(m.report)) {
    result["build"] = *build;
    result["model_bytes"] = build->value("model_bytes", json());
    result["build_report"] = Relative(m.report);
  }
  if (result.value("model_bytes", json()).is_null()) {
    result["model_bytes"] = fs::file_size(m.file);
  }
  result["status"] = "ok";
  return result;
}

json Runner::Run() {
  EnsureWritableDirectory(out_);
  std::vector<Prepared> prepared;
  for (const ScenarioDataset& d : scenario_.datasets) {
    prepared.push_back(PrepareDataset(d));
  }
  // Every combination, in a stable order.
  std::vector<RunSpec> specs;
  for (std::size_t di = 0; di < scenario_.datasets.size(); ++di) {
    const ScenarioDataset& d = scenario_.datasets[di];
    std::vector<std::string> queries = d.queries;
    if (queries.empty() && prepared[di].contents) {
      for (const Sequence& q : prepared[di].contents->queries) {
        queries.push_back(q.name);
      }
    }
    if (queries.empty()) queries.push_back("(all)");
    for (const std::string& q : queries) {
      for (const Compression& c : scenario_.sweep.compression) {
        for (int cores : scenario_.sweep.cores) {
          for (const std::string& mode : scenario_.sweep.mode) {
            RunSpec s;
            s.dataset = static_cast<int>(di);
            s.query = q;
            s.compression = c;
            s.cores = cores;
            s.mode = mode;
            s.id = SafeName(d.name + "_" + q + "_" + CompressionName(c) + "_c" +
                            std::to_string(cores) + "_" + mode);
            specs.push_back(s);
          }
        }
      }
    }
  }
  std::map<std::pair<int, std::string>, Model> models;
  json runs = json::array();
  const auto start = std::chrono::steady_clock::now();
  double work_s = 0.0;
  int worked = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const RunSpec& spec = specs[i];
    const auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                           start)
          .count();
    };
    if (options_.progress) {
      Progress progress;
      const int e = static_cast<int>(elapsed());
      char stage[256];
      std::snprintf(stage, sizeof(stage), "vl-bench [%d:%02d elapsed] %s",
                    e / 60, e % 60, spec.id.c_str());
      progress.stage = stage;
      progress.done = static_cast<long>(i);
      progress.total = static_cast<long>(specs.size());
      progress.rate = elapsed() > 0 ? i / elapsed() : 0.0;
      progress.eta_s = worked > 0 ? work_s / worked * (specs.size() - i) : 0.0;
      options_.progress(progress);
    }
    const fs::path result_file = out_ / "runs" / spec.id / "result.json";
    const Prepared& p = prepared[spec.dataset];
    const auto key =
        std::make_pair(spec.dataset, CompressionName(spec.compression));
    if (!models.count(key)) {
      models[key] =
          BuildModel(scenario_.datasets[spec.dataset], p, spec.compression);
    }
    const Model& m = models[key];
    if (!options_.rerun && m.error.empty()) {
      const auto previous = TryReadJson(result_file);
      if (previous && previous->value("status", "") == "ok" &&
          previous->value("version", 0) == kResultVersion &&
          previous->value("model_hash", "") == m.hash) {
        runs.push_back(*previous);
        continue;
      }
    }
    const double before = elapsed();
    json result = RunOne(spec, p, m);
    work_s += elapsed() - before;
    ++worked;
    if (result["status"] == "failed") {
      spdlog::warn("run {} failed: {}", spec.id,
                   result["error"].get<std::string>());
    }
    if (fs::exists(result_file.parent_path()) || result["status"] == "ok") {
      WriteFileAtomic(result_file, result.dump(2) + "\n");
    }
    runs.push_back(result);
  }
  if (options_.progress) {
    Progress progress;
    progress.stage = "vl-bench";
    progress.done = progress.total = static_cast<long>(specs.size());
    const double total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    progress.rate = total_s > 0 ? specs.size() / total_s : 0.0;
    options_.progress(progress);
  }
  json results = {{"scenario", scenario_.name},
                  {"scenario_file", scenario_.file.string()},
                  {"runs", runs}};
  WriteFileAtomic(out_ / "results.json", results.dump(2) + "\n");
  return results;
}

}  // namespace

void BenchOptions::Check() const {
  CheckOption(!out_dir.empty(), "bench needs an output folder");
}

std::string ContentHash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx",
                static_cast<unsigned long long>(h));
  return hex;
}

json RunScenario(const Scenario& scenario, const BenchOptions& options) {
  scenario.Check();
  options.Check();
  Runner runner(scenario, options);
  return runner.Run();
}

json EvaluateRun(const fs::path& ground_truth, const fs::path& run_dir,
                 double max_dt_s) {
  AssociationOptions association;
  association.max_dt_s = max_dt_s;
  const ErrorMetricsOptions metrics;
  const Trajectory gt = ReadTum(ground_truth);
  const fs::path trajectory = run_dir / "trajectory.txt";
  const Trajectory estimate =
      fs::exists(trajectory) ? ReadTum(trajectory) : Trajectory();
  const Association a = Associate(gt, estimate, association);
  json result = MetricsJson(ComputeErrorMetrics(a, metrics), metrics);
  result["trajectory"] = "trajectory.txt";
  result["ground_truth"] = fs::absolute(ground_truth).string();
  WriteErrorsCsv(run_dir / "errors.csv", a);
  result["errors_csv"] = "errors.csv";
  const fs::path diagnostics = run_dir / "frames.csv";
  if (fs::exists(diagnostics)) {
    result["diagnostics"] = "frames.csv";
    if (const auto raw = RawTrajectory(ReadCsvTable(diagnostics))) {
      const Association ra = Associate(gt, *raw, association);
      result["raw"] = MetricsJson(ComputeErrorMetrics(ra, metrics), metrics);
      WriteErrorsCsv(run_dir / "errors_raw.csv", ra);
      result["raw_errors_csv"] = "errors_raw.csv";
    }
  }
  const fs::path timing = run_dir / "timing.json";
  if (fs::exists(timing)) {
    const TimingSummary t = ReadTiming(timing);
    result["timing_ms"] = TimingJson(t);
    result["poses_per_s"] = t.poses_per_s;
    result["latency_ms"] = {{"median", t.latency_median_ms},
                            {"p95", t.latency_p95_ms}};
    result["frames"] = t.frames;
    result["frames_with_pose"] = t.frames_with_pose;
    result["timing_file"] = "timing.json";
  }
  return result;
}

}  // namespace vl
