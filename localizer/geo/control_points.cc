#include "localizer/geo/control_points.h"

#include "localizer/base/csv.h"
#include "localizer/base/error.h"

namespace vl {

std::vector<ControlPoint> ReadControlPoints(const std::filesystem::path& path) {
  const CsvTable table = ReadCsv(path);
  table.RequireColumns({"id", "x", "y", "z", "lat", "lon", "alt"});
  const int id = table.Column("id"), x = table.Column("x"),
            y = table.Column("y"), z = table.Column("z"),
            lat = table.Column("lat"), lon = table.Column("lon"),
            alt = table.Column("alt");
  std::vector<ControlPoint> points;
  for (const CsvRow& row : table.rows()) {
    ControlPoint p;
    p.id = table.Text(row, id);
    p.line = row.line;
    p.xyz = {table.Number(row, x), table.Number(row, y), table.Number(row, z)};
    p.geo = {table.Number(row, lat), table.Number(row, lon),
             table.Number(row, alt)};
    try {
      CheckGeoPoint(p.geo, "control point '" + p.id + "'");
    } catch (const ConfigError& e) {
      throw FileError(path.string(),
                      "line " + std::to_string(row.line) + ": " + e.what());
    }
    points.push_back(p);
  }
  if (points.empty()) throw FileError(path.string(), "no control points");
  return points;
}

}  // namespace vl
