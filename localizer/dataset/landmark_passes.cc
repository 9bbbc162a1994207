#include "localizer/dataset/landmark_passes.h"

#include <set>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"

namespace vl {

std::vector<ClickRow> ReadClickRows(const std::filesystem::path& path) {
  const CsvTable table = ReadCsv(path);
  table.RequireColumns({"t"});
  const int t_col = table.Column("t");
  const int c_col = table.Column("confidence");
  std::vector<ClickRow> clicks;
  for (const CsvRow& row : table.rows()) {
    ClickRow c;
    c.t = table.Number(row, t_col);
    if (c_col >= 0) c.confidence = table.Number(row, c_col);
    const std::string line = "line " + std::to_string(row.line);
    if (c.t < 0) throw FileError(path.string(), line + ": negative time");
    if (!clicks.empty() && c.t <= clicks.back().t) {
      throw FileError(path.string(), line + ": times must increase");
    }
    clicks.push_back(c);
  }
  return clicks;
}

std::vector<LandmarkPass> ReadLandmarkPasses(const DatasetManifest& manifest) {
  if (manifest.landmarks.empty()) {
    throw ConfigError(manifest.file.string() + " names no landmarks");
  }
  if (manifest.survey.clicks.empty()) {
    throw ConfigError(manifest.file.string() +
                      " names no survey clicks (survey.clicks)");
  }
  const CsvTable table = ReadCsv(manifest.landmarks);
  table.RequireColumns({"id"});
  const int id_col = table.Column("id");
  const std::vector<ClickRow> clicks = ReadClickRows(manifest.survey.clicks);
  if (static_cast<int>(clicks.size()) != table.size()) {
    throw FileError(manifest.survey.clicks.string(),
                    std::to_string(clicks.size()) + " clicks, but " +
                        manifest.landmarks.string() + " has " +
                        std::to_string(table.size()) +
                        " landmarks (one click per landmark, in order)");
  }
  std::vector<LandmarkPass> passes;
  std::set<std::string> seen;
  for (int i = 0; i < table.size(); ++i) {
    const CsvRow& row = table.rows()[i];
    const std::string& id = table.Text(row, id_col);
    if (id.empty() || !seen.insert(id).second) {
      throw FileError(manifest.landmarks.string(),
                      "line " + std::to_string(row.line) +
                          (id.empty() ? ": empty id" : ": repeated id " + id));
    }
    passes.push_back({id, clicks[i].t});
  }
  return passes;
}

}  // namespace vl
