#include "evaluation/bench/scenario.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

#include "evaluation/results/metric_table.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geometry/camera.h"
#include "localizer/mapping/alignment.h"

namespace vl {
namespace {

// Reads YAML nodes and turns every problem into a FileError naming the file,
// the line and the key.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& problem) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw FileError(file_.string(), "line " + std::to_string(line) + ": " +
                                        (key.empty() ? "" : "'" + key + "' ") +
                                        problem);
  }

  // Rejects keys of `map` that are not in `allowed`.
  void CheckMap(const YAML::Node& map, const std::string& key,
                const std::set<std::string>& allowed) const {
    if (!map.IsMap()) Fail(map, key, "must be a mapping");
    for (const auto& item : map) {
      const std::string name = item.first.Scalar();
      if (!allowed.count(name)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(item.first, (key.empty() ? "" : key + ".") + name,
             "is not a known key (expected one of: " + list + ")");
      }
    }
  }

  template <typename T>
  T As(const YAML::Node& node, const std::string& key,
       const std::string& type) const {
    if (!node.IsScalar()) Fail(node, key, "must be " + type);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(node, key, "must be " + type + ", not '" + node.Scalar() + "'");
    }
  }

  template <typename T>
  void Optional(const YAML::Node& map, const std::string& parent,
                const char* key, const std::string& type, T* value) const {
    const YAML::Node node = map[key];
    if (node) *value = As<T>(node, Join(parent, key), type);
  }

  template <typename T>
  void Optional(const YAML::Node& map, const std::string& parent,
                const char* key, const std::string& type,
                std::optional<T>* value) const {
    const YAML::Node node = map[key];
    if (node) *value = As<T>(node, Join(parent, key), type);
  }

  template <typename T>
  std::vector<T> List(const YAML::Node& node, const std::string& key,
                      const std::string& type) const {
    if (!node.IsSequence()) Fail(node, key, "must be a list");
    if (node.size() == 0) Fail(node, key, "must not be empty");
    std::vector<T> values;
    for (const auto& item : node) values.push_back(As<T>(item, key, type));
    return values;
  }

  static std::string Join(const std::string& parent, const char* key) {
    return parent.empty() ? key : parent + "." + key;
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

// The sweep's axes under `key` ("sweep", "datasets[0].sweep"); each a list,
// those not given kept from `s`.
Sweep ReadSweep(const Reader& r, const YAML::Node& sweep,
                const std::string& key, Sweep s) {
  r.CheckMap(sweep, key,
             {"compression", "cores", "mode", "gate", "slowdown", "publish"});
  if (const YAML::Node list = sweep["compression"]) {
    if (!list.IsSequence() || list.size() == 0) {
      r.Fail(list, key + ".compression", "must be a non-empty list");
    }
    s.compression.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = key + ".compression[" + std::to_string(i) + "]";
      r.CheckMap(list[i], item, {"min_frames", "descriptors"});
      Compression c;
      r.Optional(list[i], item, "min_frames", "an integer", &c.min_frames);
      r.Optional(list[i], item, "descriptors", "all or mean", &c.descriptors);
      s.compression.push_back(c);
    }
  }
  if (sweep["cores"]) {
    s.cores = r.List<int>(sweep["cores"], key + ".cores", "an integer");
  }
  if (sweep["mode"]) {
    s.mode = r.List<std::string>(sweep["mode"], key + ".mode",
                                 "offline or realtime");
  }
  if (sweep["gate"]) {
    s.gate = r.List<std::string>(sweep["gate"], key + ".gate",
                                 "joint or per-component");
  }
  if (sweep["slowdown"]) {
    s.slowdown =
        r.List<double>(sweep["slowdown"], key + ".slowdown", "a number >= 1");
  }
  if (sweep["publish"]) {
    s.publish = r.List<std::string>(sweep["publish"], key + ".publish",
                                    "estimate or predicted");
  }
  return s;
}

ScenarioDataset ReadDataset(const Reader& r, const YAML::Node& node, int i,
                            const Sweep& sweep) {
  const std::string key = "datasets[" + std::to_string(i) + "]";
  r.CheckMap(
      node, key,
      {"name", "synthetic", "manifest", "queries", "leave_one_out", "sweep"});
  ScenarioDataset d;
  if (!node["name"]) r.Fail(node, key + ".name", "is required");
  d.name = r.As<std::string>(node["name"], key + ".name", "a string");
  const YAML::Node synthetic = node["synthetic"];
  const YAML::Node manifest = node["manifest"];
  if (bool(synthetic) == bool(manifest)) {
    r.Fail(node, key, "needs exactly one of 'synthetic' or 'manifest'");
  }
  if (synthetic) {
    const std::string skey = key + ".synthetic";
    r.CheckMap(synthetic, skey,
               {"world", "seed", "quick", "length_m", "size", "phone", "import",
                "rolling_shutter_s"});
    SyntheticDataset s;
    if (!synthetic["world"]) r.Fail(synthetic, skey + ".world", "is required");
    r.Optional(synthetic, skey, "world", "a string", &s.world);
    if (s.world != "street" && s.world != "cafe") {
      r.Fail(synthetic["world"], skey + ".world", "must be street or cafe");
    }
    r.Optional(synthetic, skey, "seed", "an integer", &s.seed);
    r.Optional(synthetic, skey, "quick", "true or false", &s.quick);
    r.Optional(synthetic, skey, "length_m", "a number (metres)", &s.length_m);
    if (s.length_m < 0) {
      r.Fail(synthetic["length_m"], skey + ".length_m", "must be >= 0");
    }
    r.Optional(synthetic, skey, "size", "a string WxH", &s.size);
    if (!s.size.empty() &&
        (s.size.find('x') == std::string::npos ||
         s.size.find_first_not_of("0123456789x") != std::string::npos)) {
      r.Fail(synthetic["size"], skey + ".size", "must look like 640x360");
    }
    r.Optional(synthetic, skey, "phone", "true or false", &s.phone);
    r.Optional(synthetic, skey, "import", "a string", &s.import);
    if (!s.import.empty() && s.import != "calibration" &&
        s.import != "self-calibration") {
      r.Fail(synthetic["import"], skey + ".import",
             "must be calibration or self-calibration");
    }
    if (!s.import.empty() && !s.phone) {
      r.Fail(synthetic["import"], skey + ".import", "needs phone: true");
    }
    r.Optional(synthetic, skey, "rolling_shutter_s", "a number (seconds)",
               &s.rolling_shutter_s);
    if (!IsReadoutTime(s.rolling_shutter_s)) {
      r.Fail(synthetic["rolling_shutter_s"], skey + ".rolling_shutter_s",
             "must be in [0, 1) seconds");
    }
    if (s.rolling_shutter_s > 0.0 && s.import.empty()) {
      r.Fail(synthetic["rolling_shutter_s"], skey + ".rolling_shutter_s",
             "needs an import");
    }
    d.synthetic = s;
  } else {
    const std::filesystem::path path =
        r.As<std::string>(manifest, key + ".manifest", "a path");
    d.manifest = path.is_absolute()
                     ? path
                     : std::filesystem::absolute(r.file()).parent_path() / path;
    d.manifest = d.manifest.lexically_normal();
  }
  if (node["queries"]) {
    d.queries =
        r.List<std::string>(node["queries"], key + ".queries", "a query name");
  }
  r.Optional(node, key, "leave_one_out", "true or false", &d.leave_one_out);
  if (d.leave_one_out && node["queries"]) {
    r.Fail(node["leave_one_out"], key + ".leave_one_out",
           "cannot be combined with 'queries' (its one query is "
           "leave-one-out)");
  }
  if (node["sweep"])
    d.sweep = ReadSweep(r, node["sweep"], key + ".sweep", sweep);
  return d;
}

// relative_to: street, or relative_to: {dataset: street, query: same-day,
// mode: offline}.
ExpectationReference ReadReference(const Reader& r, const YAML::Node& node,
                                   const std::string& key) {
  ExpectationReference reference;
  if (node.IsScalar()) {
    reference.dataset = r.As<std::string>(node, key, "a dataset name");
    return reference;
  }
  r.CheckMap(node, key, {"dataset", "query", "mode"});
  if (!node["dataset"]) r.Fail(node, key + ".dataset", "is required");
  r.Optional(node, key, "dataset", "a string", &reference.dataset);
  r.Optional(node, key, "query", "a string", &reference.query);
  r.Optional(node, key, "mode", "offline or realtime", &reference.mode);
  return reference;
}

// Keys other than the selectors and relative_to are the metric table's.
Expectation ReadExpectation(const Reader& r, const YAML::Node& node, int i,
                            const MetricTable& metrics) {
  const std::string key = "expect[" + std::to_string(i) + "]";
  std::set<std::string> allowed = {"dataset",  "query", "mode",
                                   "slowdown", "cores", "relative_to"};
  for (const MetricDefinition& m : metrics) allowed.insert(m.key);
  r.CheckMap(node, key, allowed);
  Expectation e;
  e.line = node.Mark().line + 1;
  if (!node["dataset"]) r.Fail(node, key + ".dataset", "is required");
  r.Optional(node, key, "dataset", "a string", &e.dataset);
  r.Optional(node, key, "query", "a string", &e.query);
  r.Optional(node, key, "mode", "offline or realtime", &e.mode);
  r.Optional(node, key, "slowdown", "a number >= 1", &e.slowdown);
  r.Optional(node, key, "cores", "an integer", &e.cores);
  if (node["relative_to"]) {
    e.relative_to = ReadReference(r, node["relative_to"], key + ".relative_to");
  }
  for (const MetricDefinition& m : metrics) {
    const YAML::Node value = node[m.key];
    if (!value) continue;
    const std::string name = key + "." + m.key;
    if (e.relative_to) {
      const double factor = r.As<double>(value, name, "a factor > 0");
      if (!(factor > 0.0 && std::isfinite(factor))) {
        r.Fail(value, name, "must be a factor > 0 (relative_to is set)");
      }
      e.bounds[m.key] = factor;
      continue;
    }
    const double bound = r.As<double>(value, name, UnitDescription(m.unit));
    if (m.unit == MetricUnit::kFraction && !(bound >= 0.0 && bound <= 1.0)) {
      r.Fail(value, name, "must be " + UnitDescription(m.unit));
    }
    e.bounds[m.key] = bound;
  }
  return e;
}

// thresholds_m: [0.25, 0.5] and bins: [[0.25, 2], [0.5, 5]], before the
// expectations that may bound them.
ErrorMetricsOptions ReadScoring(const Reader& r, const YAML::Node& root) {
  ErrorMetricsOptions options;
  if (const YAML::Node t = root["thresholds_m"]) {
    options.position_thresholds_m =
        r.List<double>(t, "thresholds_m", "a number (metres)");
  }
  if (const YAML::Node bins = root["bins"]) {
    if (!bins.IsSequence() || bins.size() == 0) {
      r.Fail(bins, "bins", "must be a non-empty list of [metres, degrees]");
    }
    options.bins.clear();
    for (std::size_t i = 0; i < bins.size(); ++i) {
      const std::string key = "bins[" + std::to_string(i) + "]";
      const std::vector<double> pair = r.List<double>(bins[i], key, "a number");
      if (pair.size() != 2) r.Fail(bins[i], key, "must be [metres, degrees]");
      options.bins.push_back({pair[0], pair[1]});
    }
  }
  try {
    options.Check();
  } catch (const ConfigError& e) {
    r.Fail(root, "", e.what());
  }
  return options;
}

std::string Replace(std::string text, const std::string& from,
                    const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// A path pattern of a file method, absolute against the scenario's folder.
std::string AbsolutePattern(const Reader& r, const std::string& pattern) {
  if (pattern.empty()) return pattern;
  const std::filesystem::path path = pattern;
  return path.is_absolute()
             ? pattern
             : (std::filesystem::absolute(r.file()).parent_path() / path)
                   .lexically_normal()
                   .string();
}

ScenarioMethod ReadFileMethod(const Reader& r, const YAML::Node& node,
                              const std::string& key, int i) {
  r.CheckMap(node, key, {"name", "file", "format", "times"});
  ScenarioMethod m;
  m.name = "file-" + std::to_string(i + 1);
  r.Optional(node, key, "name", "a string", &m.name);
  if (!node["file"]) r.Fail(node, key + ".file", "is required");
  r.Optional(node, key, "file", "a path pattern", &m.file);
  std::string format = "tum";
  r.Optional(node, key, "format", "tum, kitti, colmap or vlnet", &format);
  try {
    m.format = ParseTrajectoryFormat(format);
  } catch (const ConfigError& e) {
    r.Fail(node["format"], key + ".format", e.what());
  }
  r.Optional(node, key, "times", "a path pattern", &m.times);
  m.file = AbsolutePattern(r, m.file);
  m.times = AbsolutePattern(r, m.times);
  if (m.name.empty() || m.name == "vl" || m.name == "colmap" ||
      m.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRS"
                               "TUVWXYZ0123456789_.-") != std::string::npos) {
    r.Fail(node, key + ".name",
           "must be a word of letters, digits, '_', '.' or '-', other than vl "
           "and colmap");
  }
  return m;
}

// methods: [vl, colmap, {name: orb, file: runs/{dataset}/{query}.txt}].
std::vector<ScenarioMethod> ReadMethods(const Reader& r,
                                        const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) {
    r.Fail(node, "methods", "must be a non-empty list");
  }
  std::vector<ScenarioMethod> methods;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string key = "methods[" + std::to_string(i) + "]";
    if (node[i].IsMap()) {
      methods.push_back(ReadFileMethod(r, node[i], key, static_cast<int>(i)));
      continue;
    }
    const std::string name = r.As<std::string>(node[i], key, "a method");
    if (name != "vl" && name != "colmap") {
      r.Fail(node[i], key, "must be vl, colmap or {file: PATTERN}");
    }
    methods.emplace_back(name);
  }
  return methods;
}

}  // namespace

TrajectoryFile ScenarioMethod::For(const std::string& dataset,
                                   const std::string& query) const {
  const auto expand = [&](const std::string& pattern) {
    return Replace(Replace(pattern, "{dataset}", dataset), "{query}", query);
  };
  return {expand(file), format, times.empty() ? "" : expand(times)};
}

TrajectoryEvaluationOptions Scenario::Evaluation() const {
  TrajectoryEvaluationOptions options;
  options.max_dt_s = max_dt_s;
  options.interpolate = interpolate;
  options.recall = metrics;
  return options;
}

void Sweep::Check() const {
  CheckOption(!compression.empty() && !cores.empty() && !mode.empty() &&
                  !gate.empty() && !slowdown.empty() && !publish.empty(),
              "sweep lists must not be empty");
  for (const Compression& c : compression) {
    CheckOption(c.min_frames >= 0, "sweep.compression min_frames must be >= 0");
    CheckOption(c.descriptors == "all" || c.descriptors == "mean",
                "sweep.compression descriptors must be all or mean");
  }
  for (int c : cores) CheckOption(c >= 1, "sweep.cores must be >= 1");
  for (double d : slowdown) {
    CheckOption(std::isfinite(d) && d >= 1.0, "sweep.slowdown must be >= 1");
  }
  for (const std::string& m : mode) {
    CheckOption(m == "offline" || m == "realtime",
                "sweep.mode must be offline or realtime");
  }
  for (const std::string& g : gate) {
    CheckOption(g.empty() || g == "joint" || g == "per-component",
                "sweep.gate must be joint or per-component");
  }
  for (const std::string& p : publish) {
    CheckOption(p.empty() || p == "estimate" || p == "predicted",
                "sweep.publish must be estimate or predicted");
  }
}

const Sweep& Scenario::SweepOf(int i) const {
  const ScenarioDataset& d = datasets.at(static_cast<std::size_t>(i));
  return d.sweep ? *d.sweep : sweep;
}

void Scenario::Check() const {
  CheckOption(!name.empty(), "scenario needs a name");
  CheckOption(!datasets.empty(), "scenario needs at least one dataset");
  CheckOption(build.frame_step >= 1, "build.frame_step must be >= 1");
  CheckOption(build.window >= 0,
              "build.window must be >= 0 (0: vl-build's default window)");
  CheckOption(build.priors.empty() || build.priors == "survey-gt",
              "build.priors must be survey-gt or absent");
  CheckOption(build.prior_sigma_m >= 0.0, "build.prior_sigma_m must be >= 0");
  CheckOption(build.sift_contrast >= 0.0 && build.sift_contrast < 1.0,
              "build.sift_contrast must be in [0, 1) (0: vl-build's default)");
  CheckOption(build.ratio >= 0.0 && build.ratio < 1.0,
              "build.ratio must be in [0, 1) (0: vl-build's default)");
  CheckOption(build.prior_sigma_m == 0.0 || !build.priors.empty(),
              "build.prior_sigma_m needs build.priors");
  CheckOption(
      build.orient.empty() || build.orient == "none" || build.orient == "gps",
      "build.orient must be none or gps (the dataset's survey track)");
  CheckOption(build.orient != "gps" || build.align.rfind("distance:", 0) == 0,
              "build.orient gps needs build.align distance:A,B,METRES");
  try {
    GpsOffsetSpec::Parse(build.gps_offset);
  } catch (const UsageError&) {
    throw ConfigError("build.gps_offset must be auto or a number of seconds");
  }
  sweep.Check();
  for (const ScenarioDataset& d : datasets) {
    if (d.sweep) d.sweep->Check();
  }
  CheckOption(repeat >= 1, "repeat must be >= 1");
  CheckOption(peer_repeat >= 1, "peer_repeat must be >= 1");
  CheckOption(peer_repeat == 1 || peer == "colmap",
              "peer_repeat needs the colmap method (or peer: colmap)");
  CheckOption(max_dt_s >= 0.0, "max_dt_s must be >= 0");
  CheckOption(peer == "colmap" || peer == "none",
              "peer must be colmap or none");
  std::set<std::string> method_names;
  for (const ScenarioMethod& m : methods) {
    CheckOption(method_names.insert(m.name).second,
                "method '" + m.name + "' is listed twice");
  }
  CheckOption(!methods.empty() && methods[0].name == "vl",
              "methods must start with vl");
  std::set<std::string> names;
  for (const ScenarioDataset& d : datasets) {
    CheckOption(names.insert(d.name).second,
                "dataset name '" + d.name + "' is used twice");
  }
  metrics.Check();
  const MetricTable table = RunMetricTable(metrics);
  for (const Expectation& e : expect) {
    const std::string where = "expectation on line " + std::to_string(e.line);
    CheckOption(names.count(e.dataset),
                where + " names unknown dataset '" + e.dataset + "'");
    CheckOption(!e.mode || *e.mode == "offline" || *e.mode == "realtime",
                where + ": mode must be offline or realtime");
    if (const auto& ref = e.relative_to) {
      CheckOption(
          names.count(ref->dataset),
          where + ": relative_to names unknown dataset '" + ref->dataset + "'");
      CheckOption(
          !ref->mode || *ref->mode == "offline" || *ref->mode == "realtime",
          where + ": relative_to.mode must be offline or realtime");
      CheckOption(ref->dataset != e.dataset || !ref->query.empty() ||
                      ref->mode.has_value(),
                  where +
                      ": relative_to names the expectation's own runs "
                      "(give another dataset, a query or a mode)");
    }
    for (const auto& [key, bound] : e.bounds) {
      CheckOption(FindMetric(table, key) != nullptr,
                  where + " bounds unknown figure '" + key + "'");
    }
  }
}

namespace {

// build: the vl-build settings every model of the scenario is built with.
BuildSettings ReadBuildSettings(const Reader& r, const YAML::Node& build) {
  BuildSettings b;
  r.CheckMap(
      build, "build",
      {"frame_step", "window", "align", "force", "priors", "prior_sigma_m",
       "orient", "gps_offset", "sift_contrast", "ratio", "refine_intrinsics"});
  r.Optional(build, "build", "frame_step", "an integer", &b.frame_step);
  r.Optional(build, "build", "window", "an integer", &b.window);
  r.Optional(build, "build", "align", "a string", &b.align);
  r.Optional(build, "build", "force", "true or false", &b.force);
  r.Optional(build, "build", "priors", "a string", &b.priors);
  r.Optional(build, "build", "prior_sigma_m", "a number", &b.prior_sigma_m);
  r.Optional(build, "build", "orient", "a string", &b.orient);
  r.Optional(build, "build", "gps_offset", "a string or number", &b.gps_offset);
  r.Optional(build, "build", "sift_contrast", "a number", &b.sift_contrast);
  r.Optional(build, "build", "ratio", "a number", &b.ratio);
  r.Optional(build, "build", "refine_intrinsics", "true or false",
             &b.refine_intrinsics);
  return b;
}

}  // namespace

Scenario ParseScenario(const std::string& text,
                       const std::filesystem::path& file) {
  const Reader r(file);
  // Const, so that looking up an absent key never inserts it.
  const YAML::Node root = [&] {
    try {
      return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw FileError(file.string(),
                      "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
  }();
  r.CheckMap(root, "",
             {"name", "datasets", "build", "sweep", "expect", "repeat",
              "max_dt_s", "peer", "peer_repeat", "interpolate", "thresholds_m",
              "bins", "methods"});
  Scenario s;
  s.file = std::filesystem::absolute(file);
  if (!root["name"]) r.Fail(root, "name", "is required");
  r.Optional(root, "", "name", "a string", &s.name);
  if (s.name.empty() || s.name.find_first_of("/\\ ") != std::string::npos) {
    r.Fail(root["name"], "name",
           "must be a non-empty word without / or spaces");
  }
  const YAML::Node datasets = root["datasets"];
  if (!datasets) r.Fail(root, "datasets", "is required");
  if (!datasets.IsSequence() || datasets.size() == 0) {
    r.Fail(datasets, "datasets", "must be a non-empty list");
  }
  if (const YAML::Node sweep = root["sweep"]) {
    s.sweep = ReadSweep(r, sweep, "sweep", s.sweep);
  }
  for (std::size_t i = 0; i < datasets.size(); ++i) {
    s.datasets.push_back(
        ReadDataset(r, datasets[i], static_cast<int>(i), s.sweep));
  }
  if (const YAML::Node build = root["build"]) {
    s.build = ReadBuildSettings(r, build);
  }
  s.metrics = ReadScoring(r, root);
  if (const YAML::Node expect = root["expect"]) {
    if (!expect.IsSequence()) r.Fail(expect, "expect", "must be a list");
    for (std::size_t i = 0; i < expect.size(); ++i) {
      s.expect.push_back(ReadExpectation(r, expect[i], static_cast<int>(i),
                                         RunMetricTable(s.metrics)));
    }
  }
  r.Optional(root, "", "repeat", "an integer >= 1", &s.repeat);
  r.Optional(root, "", "max_dt_s", "a number (seconds)", &s.max_dt_s);
  r.Optional(root, "", "interpolate", "true or false", &s.interpolate);
  r.Optional(root, "", "peer", "colmap or none", &s.peer);
  r.Optional(root, "", "peer_repeat", "an integer >= 1", &s.peer_repeat);
  if (s.peer != "colmap" && s.peer != "none") {
    r.Fail(root["peer"], "peer",
           "must be colmap or none, not '" + s.peer + "'");
  }
  if (const YAML::Node methods = root["methods"]) {
    s.methods = ReadMethods(r, methods);
  }
  const auto colmap =
      std::find_if(s.methods.begin(), s.methods.end(),
                   [](const ScenarioMethod& m) { return m.name == "colmap"; });
  if (colmap != s.methods.end()) s.peer = "colmap";
  if (s.peer == "colmap" && colmap == s.methods.end()) {
    s.methods.emplace_back("colmap");
  }
  try {
    s.Check();
  } catch (const ConfigError& e) {
    throw FileError(file.string(), e.what());
  }
  return s;
}

Scenario ReadScenario(const std::filesystem::path& path) {
  return ParseScenario(ReadFile(path), path);
}

}  // namespace vl
