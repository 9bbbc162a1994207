#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "localizer/dataset/manifest.h"

namespace vl {

// One row of a CLICKS.csv (docs/outputs.md): `index,t,confidence`.
struct ClickRow {
  double t = 0.0;           // Seconds from the video start.
  double confidence = 1.0;  // In [0, 1]; 1 when the file has no such column.
};

// Reads a CLICKS.csv (a `t` column, optional `confidence`). Throws FileError
// naming the file and line for a time that is negative or does not increase.
std::vector<ClickRow> ReadClickRows(const std::filesystem::path& path);

// The walker passing a landmark of the survey.
struct LandmarkPass {
  std::string id;  // The landmark's id in the manifest's landmarks file.
  double t = 0.0;  // Seconds from the survey start (its click).
};

// The survey's landmark passes (docs/dataset.md): the k-th click of
// survey.clicks is the k-th landmark of `landmarks`, in walking order.
// Throws ConfigError when the manifest has no landmarks or no survey clicks,
// FileError naming the clicks file when the counts differ and naming the
// landmarks file for an empty or repeated id.
std::vector<LandmarkPass> ReadLandmarkPasses(const DatasetManifest& manifest);

}  // namespace vl
