#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/geo/geo_point.h"
#include "localizer/model/model.h"

namespace vl {

// Where a model's survey went: the convex hull of its camera centres,
// horizontally, on the azimuthal equidistant projection about `centre` (east,
// north metres; distances from the centre are exact geodesics). A model
// covers the places its survey camera passed through.
struct CoverageArea {
  GeoPoint centre;        // WGS84: mean of the camera centres (alt: theirs).
  double radius_m = 0.0;  // Farthest outline vertex from centre, metres.
  // Hull vertices, counter-clockwise, (east, north) metres about centre; one
  // vertex for a single position, two for a straight line; simplified to at
  // most 16 vertices.
  std::vector<Eigen::Vector2d> outline;
};

// The coverage of an Earth-aligned model (world = local ENU about its geo
// origin, as vl-build writes it): from its mapped survey frames' camera
// centres, or its points when it keeps no frames. nullopt without a geo
// origin or without any frame or point.
std::optional<CoverageArea> ModelCoverage(const Model& model);

// The horizontal distance from `where` to the area, metres (0 inside it).
double DistanceToArea(const CoverageArea& area, const GeoPoint& where);

struct CatalogueEntry {
  std::string name;
  std::filesystem::path file;  // Absolute once read; stored relative.
  std::optional<GeoPoint> geo_origin;
  std::optional<CoverageArea> coverage;  // nullopt: not findable by place.
  long points = 0;
  long descriptors = 0;
  long frames = 0;     // Mapped survey frames kept in the model.
  long bytes = 0;      // Model file size.
  uint32_t crc32 = 0;  // CRC-32 (IEEE) of the whole model file.
};

struct CatalogueMatch {
  CatalogueEntry entry;
  double distance_m = 0.0;  // From the query position to entry's area.
};

// A folder of models with an index, `catalogue.csv`: the line
// "# vl model catalogue, version 2", then a CSV table (localizer/base/csv.h),
// one model per row, with the columns
//   name, file (relative to the folder), bytes, crc32 (8 hex digits),
//   points, descriptors, frames,
//   origin_lat, origin_lon, origin_alt (the geo origin; empty if none),
//   centre_lat, centre_lon, centre_alt, radius_m,
//   outline_m ("east north east north ...": the coverage area; empty if none)
// (degrees WGS84, metres), and the last line "# end of index: N models", so
// that an index cut short is found out. A spreadsheet or a GIS reads it as
// it is.
// Models are found by name or by a coarse WGS84 position (the distance to
// their coverage areas). A table, not JSON: a lookup reads the whole index,
// and 1000 models parse several times faster this way.
//
// Readers never lock: the index is replaced atomically, so a reader sees the
// old or the new index, never a mix. Writers (Add, AddFile, Remove) take an
// exclusive flock on `catalogue.lock` in the folder and re-read the index
// under it, so two processes adding at once both land. A corrupt index is a
// FileError naming it, and no writer replaces it.
class ModelCatalogue {
 public:
  // Reads dir/catalogue.csv, or starts an empty catalogue if there is none.
  // Throws FileError for an unreadable or malformed index.
  explicit ModelCatalogue(std::filesystem::path dir);

  // Copies the model file (checked: it must load) into the folder as
  // <name>.vlm and (re)indexes it under `name`. Throws ConfigError for a
  // name that is empty or not a plain file name, FileError for a bad model.
  CatalogueEntry AddFile(const std::filesystem::path& model_file,
                         const std::string& name);
  // Several at once, under one lock and one index write (in order; a later
  // one of the same name replaces an earlier one). A bad file stops it before
  // the index is written: copies made so far stay as stray files.
  struct FileToAdd {
    std::filesystem::path file;
    std::string name;
  };
  std::vector<CatalogueEntry> AddFiles(const std::vector<FileToAdd>& models);
  // Saves `model` into the folder as <name>.vlm and (re)indexes it.
  CatalogueEntry Add(const std::string& name, const Model& model);
  // Drops the entry and its file; false if there is no such entry.
  bool Remove(const std::string& name);

  std::optional<CatalogueEntry> FindByName(const std::string& name) const;
  // Entries whose coverage area lies within radius_m (metres) of `where`,
  // nearest first; entries without coverage are never found this way.
  std::vector<CatalogueMatch> FindNear(const GeoPoint& where,
                                       double radius_m) const;
  // The entry with coverage nearest to `where`, at any distance.
  std::optional<CatalogueMatch> Nearest(const GeoPoint& where) const;

  const std::vector<CatalogueEntry>& entries() const { return entries_; }
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path index_path() const;

 private:
  void Load();
  void Save() const;
  // Writes the model bytes into the folder and replaces or appends its entry
  // (the caller holds the lock and saves the index).
  CatalogueEntry Store(const std::string& name, const std::string& bytes,
                       const Model& model);

  std::filesystem::path dir_;
  std::vector<CatalogueEntry> entries_;
};

// The entry's model, loaded once its file is checked to be the one indexed
// (same size and CRC-32): a model replaced or damaged since it was added is a
// FileError naming the file.
Model LoadCataloguedModel(const CatalogueEntry& entry);

// How a query picks its model from a catalogue.
struct ModelChoiceOptions {
  // A query this close to a model's coverage area is in it: consumer GPS is
  // off by 5-10 m, and a device may stand beside the surveyed path.
  double max_distance_m = 30.0;  // Metres.

  void Check() const;
};

// The model whose coverage area is nearest `where`, if within
// max_distance_m. Throws ConfigError naming the nearest model and its
// distance when none is (or saying that no model of the catalogue has a
// coverage area).
CatalogueMatch ChooseModel(const ModelCatalogue& catalogue,
                           const GeoPoint& where,
                           const ModelChoiceOptions& options = {});

}  // namespace vl
