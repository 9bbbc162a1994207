#include "localizer/dataset/manifest.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

std::string LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? std::string()
                       : " (line " + std::to_string(mark.line + 1) + ")";
}

// Reads one manifest; `key` paths are dotted ("queries[1].video") for messages.
class Reader {
 public:
  Reader(fs::path file) : file_(std::move(file)), dir_(file_.parent_path()) {}

  [[noreturn]] void Fail(const std::string& key, const YAML::Node& node,
                         const std::string& problem) const {
    throw FileError(file_.string(),
                    "key '" + key + "'" + LineOf(node) + ": " + problem);
  }

  void CheckMap(const YAML::Node& node, const std::string& key,
                const std::set<std::string>& known) const {
    if (!node.IsMap()) Fail(key, node, "expected a map");
    for (const auto& entry : node) {
      const std::string name = entry.first.Scalar();
      if (known.count(name) == 0) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(Join(key, name), entry.first,
             "unknown key (expected one of " + list + ")");
      }
    }
  }

  static std::string Join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  // Present and not null.
  static bool Has(const YAML::Node& map, const std::string& key) {
    const YAML::Node node = map[key];
    return node && !node.IsNull();
  }

  YAML::Node Required(const YAML::Node& map, const std::string& parent,
                      const std::string& key) const {
    if (!Has(map, key)) Fail(Join(parent, key), map, "missing required key");
    return map[key];
  }

  template <typename T>
  T As(const YAML::Node& node, const std::string& key,
       const std::string& type) const {
    if (!node.IsScalar()) Fail(key, node, "expected " + type);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(key, node, "expected " + type + ", got '" + node.Scalar() + "'");
    }
  }

  std::string String(const YAML::Node& map, const std::string& parent,
                     const std::string& key) const {
    return As<std::string>(Required(map, parent, key), Join(parent, key),
                           "a string");
  }

  double Number(const YAML::Node& map, const std::string& parent,
                const std::string& key) const {
    return As<double>(Required(map, parent, key), Join(parent, key),
                      "a number");
  }

  // A referenced file or folder, resolved against the manifest's folder; it
  // must exist.
  fs::path Path(const YAML::Node& map, const std::string& parent,
                const std::string& key) const {
    const YAML::Node node = Required(map, parent, key);
    const fs::path relative =
        As<std::string>(node, Join(parent, key), "a path");
    const fs::path path = (dir_ / relative).lexically_normal();
    std::error_code ec;
    if (!fs::exists(path, ec))
      Fail(Join(parent, key), node, path.string() + " does not exist");
    return path;
  }

  fs::path OptionalPath(const YAML::Node& map, const std::string& parent,
                        const std::string& key) const {
    return Has(map, key) ? Path(map, parent, key) : fs::path();
  }

  Sequence ReadSequence(const YAML::Node& node, const std::string& key,
                        bool survey) const {
    std::set<std::string> known = {"video", "times", "fps",   "ground_truth",
                                   "gps",   "kind",  "clicks"};
    if (!survey) known.insert("name");
    CheckMap(node, key, known);
    Sequence s;
    s.name = survey ? "survey" : String(node, key, "name");
    s.video = Path(node, key, "video");
    s.times = OptionalPath(node, key, "times");
    if (Has(node, "fps")) {
      s.fps = Number(node, key, "fps");
      if (!(s.fps >= 0.0))
        Fail(Join(key, "fps"), node["fps"], "must not be negative");
    }
    s.ground_truth = OptionalPath(node, key, "ground_truth");
    s.gps = OptionalPath(node, key, "gps");
    s.clicks = OptionalPath(node, key, "clicks");
    if (Has(node, "kind")) {
      s.kind = String(node, key, "kind");
      if (s.kind != "continuous" && s.kind != "intermittent") {
        Fail(Join(key, "kind"), node["kind"],
             "'" + s.kind + "' is neither 'continuous' nor 'intermittent'");
      }
    }
    return s;
  }

  DatasetManifest Read() const {
    YAML::Node root;
    try {
      root = YAML::Load(ReadFile(file_));
    } catch (const YAML::Exception& e) {
      throw FileError(file_.string(), "not valid YAML: " + e.msg + " (line " +
                                          std::to_string(e.mark.line + 1) +
                                          ")");
    }
    if (!root.IsMap())
      throw FileError(file_.string(), "expected a map at the top level");
    CheckMap(root, "",
             {"name", "camera", "geo_origin", "survey", "queries",
              "control_points", "landmarks", "marks"});
    DatasetManifest m;
    m.file = file_;
    m.name = String(root, "", "name");
    m.camera = Path(root, "", "camera");
    if (Has(root, "geo_origin")) {
      const YAML::Node geo = root["geo_origin"];
      CheckMap(geo, "geo_origin", {"lat", "lon", "alt"});
      GeoPoint p;
      p.lat = Number(geo, "geo_origin", "lat");
      p.lon = Number(geo, "geo_origin", "lon");
      if (Has(geo, "alt")) p.alt = Number(geo, "geo_origin", "alt");
      if (!(p.lat >= -90 && p.lat <= 90))
        Fail("geo_origin.lat", geo["lat"], "out of range");
      if (!(p.lon >= -180 && p.lon <= 180))
        Fail("geo_origin.lon", geo["lon"], "out of range");
      m.geo_origin = p;
    }
    m.survey = ReadSequence(Required(root, "", "survey"), "survey", true);
    if (Has(root, "queries")) {
      const YAML::Node queries = root["queries"];
      if (!queries.IsSequence()) Fail("queries", queries, "expected a list");
      std::set<std::string> names;
      for (std::size_t i = 0; i < queries.size(); ++i) {
        const std::string key = "queries[" + std::to_string(i) + "]";
        Sequence q = ReadSequence(queries[i], key, false);
        if (!names.insert(q.name).second) {
          Fail(key + ".name", queries[i]["name"],
               "duplicate query name '" + q.name + "'");
        }
        m.queries.push_back(std::move(q));
      }
    }
    m.control_points = OptionalPath(root, "", "control_points");
    m.landmarks = OptionalPath(root, "", "landmarks");
    if (Has(root, "marks")) {
      const YAML::Node node = root["marks"];
      CheckMap(node, "marks", {"photos", "spacing_m", "path"});
      MarksSurvey marks;
      marks.photos = Path(node, "marks", "photos");
      if (Has(node, "spacing_m")) {
        marks.spacing_m = Number(node, "marks", "spacing_m");
        if (!(marks.spacing_m > 0))
          Fail("marks.spacing_m", node["spacing_m"], "must be positive");
      }
      marks.path = OptionalPath(node, "marks", "path");
      m.marks = marks;
    }
    return m;
  }

 private:
  fs::path file_;
  fs::path dir_;
};

// `path` (absolute, or relative to the working directory like the manifest's
// own path) relative to the manifest's folder `dir` (absolute).
std::string Relative(const fs::path& path, const fs::path& dir) {
  const fs::path relative =
      fs::absolute(path).lexically_normal().lexically_relative(dir);
  return relative.empty() ? fs::absolute(path).generic_string()
                          : relative.generic_string();
}

void EmitSequence(YAML::Emitter& out, const Sequence& s, const fs::path& dir,
                  bool survey) {
  out << YAML::BeginMap;
  if (!survey) out << YAML::Key << "name" << YAML::Value << s.name;
  out << YAML::Key << "video" << YAML::Value << Relative(s.video, dir);
  if (!s.times.empty())
    out << YAML::Key << "times" << YAML::Value << Relative(s.times, dir);
  if (s.fps > 0) out << YAML::Key << "fps" << YAML::Value << s.fps;
  if (!s.ground_truth.empty()) {
    out << YAML::Key << "ground_truth" << YAML::Value
        << Relative(s.ground_truth, dir);
  }
  if (!s.gps.empty())
    out << YAML::Key << "gps" << YAML::Value << Relative(s.gps, dir);
  if (!s.clicks.empty())
    out << YAML::Key << "clicks" << YAML::Value << Relative(s.clicks, dir);
  out << YAML::Key << "kind" << YAML::Value << s.kind;
  out << YAML::EndMap;
}

}  // namespace

const Sequence& DatasetManifest::Query(const std::string& query_name) const {
  std::string names;
  for (const Sequence& q : queries) {
    if (q.name == query_name) return q;
    names += (names.empty() ? "" : ", ") + q.name;
  }
  throw ConfigError("dataset '" + name + "' has no query '" + query_name +
                    "' (it has: " + (names.empty() ? "none" : names) + ")");
}

DatasetManifest ReadDatasetManifest(const fs::path& path) {
  return Reader(fs::absolute(path).lexically_normal()).Read();
}

void WriteDatasetManifest(const fs::path& path,
                          const DatasetManifest& manifest) {
  const fs::path dir = fs::absolute(path).lexically_normal().parent_path();
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << manifest.name;
  out << YAML::Key << "camera" << YAML::Value << Relative(manifest.camera, dir);
  if (manifest.geo_origin) {
    out << YAML::Key << "geo_origin" << YAML::Value << YAML::Flow
        << YAML::BeginMap;
    out << YAML::Key << "lat" << YAML::Value << manifest.geo_origin->lat;
    out << YAML::Key << "lon" << YAML::Value << manifest.geo_origin->lon;
    out << YAML::Key << "alt" << YAML::Value << manifest.geo_origin->alt;
    out << YAML::EndMap;
  }
  out << YAML::Key << "survey" << YAML::Value;
  EmitSequence(out, manifest.survey, dir, true);
  if (!manifest.queries.empty()) {
    out << YAML::Key << "queries" << YAML::Value << YAML::BeginSeq;
    for (const Sequence& q : manifest.queries) EmitSequence(out, q, dir, false);
    out << YAML::EndSeq;
  }
  if (!manifest.control_points.empty()) {
    out << YAML::Key << "control_points" << YAML::Value
        << Relative(manifest.control_points, dir);
  }
  if (!manifest.landmarks.empty()) {
    out << YAML::Key << "landmarks" << YAML::Value
        << Relative(manifest.landmarks, dir);
  }
  if (manifest.marks) {
    out << YAML::Key << "marks" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "photos" << YAML::Value
        << Relative(manifest.marks->photos, dir);
    out << YAML::Key << "spacing_m" << YAML::Value << manifest.marks->spacing_m;
    if (!manifest.marks->path.empty()) {
      out << YAML::Key << "path" << YAML::Value
          << Relative(manifest.marks->path, dir);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!out.good()) {
    throw FileError(path.string(),
                    "cannot serialise the manifest: " + out.GetLastError());
  }
  WriteFileAtomic(path, std::string(out.c_str()) + "\n");
}

}  // namespace vl
