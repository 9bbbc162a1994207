#include "localizer/base/stats.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vl {
namespace {

TEST(Stats, MatchesNumpyPercentiles) {
  const std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.9), 4.6);  // numpy.percentile(v, 90)
  const SummaryStats s = Summarize(v);
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_NEAR(s.rmse, std::sqrt(11.0), 1e-12);
}

TEST(Stats, EmptyIsZero) {
  EXPECT_EQ(Summarize({}).count, 0);
  EXPECT_EQ(Percentile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace vl
