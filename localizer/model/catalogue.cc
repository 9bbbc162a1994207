#include "localizer/model/catalogue.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <unordered_set>

#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_lock.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

constexpr const char* kIndexName = "catalogue.csv";
// The index's first line, then its version.
constexpr const char* kMagic = "# vl model catalogue, version ";
constexpr const char* kLockName = "catalogue.lock";
constexpr int kIndexVersion = 2;
// Outlines are simplified to this many vertices so that the index stays
// small (it is read whole by every lookup) whatever the survey's shape.
constexpr std::size_t kMaxOutlineVertices = 16;

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a,
             const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Whether b turns left of the line o -> a by more than kHullTolerance_m (a
// vertex within it of its neighbours' chord is dropped, so a straight survey
// is a line even after rounding and projection).
constexpr double kHullTolerance_m = 0.01;
bool LeftTurn(const Eigen::Vector2d& o, const Eigen::Vector2d& a,
              const Eigen::Vector2d& b) {
  return Cross(o, a, b) > kHullTolerance_m * (b - o).norm();
}

// Andrew's monotone chain: the convex hull, counter-clockwise, without
// collinear vertices (one vertex for coincident points, two for a line).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // Lower chain.
    while (k >= 2 && !LeftTurn(hull[k - 2], hull[k - 1], p[i])) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // Upper.
    while (k >= lower && !LeftTurn(hull[k - 2], hull[k - 1], p[i])) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);  // The last vertex repeats the first.
  return hull;
}

// Drops the vertex spanning the smallest triangle with its neighbours until
// at most kMaxOutlineVertices remain (the hull shrinks by the least area).
void SimplifyOutline(std::vector<Eigen::Vector2d>* outline) {
  while (outline->size() > kMaxOutlineVertices) {
    const std::size_t n = outline->size();
    std::size_t drop = 0;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double area = std::abs(Cross(
          (*outline)[(i + n - 1) % n], (*outline)[i], (*outline)[(i + 1) % n]));
      if (area < least) {
        least = area;
        drop = i;
      }
    }
    outline->erase(outline->begin() + static_cast<long>(drop));
  }
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t =
      len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Distance from p to a convex counter-clockwise polygon (0 inside).
double DistanceToOutline(const std::vector<Eigen::Vector2d>& outline,
                         const Eigen::Vector2d& p) {
  const std::size_t n = outline.size();
  if (n == 1) return (outline[0] - p).norm();
  bool inside = n >= 3;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = outline[i];
    const Eigen::Vector2d& b = outline[(i + 1) % n];
    if (Cross(a, b, p) < 0) inside = false;
    d = std::min(d, DistanceToSegment(p, a, b));
  }
  return inside ? 0.0 : d;
}

// Camera centres of the mapped frames in the world (ENU about the geo
// origin), or the points when the model keeps no frames.
std::vector<Eigen::Vector3d> SurveyPositions(const Model& model) {
  std::vector<Eigen::Vector3d> out;
  for (const ModelFrame& f : model.frames) {
    out.push_back(model.world_from_model *
                  f.cam_from_model.Inverse().translation);
  }
  if (out.empty()) {
    for (std::size_t i = 0; i < model.points.size(); ++i)
      out.push_back(model.WorldPoint(i));
  }
  std::erase_if(out, [](const Eigen::Vector3d& p) { return !p.allFinite(); });
  return out;
}

// Distances about a model's centre are measured on the azimuthal equidistant
// projection: exact from the centre at any range (a query 1000 km away is
// reported 1000 km away), and within millimetres of the tangent plane across
// a survey of a few km.
const GeographicLib::Geodesic& Wgs84() {
  return GeographicLib::Geodesic::WGS84();
}

// A lower bound on the distance from `where` to an area (great circle to its
// centre, less its radius and the sphere's error), cheap enough to skip far
// models before projecting.
double LowerBoundToArea(const CoverageArea& area, const GeoPoint& where) {
  constexpr double kEarthRadius_m = 6371008.8;
  constexpr double kDeg = M_PI / 180.0;
  const double dlat = (where.lat - area.centre.lat) * kDeg;
  const double dlon = (where.lon - area.centre.lon) * kDeg;
  const double h = std::sin(dlat / 2) * std::sin(dlat / 2) +
                   std::cos(where.lat * kDeg) *
                       std::cos(area.centre.lat * kDeg) * std::sin(dlon / 2) *
                       std::sin(dlon / 2);
  const double great_circle =
      2.0 * kEarthRadius_m * std::asin(std::min(1.0, std::sqrt(h)));
  return 0.99 * great_circle - area.radius_m;  // Sphere vs WGS84: < 0.6%.
}

std::string Fixed(double x, int decimals) {
  char text[64];
  // + 0.0 turns -0 into 0, so that no "-0.0" is written.
  std::snprintf(text, sizeof(text), "%.*f", decimals, x + 0.0);
  return text;
}

// The outline as one field, "e n e n ...", decimetres.
std::string OutlineText(const std::vector<Eigen::Vector2d>& outline) {
  std::string text;
  for (const Eigen::Vector2d& v : outline) {
    for (const double x : {v.x(), v.y()}) {
      if (!text.empty()) text += ' ';
      text += Fixed(std::round(x * 10.0) / 10.0, 1);
    }
  }
  return text;
}

std::optional<std::vector<Eigen::Vector2d>> OutlineFromText(
    const std::string& text) {
  std::vector<double> numbers;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    if (*p == ' ') {
      ++p;
      continue;
    }
    double x = 0.0;
    const auto [next, ec] = std::from_chars(p, end, x);
    if (ec != std::errc() || !std::isfinite(x)) return std::nullopt;
    numbers.push_back(x);
    p = next;
  }
  if (numbers.empty() || numbers.size() % 2 != 0) return std::nullopt;
  std::vector<Eigen::Vector2d> outline;
  for (std::size_t i = 0; i < numbers.size(); i += 2)
    outline.emplace_back(numbers[i], numbers[i + 1]);
  return outline;
}

// The index's last line.
std::string Trailer(std::size_t models) {
  return "# end of index: " + std::to_string(models) + " models\n";
}

bool PlainName(const std::string& name) {
  return !name.empty() && name[0] != '.' && fs::path(name).filename() == name;
}

const std::vector<std::string> kColumns = {
    "name",        "file",       "bytes",      "crc32",      "points",
    "descriptors", "frames",     "origin_lat", "origin_lon", "origin_alt",
    "centre_lat",  "centre_lon", "centre_alt", "radius_m",   "outline_m"};

std::vector<std::string> ToRow(const CatalogueEntry& e, const fs::path& dir) {
  char crc[9];
  std::snprintf(crc, sizeof(crc), "%08x", e.crc32);
  std::vector<std::string> row = {e.name,
                                  fs::relative(e.file, dir).generic_string(),
                                  std::to_string(e.bytes),
                                  crc,
                                  std::to_string(e.points),
                                  std::to_string(e.descriptors),
                                  std::to_string(e.frames)};
  // 1e-7 degrees is 1 cm.
  for (const std::optional<GeoPoint>& g :
       {e.geo_origin, e.coverage ? std::optional(e.coverage->centre)
                                 : std::optional<GeoPoint>()}) {
    row.push_back(g ? Fixed(g->lat, 7) : "");
    row.push_back(g ? Fixed(g->lon, 7) : "");
    row.push_back(g ? Fixed(g->alt, 2) : "");
  }
  row.push_back(e.coverage ? Fixed(e.coverage->radius_m, 2) : "");
  row.push_back(e.coverage ? OutlineText(e.coverage->outline) : "");
  return row;
}

// Reads row fields of an index already checked to have kColumns in order.
class RowReader {
 public:
  RowReader(const CsvTable& table, const CsvRow& row)
      : table_(table), row_(row) {}

  const std::string& Text(int column) const {
    return table_.Text(row_, column);
  }
  long Count(int column) const {
    const double x = table_.Number(row_, column);
    if (x < 0 || x != std::floor(x)) Fail(column, "a count");
    return static_cast<long>(x);
  }
  double Length(int column) const {
    const double x = table_.Number(row_, column);
    if (x < 0) Fail(column, "a length in metres");
    return x;
  }
  // Columns `column`.. +2 as lat, lon, alt; nullopt when all three are empty.
  std::optional<GeoPoint> Geo(int column) const {
    if (Text(column).empty() && Text(column + 1).empty() &&
        Text(column + 2).empty()) {
      return std::nullopt;
    }
    const GeoPoint g{table_.Number(row_, column),
                     table_.Number(row_, column + 1),
                     table_.Number(row_, column + 2)};
    if (!(std::abs(g.lat) <= 90.0 && std::abs(g.lon) <= 180.0))
      Fail(column, "a WGS84 position");
    return g;
  }
  [[noreturn]] void Fail(int column, const std::string& expected) const {
    throw FileError(table_.file().string(),
                    "line " + std::to_string(row_.line) + ", column " +
                        kColumns[column] + ": '" + Text(column) + "' is not " +
                        expected);
  }

 private:
  const CsvTable& table_;
  const CsvRow& row_;
};

CatalogueEntry EntryFromRow(const RowReader& r, const fs::path& dir) {
  CatalogueEntry e;
  e.name = r.Text(0);
  if (!PlainName(e.name)) r.Fail(0, "a plain file name");
  e.file = dir / r.Text(1);
  e.bytes = r.Count(2);
  const std::string& crc = r.Text(3);
  char* end = nullptr;
  e.crc32 = static_cast<uint32_t>(std::strtoul(crc.c_str(), &end, 16));
  if (crc.size() != 8 || end != crc.c_str() + 8) r.Fail(3, "8 hex digits");
  e.points = r.Count(4);
  e.descriptors = r.Count(5);
  e.frames = r.Count(6);
  e.geo_origin = r.Geo(7);
  if (const std::optional<GeoPoint> centre = r.Geo(10)) {
    CoverageArea area;
    area.centre = *centre;
    area.radius_m = r.Length(13);
    const auto outline = OutlineFromText(r.Text(14));
    if (!outline) r.Fail(14, "east/north pairs in metres");
    area.outline = *outline;
    e.coverage = std::move(area);
  }
  return e;
}

}  // namespace

std::optional<CoverageArea> ModelCoverage(const Model& model) {
  if (!model.geo_origin) return std::nullopt;
  const std::vector<Eigen::Vector3d> enu = SurveyPositions(model);
  if (enu.empty()) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : enu)
    mean += p / static_cast<double>(enu.size());
  const GeoPoint& o = *model.geo_origin;
  const GeographicLib::LocalCartesian origin(o.lat, o.lon, o.alt);
  CoverageArea area;
  origin.Reverse(mean.x(), mean.y(), mean.z(), area.centre.lat, area.centre.lon,
                 area.centre.alt);
  const GeographicLib::AzimuthalEquidistant projection(Wgs84());
  std::vector<Eigen::Vector2d> horizontal;
  for (const Eigen::Vector3d& p : enu) {
    double lat, lon, alt, x, y, azimuth, scale;
    origin.Reverse(p.x(), p.y(), p.z(), lat, lon, alt);
    projection.Forward(area.centre.lat, area.centre.lon, lat, lon, x, y,
                       azimuth, scale);
    horizontal.emplace_back(x, y);
  }
  area.outline = ConvexHull(std::move(horizontal));
  SimplifyOutline(&area.outline);
  for (const Eigen::Vector2d& v : area.outline)
    area.radius_m = std::max(area.radius_m, v.norm());
  return area;
}

double DistanceToArea(const CoverageArea& area, const GeoPoint& where) {
  double x, y, azimuth, scale;
  GeographicLib::AzimuthalEquidistant(Wgs84()).Forward(
      area.centre.lat, area.centre.lon, where.lat, where.lon, x, y, azimuth,
      scale);
  return DistanceToOutline(area.outline, Eigen::Vector2d(x, y));
}

ModelCatalogue::ModelCatalogue(fs::path dir) : dir_(fs::absolute(dir)) {
  Load();
}

fs::path ModelCatalogue::index_path() const { return dir_ / kIndexName; }

void ModelCatalogue::Load() {
  entries_.clear();
  const fs::path index = index_path();
  if (!fs::exists(index)) return;
  const std::string text = ReadFile(index);
  const std::string first = text.substr(0, text.find('\n'));
  if (first.rfind(kMagic, 0) != 0) {
    throw FileError(index.string(),
                    "not a vl model catalogue index (its "
                    "first line is not '" +
                        std::string(kMagic) + "N')");
  }
  if (first != kMagic + std::to_string(kIndexVersion)) {
    throw FileError(index.string(),
                    "catalogue index '" + first +
                        "' is not supported (this vl reads version " +
                        std::to_string(kIndexVersion) + ")");
  }
  // The last line counts the rows: an index cut short (a full disk under a
  // non-atomic copy, a bad sector) still parses as CSV, but not with it.
  const std::size_t last =
      text.rfind('\n', text.size() >= 2 ? text.size() - 2 : 0);
  const std::string trailer =
      last == std::string::npos ? std::string() : text.substr(last + 1);
  const CsvTable table = ParseCsv(text, index);
  const std::string expected = Trailer(table.rows().size());
  if (trailer != expected) {
    throw FileError(index.string(),
                    "corrupt catalogue index: its last line is not '" +
                        expected.substr(0, expected.size() - 1) +
                        "' (cut short?)");
  }
  if (table.header() != kColumns) {
    throw FileError(index.string(),
                    "corrupt catalogue index: its header "
                    "is not the catalogue's columns");
  }
  std::unordered_set<std::string> names;
  entries_.reserve(table.rows().size());
  for (const CsvRow& row : table.rows()) {
    CatalogueEntry e = EntryFromRow(RowReader(table, row), dir_);
    if (!names.insert(e.name).second) {
      throw FileError(index.string(), "line " + std::to_string(row.line) +
                                          ": model '" + e.name +
                                          "' is listed twice");
    }
    entries_.push_back(std::move(e));
  }
}

void ModelCatalogue::Save() const {
  CsvWriter writer(kColumns);
  for (const CatalogueEntry& e : entries_) writer.AddRow(ToRow(e, dir_));
  WriteFileAtomic(index_path(), kMagic + std::to_string(kIndexVersion) + "\n" +
                                    writer.text() + Trailer(entries_.size()));
}

CatalogueEntry ModelCatalogue::Store(const std::string& name,
                                     const std::string& bytes,
                                     const Model& model) {
  CatalogueEntry e;
  e.name = name;
  e.file = dir_ / (name + ".vlm");
  WriteFileAtomic(e.file, bytes);
  e.geo_origin = model.geo_origin;
  e.coverage = ModelCoverage(model);
  e.points = static_cast<long>(model.points.size());
  e.descriptors = static_cast<long>(model.descriptors.rows());
  e.frames = static_cast<long>(model.frames.size());
  e.bytes = static_cast<long>(bytes.size());
  e.crc32 = Crc32(bytes.data(), bytes.size());
  std::erase_if(entries_,
                [&](const CatalogueEntry& x) { return x.name == name; });
  entries_.push_back(e);
  return e;
}

std::vector<CatalogueEntry> ModelCatalogue::AddFiles(
    const std::vector<FileToAdd>& models) {
  for (const FileToAdd& m : models) {
    CheckOption(PlainName(m.name), "catalogue: model name '" + m.name +
                                       "' must be a plain file name");
  }
  EnsureWritableDirectory(dir_);
  const FileLock lock(dir_ / kLockName);
  Load();  // Under the lock: what other writers have added meanwhile.
  std::vector<CatalogueEntry> added;
  for (const FileToAdd& m : models) {
    const std::string bytes = ReadFile(m.file);
    added.push_back(Store(m.name, bytes, ParseModel(bytes, m.file.string())));
  }
  Save();
  return added;
}

CatalogueEntry ModelCatalogue::AddFile(const fs::path& model_file,
                                       const std::string& name) {
  return AddFiles({FileToAdd{model_file, name}}).front();
}

CatalogueEntry ModelCatalogue::Add(const std::string& name,
                                   const Model& model) {
  CheckOption(PlainName(name),
              "catalogue: model name '" + name + "' must be a plain file name");
  const std::string bytes = SerializeModel(model);
  EnsureWritableDirectory(dir_);
  const FileLock lock(dir_ / kLockName);
  Load();
  CatalogueEntry e = Store(name, bytes, model);
  Save();
  return e;
}

bool ModelCatalogue::Remove(const std::string& name) {
  if (!fs::exists(dir_)) return false;
  const FileLock lock(dir_ / kLockName);
  Load();
  const auto it =
      std::find_if(entries_.begin(), entries_.end(),
                   [&](const CatalogueEntry& e) { return e.name == name; });
  if (it == entries_.end()) return false;
  const fs::path file = it->file;
  entries_.erase(it);
  Save();
  // After the index: a crash in between leaves a stray file, never an entry
  // without its model.
  std::error_code ec;
  fs::remove(file, ec);
  return true;
}

std::optional<CatalogueEntry> ModelCatalogue::FindByName(
    const std::string& name) const {
  for (const CatalogueEntry& e : entries_) {
    if (e.name == name) return e;
  }
  return std::nullopt;
}

std::vector<CatalogueMatch> ModelCatalogue::FindNear(const GeoPoint& where,
                                                     double radius_m) const {
  std::vector<CatalogueMatch> out;
  for (const CatalogueEntry& e : entries_) {
    if (!e.coverage || LowerBoundToArea(*e.coverage, where) > radius_m)
      continue;
    const double d = DistanceToArea(*e.coverage, where);
    if (d <= radius_m) out.push_back(CatalogueMatch{e, d});
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.distance_m < b.distance_m;
  });
  return out;
}

std::optional<CatalogueMatch> ModelCatalogue::Nearest(
    const GeoPoint& where) const {
  const std::vector<CatalogueMatch> all =
      FindNear(where, std::numeric_limits<double>::infinity());
  if (all.empty()) return std::nullopt;
  return all.front();
}

void ModelChoiceOptions::Check() const {
  CheckOption(max_distance_m >= 0.0 && std::isfinite(max_distance_m),
              "model choice: max_distance_m must be finite and >= 0");
}

Model LoadCataloguedModel(const CatalogueEntry& entry) {
  const std::string bytes = ReadFile(entry.file);
  const uint32_t crc = Crc32(bytes.data(), bytes.size());
  if (static_cast<long>(bytes.size()) != entry.bytes || crc != entry.crc32) {
    char what[160];
    std::snprintf(what, sizeof(what),
                  "%zu bytes, crc32 %08x, but the catalogue indexed %ld bytes, "
                  "crc32 %08x: the model changed or is damaged",
                  bytes.size(), crc, entry.bytes, entry.crc32);
    throw FileError(entry.file.string(), what);
  }
  return ParseModel(bytes, entry.file.string());
}

CatalogueMatch ChooseModel(const ModelCatalogue& catalogue,
                           const GeoPoint& where,
                           const ModelChoiceOptions& options) {
  options.Check();
  char at[64];
  std::snprintf(at, sizeof(at), "%.6f,%.6f", where.lat, where.lon);
  const std::optional<CatalogueMatch> nearest = catalogue.Nearest(where);
  if (!nearest) {
    throw ConfigError("catalogue " + catalogue.dir().string() +
                      ": no model has a coverage area (none is Earth-aligned "
                      "with a geo origin) to choose one at " +
                      at);
  }
  if (nearest->distance_m > options.max_distance_m) {
    char distance[32];
    std::snprintf(distance, sizeof(distance), "%.0f", nearest->distance_m);
    throw ConfigError(
        "catalogue " + catalogue.dir().string() + ": no model covers " + at +
        ": the nearest, '" + nearest->entry.name + "', is " + distance +
        " m away (more than " +
        std::to_string(static_cast<int>(options.max_distance_m)) + " m)");
  }
  return *nearest;
}

}  // namespace vl
