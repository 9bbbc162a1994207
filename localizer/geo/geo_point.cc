#include "localizer/geo/geo_point.h"

#include <cmath>

#include "localizer/base/error.h"

namespace vl {

void CheckGeoPoint(const GeoPoint& p, const std::string& what) {
  CheckOption(
      std::isfinite(p.lat) && std::isfinite(p.lon) && std::isfinite(p.alt),
      what + ": coordinates must be finite");
  CheckOption(
      p.lat >= -90.0 && p.lat <= 90.0,
      what + ": latitude " + std::to_string(p.lat) + " is outside [-90, 90]");
  CheckOption(p.lon >= -180.0 && p.lon <= 180.0, what + ": longitude " +
                                                     std::to_string(p.lon) +
                                                     " is outside [-180, 180]");
}

}  // namespace vl
