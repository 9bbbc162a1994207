#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "localizer/geo/geo_point.h"

namespace vl {

// A video (file or image folder) and its ground truth.
struct Sequence {
  std::string name;             // Query name; "survey" for the survey.
  std::filesystem::path video;  // Video file or image folder (absolute).
  std::filesystem::path
      times;         // Times file for an image folder; empty if none.
  double fps = 0.0;  // Frames per second; 0 = take it from the video.
  std::filesystem::path ground_truth;  // TUM file; empty if none.
  std::filesystem::path gps;           // GPX track; empty if none.
  // CLICKS.csv: the k-th click is the walker passing the k-th landmark of
  // the manifest's landmarks; empty if none.
  std::filesystem::path clicks;
  std::string kind = "continuous";  // "continuous" or "intermittent".
};

struct MarksSurvey {
  std::filesystem::path photos;  // Folder of still photos.
  double spacing_m = 1.524;      // Distance between chalk marks, metres.
  std::filesystem::path path;    // Path polyline CSV.
};

// dataset.yaml (docs/dataset.md). Paths are stored absolute after reading
// (resolved against the manifest's folder) and written relative to it.
struct DatasetManifest {
  std::filesystem::path file;  // The manifest itself (absolute), set on read.
  std::string name;
  std::filesystem::path camera;
  std::optional<GeoPoint> geo_origin;
  Sequence survey;
  std::vector<Sequence> queries;
  std::filesystem::path control_points;  // Empty if none.
  std::filesystem::path landmarks;       // Empty if none.
  std::optional<MarksSurvey> marks;

  // The query named `name`; throws ConfigError listing the names otherwise.
  const Sequence& Query(const std::string& name) const;
};

// Throws FileError naming the file and the key (and its line) for a missing
// required key, a wrong type, an unknown key or a referenced file that does
// not exist.
DatasetManifest ReadDatasetManifest(const std::filesystem::path& path);
// Writes atomically; paths are made relative to the manifest's folder.
void WriteDatasetManifest(const std::filesystem::path& path,
                          const DatasetManifest& manifest);

}  // namespace vl
