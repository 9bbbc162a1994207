#pragma once

#include <vector>

namespace vl {

// Order statistics of a sample, as reported everywhere (timing, errors).
struct SummaryStats {
  int count = 0;
  double mean = 0.0;
  double median = 0.0;
  double p68 = 0.0;
  double p90 = 0.0;
  double p95 = 0.0;
  double max = 0.0;
  double min = 0.0;
  double rmse = 0.0;  // sqrt(mean(x^2)).
  double std = 0.0;   // Population standard deviation (numpy's np.std).
  double sse = 0.0;   // Sum of squares.
};

// Percentile q in [0, 1] by linear interpolation between order statistics
// (numpy's default). Empty input gives 0.
double Percentile(std::vector<double> values, double q);

SummaryStats Summarize(const std::vector<double>& values);

// The middle order statistic, without interpolation (of an even count, the
// upper of the two middle values): always one of the sample's own values,
// which robust estimates such as a median spacing want. Empty input gives 0.
double MiddleValue(std::vector<double> values);

}  // namespace vl
