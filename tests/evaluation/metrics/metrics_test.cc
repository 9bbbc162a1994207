#include "evaluation/metrics/metrics.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

TEST(MetricsTest, DefaultOptionsAreValidAndBadBinsThrow) {
  EXPECT_NO_THROW(ErrorMetricsOptions().Check());
  ErrorMetricsOptions bad;
  bad.bins = {{0.5, 0.0}};
  EXPECT_THROW(bad.Check(), ConfigError);
  bad = ErrorMetricsOptions();
  bad.position_thresholds_m = {-1.0};
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(MetricsTest, CdfCountsMissingFrames) {
  const auto cdf = ErrorCdf({0.3, 0.1}, 4);
  ASSERT_EQ(cdf.size(), 2u);
  EXPECT_DOUBLE_EQ(cdf[0].first, 0.1);
  EXPECT_DOUBLE_EQ(cdf[0].second, 0.25);
  EXPECT_DOUBLE_EQ(cdf[1].second, 0.5);
}

}  // namespace
}  // namespace vl
