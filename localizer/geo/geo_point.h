#pragma once

#include <string>

namespace vl {

// WGS84 geodetic coordinates.
struct GeoPoint {
  double lat = 0.0;  // Degrees, north positive.
  double lon = 0.0;  // Degrees, east positive.
  double alt = 0.0;  // Metres above the WGS84 ellipsoid.
};

// Throws ConfigError for latitude outside [-90, 90], longitude outside
// [-180, 180] or non-finite values; `what` names the value in the message.
void CheckGeoPoint(const GeoPoint& p, const std::string& what);

}  // namespace vl
