#pragma once

#include <optional>
#include <string>

#include "localizer/geo/geo_point.h"

namespace vl {

// A position given on a command line: "LAT,LON" (degrees) and, if the flag
// takes one, a third number (an altitude or a radius, by the flag).
struct LatLonArgument {
  GeoPoint point;               // alt stays 0; see `third`.
  std::optional<double> third;  // The third number, if given.
};
// Parses "LAT,LON" or, with allow_third, "LAT,LON,X"; `flag` names the flag in
// the messages. Throws UsageError for malformed text, ConfigError for a
// position out of range.
LatLonArgument ParseLatLon(const std::string& text, const std::string& flag,
                           bool allow_third);

}  // namespace vl
