#include "evaluation/bench/peer.h"

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/evaluation/bench/fake_bench.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

TEST(PeerTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(PeerOptions().Check());
  PeerOptions bad;
  bad.overlap = 0;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(PeerTest, QueriesPairWithTheNearestSurveyImagesInTime) {
  const std::vector<std::pair<std::string, double>> survey = {
      {"survey/0", 0.0},
      {"survey/2", 0.2},
      {"survey/4", 0.4},
      {"survey/6", 0.6},
      {"survey/8", 0.8}};
  const std::vector<std::pair<std::string, double>> queries = {{"q/1", 0.1},
                                                               {"q/7", 0.7}};
  const auto pairs = PeerQueryPairs(queries, survey, 2, false);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[0], (std::pair<std::string, std::string>{"q/1", "survey/0"}));
  EXPECT_EQ(pairs[1], (std::pair<std::string, std::string>{"q/1", "survey/2"}));
  EXPECT_EQ(pairs[2], (std::pair<std::string, std::string>{"q/7", "survey/6"}));
  EXPECT_EQ(pairs[3], (std::pair<std::string, std::string>{"q/7", "survey/8"}));
  // Unordered surveys: every survey image.
  EXPECT_EQ(PeerQueryPairs(queries, survey, 2, true).size(), 10u);
}

}  // namespace
}  // namespace vl
