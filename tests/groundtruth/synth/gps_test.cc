#include "groundtruth/synth/gps.h"

#include <cmath>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl::synth {
namespace {

// A straight walk at 1.4 m/s sampled at 10 Hz for `seconds`.
Trajectory Walk(double seconds) {
  Trajectory t;
  for (int i = 0; i <= seconds * 10; ++i) {
    StampedPose p;
    p.t = i / 10.0;
    p.world_from_cam.translation = Eigen::Vector3d(0, 1.4 * p.t, 1.6);
    t.push_back(p);
  }
  return t;
}

TEST(GpsOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(GpsOptions{}.Check());
  GpsOptions bad;
  bad.correlation_time_s = 0.0;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(Gps, OneHertzWithTruthAtTheFixTimes) {
  const std::vector<GpsFix> fixes = SimulateGps(Walk(60.0), {});
  ASSERT_EQ(fixes.size(), 61u);
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_DOUBLE_EQ(fixes[i].t, static_cast<double>(i));
    EXPECT_NEAR(fixes[i].truth.y(), 1.4 * i, 1e-9);
  }
}

TEST(Gps, ErrorIsThreeToFiveMetresAndTimeCorrelated) {
  // Long enough for the correlated process to show its stationary statistics.
  const Trajectory truth = Walk(20000.0);
  for (uint64_t seed : {1, 2, 3}) {
    GpsOptions o;
    o.seed = seed;
    const std::vector<GpsFix> fixes = SimulateGps(truth, o);
    double sum2 = 0.0, lag1 = 0.0, var = 0.0;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      const Eigen::Vector3d e = fixes[i].position - fixes[i].truth;
      sum2 += e.head<2>().squaredNorm();
      var += e.x() * e.x();
      if (i > 0) {
        lag1 += e.x() * (fixes[i - 1].position - fixes[i - 1].truth).x();
      }
    }
    const double rms = std::sqrt(sum2 / fixes.size());
    EXPECT_GT(rms, 3.0) << "seed " << seed;
    EXPECT_LT(rms, 5.0) << "seed " << seed;
    // exp(-1/20) = 0.95 for a 20 s correlation time at 1 Hz.
    EXPECT_NEAR(lag1 / var, std::exp(-1.0 / o.correlation_time_s), 0.03);
  }
}

TEST(Gps, DeterministicFromSeed) {
  const Trajectory truth = Walk(30.0);
  GpsOptions a, b;
  b.seed = 2;
  const auto x = SimulateGps(truth, a);
  const auto y = SimulateGps(truth, a);
  const auto z = SimulateGps(truth, b);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].position, y[i].position);
  }
  EXPECT_NE(x[0].position, z[0].position);
}

}  // namespace
}  // namespace vl::synth
