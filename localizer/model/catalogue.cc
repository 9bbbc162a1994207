#include "localizer/model/catalogue.h"

#include <limits>

#include <GeographicLib/Geodesic.hpp>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

constexpr const char* kIndexName = "catalogue.json";

nlohmann::json ToJson(const CatalogueEntry& e,
                      const std::filesystem::path& dir) {
  nlohmann::json j;
  j["name"] = e.name;
  j["file"] = std::filesystem::relative(e.file, dir).generic_string();
  if (e.geo_origin) {
    j["geo_origin"] = {{"lat", e.geo_origin->lat},
                       {"lon", e.geo_origin->lon},
                       {"alt", e.geo_origin->alt}};
  } else {
    j["geo_origin"] = nullptr;
  }
  j["points"] = e.points;
  j["descriptors"] = e.descriptors;
  j["bytes"] = e.bytes;
  return j;
}

}  // namespace

ModelCatalogue::ModelCatalogue(std::filesystem::path dir)
    : dir_(std::move(dir)) {
  dir_ = std::filesystem::absolute(dir_);
  const std::filesystem::path index = dir_ / kIndexName;
  if (!std::filesystem::exists(index)) return;
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(index));
    if (j.at("version").get<int>() != 1) {
      throw FileError(index.string(), "unsupported catalogue version");
    }
    for (const nlohmann::json& m : j.at("models")) {
      CatalogueEntry e;
      e.name = m.at("name").get<std::string>();
      e.file = dir_ / m.at("file").get<std::string>();
      if (!m.at("geo_origin").is_null()) {
        const nlohmann::json& g = m.at("geo_origin");
        e.geo_origin =
            GeoPoint{g.at("lat").get<double>(), g.at("lon").get<double>(),
                     g.at("alt").get<double>()};
      }
      e.points = m.at("points").get<long>();
      e.descriptors = m.at("descriptors").get<long>();
      e.bytes = m.at("bytes").get<long>();
      entries_.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileError(index.string(),
                    std::string("malformed catalogue: ") + e.what());
  }
}

CatalogueEntry ModelCatalogue::Index(const std::string& name,
                                     const std::filesystem::path& file,
                                     const Model& model) {
  CatalogueEntry e;
  e.name = name;
  e.file = std::filesystem::absolute(file);
  e.geo_origin = model.geo_origin;
  e.points = static_cast<long>(model.points.size());
  e.descriptors = static_cast<long>(model.descriptors.rows());
  e.bytes = static_cast<long>(std::filesystem::file_size(file));
  std::erase_if(entries_,
                [&](const CatalogueEntry& x) { return x.name == name; });
  entries_.push_back(e);
  Save();
  return e;
}

CatalogueEntry ModelCatalogue::Add(const std::string& name,
                                   const Model& model) {
  CheckOption(!name.empty() && std::filesystem::path(name).filename() == name &&
                  name != "." && name != "..",
              "catalogue: model name '" + name + "' must be a plain file name");
  EnsureWritableDirectory(dir_);
  const std::filesystem::path file = dir_ / (name + ".vlm");
  SaveModel(file, model);
  return Index(name, file, model);
}

CatalogueEntry ModelCatalogue::AddFile(const std::string& name,
                                       const std::filesystem::path& file) {
  CheckOption(!name.empty(), "catalogue: empty model name");
  return Index(name, file, LoadModel(file));
}

std::optional<CatalogueEntry> ModelCatalogue::FindByName(
    const std::string& name) const {
  for (const CatalogueEntry& e : entries_) {
    if (e.name == name) return e;
  }
  return std::nullopt;
}

std::optional<CatalogueEntry> ModelCatalogue::FindNearest(
    const GeoPoint& where, double radius_m, double* distance_m) const {
  const GeographicLib::Geodesic& geodesic = GeographicLib::Geodesic::WGS84();
  const CatalogueEntry* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const CatalogueEntry& e : entries_) {
    if (!e.geo_origin) continue;
    double d = 0.0;
    geodesic.Inverse(where.lat, where.lon, e.geo_origin->lat, e.geo_origin->lon,
                     d);
    if (d < best_d) {
      best_d = d;
      best = &e;
    }
  }
  if (best == nullptr || best_d > radius_m) return std::nullopt;
  if (distance_m != nullptr) *distance_m = best_d;
  return *best;
}

void ModelCatalogue::Save() const {
  nlohmann::json j;
  j["version"] = 1;
  j["models"] = nlohmann::json::array();
  for (const CatalogueEntry& e : entries_)
    j["models"].push_back(ToJson(e, dir_));
  WriteFileAtomic(dir_ / kIndexName, j.dump(2) + "\n");
}

}  // namespace vl
