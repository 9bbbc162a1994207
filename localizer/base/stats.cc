#include "localizer/base/stats.h"

#include <algorithm>
#include <cmath>

namespace vl {
namespace {
double SortedPercentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double pos = std::clamp(q, 0.0, 1.0) * (sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - lo;
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}
}  // namespace

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return SortedPercentile(values, q);
}

double MiddleValue(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

SummaryStats Summarize(const std::vector<double>& values) {
  SummaryStats s;
  if (values.empty()) return s;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  s.count = static_cast<int>(sorted.size());
  double sum = 0.0, sum_sq = 0.0;
  for (double v : sorted) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / s.count;
  s.rmse = std::sqrt(sum_sq / s.count);
  s.sse = sum_sq;
  double sum_dev_sq = 0.0;
  for (double v : sorted) sum_dev_sq += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(sum_dev_sq / s.count);
  s.median = SortedPercentile(sorted, 0.5);
  s.p68 = SortedPercentile(sorted, 0.68);
  s.p90 = SortedPercentile(sorted, 0.90);
  s.p95 = SortedPercentile(sorted, 0.95);
  s.max = sorted.back();
  s.min = sorted.front();
  return s;
}

}  // namespace vl
