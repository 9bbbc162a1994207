#include "localizer/geo/lat_lon_argument.h"

#include <vector>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geo/geodesy.h"

namespace vl {

LatLonArgument ParseLatLon(const std::string& text, const std::string& flag,
                           bool allow_third) {
  const auto fields = SplitCsvRecord(text);
  std::vector<double> numbers;
  for (const std::string& field : fields.value_or(std::vector<std::string>{})) {
    const std::optional<double> value = ParseSingleNumber(field);
    if (!value) break;
    numbers.push_back(*value);
  }
  if (!fields || numbers.size() != fields->size() || numbers.size() < 2 ||
      numbers.size() > (allow_third ? 3u : 2u)) {
    throw UsageError(flag + ": expected " +
                     (allow_third ? "LAT,LON[,X]" : "LAT,LON") +
                     " (degrees), got '" + text + "'");
  }
  LatLonArgument out;
  out.point = GeoPoint{numbers[0], numbers[1], 0.0};
  if (numbers.size() == 3) out.third = numbers[2];
  CheckGeoPoint(out.point, flag);
  return out;
}

}  // namespace vl
