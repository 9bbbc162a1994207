#include "evaluation/metrics/metrics.h"

#include <algorithm>
#include <cmath>

#include "localizer/base/error.h"

namespace vl {

void ErrorMetricsOptions::Check() const {
  for (double m : position_thresholds_m) {
    CheckOption(std::isfinite(m) && m > 0.0,
                "position thresholds must be positive metres");
  }
  for (const AccuracyBin& bin : bins) {
    CheckOption(bin.position_m > 0.0 && bin.rotation_deg > 0.0,
                "accuracy bins need positive metres and degrees");
  }
}

std::vector<std::pair<double, double>> ErrorCdf(std::vector<double> errors,
                                                int total) {
  std::sort(errors.begin(), errors.end());
  const double n = std::max<double>(total, errors.size());
  std::vector<std::pair<double, double>> cdf;
  cdf.reserve(errors.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    cdf.emplace_back(errors[i], (i + 1) / n);
  }
  return cdf;
}

}  // namespace vl
