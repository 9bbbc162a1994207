#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "localizer/dataset/manifest.h"
#include "localizer/model/model.h"

namespace vl {

struct CatalogueEntry {
  std::string name;
  std::filesystem::path
      file;  // Absolute once read; stored relative to the folder.
  std::optional<GeoPoint> geo_origin;
  long points = 0;
  long descriptors = 0;
  long bytes = 0;  // Model file size.
};

// A folder of models with an index, `catalogue.json`:
//   {"version": 1, "models": [{"name", "file", "geo_origin": {lat, lon, alt} |
//    null, "points", "descriptors", "bytes"}, ...]}
// found by name or by a coarse WGS84 position (the nearest geo origin within
// a radius, by geodesic distance on WGS84).
class ModelCatalogue {
 public:
  // Reads dir/catalogue.json, or starts an empty catalogue if there is none.
  // Throws FileError for an unreadable or malformed index.
  explicit ModelCatalogue(std::filesystem::path dir);

  // Saves `model` as dir/<name>.vlm and (re)indexes it under `name`; the index
  // is rewritten atomically. Throws ConfigError for a name that is empty or
  // not a plain file name.
  CatalogueEntry Add(const std::string& name, const Model& model);
  // Indexes a model file that is already inside the folder.
  CatalogueEntry AddFile(const std::string& name,
                         const std::filesystem::path& file);

  std::optional<CatalogueEntry> FindByName(const std::string& name) const;
  // The entry whose geo origin is nearest to `where`, if within radius_m
  // (metres); models without a geo origin are never found this way.
  std::optional<CatalogueEntry> FindNearest(const GeoPoint& where,
                                            double radius_m,
                                            double* distance_m = nullptr) const;

  const std::vector<CatalogueEntry>& entries() const { return entries_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void Save() const;
  CatalogueEntry Index(const std::string& name,
                       const std::filesystem::path& file, const Model& model);

  std::filesystem::path dir_;
  std::vector<CatalogueEntry> entries_;
};

}  // namespace vl
