#include "localizer/model/model_index.h"

#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/model/test_util.h"

namespace vl {
namespace {

TEST(ModelIndexTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(ModelIndexOptions{}.Check());
  ModelIndexOptions bad;
  bad.neighbours = 1;
  EXPECT_THROW(bad.Check(), ConfigError);
}

// Queries are noisy copies of model descriptors: each must find its point.
TEST(ModelIndexTest, FindsNoisyCopies) {
  const Model model = testing::MakeRandomModel(2000, 2, 11);
  const ModelIndex index(model);
  EXPECT_EQ(index.size(), 4000u);
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> noise(-6, 6);
  DescriptorMatrix query(200, kDescriptorDim);
  std::vector<uint32_t> truth;
  for (int q = 0; q < 200; ++q) {
    const int row = (q * 37) % model.descriptors.rows();
    for (int d = 0; d < kDescriptorDim; ++d) {
      query(q, d) = static_cast<uint8_t>(
          std::clamp(model.descriptors(row, d) + noise(rng), 0, 255));
    }
    truth.push_back(model.descriptor_point[row]);
  }
  ThreadPool pool(2);
  const std::vector<Match2D3D> matches = index.Match(query, 0.8, &pool);
  int correct = 0;
  for (const Match2D3D& m : matches) {
    if (m.point == truth[m.query]) ++correct;
    EXPECT_LE(m.ratio, 0.8f);
  }
  EXPECT_GE(correct, 190);
  EXPECT_EQ(matches, index.Match(query, 0.8));
}

// Approximate search (few checks, far noisy queries) depends on the trees:
// one seed gives one index, whichever thread builds or queries it.
TEST(ModelIndexTest, SameSeedGivesTheSameMatches) {
  const Model model = testing::MakeRandomModel(6000, 1, 21);
  std::mt19937 rng(22);
  std::uniform_int_distribution<int> noise(-40, 40);
  DescriptorMatrix query(600, kDescriptorDim);
  for (int q = 0; q < query.rows(); ++q) {
    for (int d = 0; d < kDescriptorDim; ++d) {
      query(q, d) = static_cast<uint8_t>(
          std::clamp(model.descriptors(q * 7, d) + noise(rng), 0, 255));
    }
  }
  ModelIndexOptions options;
  options.checks = 8;
  const ModelIndex a(model, options);
  std::vector<Match2D3D> from_other_thread;
  std::thread([&] {
    const ModelIndex b(model, options);
    ThreadPool pool(2);
    from_other_thread = b.Match(query, 1.0, &pool);
  }).join();
  const std::vector<Match2D3D> matches = a.Match(query, 1.0);
  EXPECT_EQ(matches, from_other_thread);
  // The check can fail: another seed builds other trees, other matches.
  options.seed = 2;
  const ModelIndex c(model, options);
  EXPECT_NE(matches, c.Match(query, 1.0));
}

TEST(ModelIndexTest, RatioTestIgnoresSecondDescriptorOfSamePoint) {
  Model model = testing::MakeRandomModel(3, 1, 13);
  // A second descriptor of point 0, as far from the query as the first: not
  // an ambiguity, as both belong to the same point.
  model.descriptors(0, 0) = 100;
  model.descriptors.conservativeResize(4, kDescriptorDim);
  model.descriptors.row(3) = model.descriptors.row(0);
  model.descriptors(3, 0) = 140;
  model.descriptor_point.push_back(0);
  const ModelIndex index(model);
  DescriptorMatrix query = model.descriptors.topRows(1);
  query(0, 0) = 120;
  const std::vector<Match2D3D> matches = index.Match(query, 0.5);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].point, 0u);
  // The same two descriptors on two points: ambiguous, rejected.
  model.descriptor_point[3] = 1;
  const ModelIndex ambiguous(model);
  EXPECT_TRUE(ambiguous.Match(query, 0.5).empty());
}

TEST(ModelIndexTest, EmptyModelMatchesNothing) {
  Model model;
  const ModelIndex index(model);
  DescriptorMatrix query(3, kDescriptorDim);
  query.setZero();
  EXPECT_TRUE(index.Match(query, 0.8).empty());
}

}  // namespace
}  // namespace vl
