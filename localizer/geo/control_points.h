#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "localizer/geo/geo_point.h"

namespace vl {

// A point whose position is known both in a model's (or world's) frame and
// on the Earth (surveyed, or read off a map).
struct ControlPoint {
  std::string id;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // Model frame, its units.
  GeoPoint geo;
  int line = 0;  // Line of the file it came from (0 if none).
};

// Reads a control-points file (control_points.csv, CONTROL.csv), the one
// parser behind vl-build --align control:FILE and vl-annotate align
// --points, so both accept the same files. The rules:
// - CSV as localizer/base/csv.h reads it: quoted fields, '#' comment lines
//   and blank lines, blanks around fields ignored;
// - the header names the columns id, x, y, z, lat, lon, alt, in any order;
//   other columns are ignored;
// - every row has a field per header column; x, y, z, lat, lon and alt are
//   finite numbers, lat in [-90, 90] degrees, lon in [-180, 180] degrees,
//   alt in metres above the WGS84 ellipsoid;
// - at least one point.
// Throws FileError naming the file, and the line for a bad row.
std::vector<ControlPoint> ReadControlPoints(const std::filesystem::path& path);

}  // namespace vl
