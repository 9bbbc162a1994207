#include "localizer/mapping/model_checks.h"

#include <cmath>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/mapping/build_pipeline.h"

namespace vl {
namespace {

AlignmentResult AlignmentWith(std::vector<double> residuals) {
  AlignmentResult a;
  a.ok = true;
  a.method = "survey-gt";
  double sum = 0.0;
  for (double r : residuals) sum += r * r;
  a.rms_m = std::sqrt(sum / residuals.size());
  a.residuals_m = std::move(residuals);
  return a;
}

ModelCheck NoScale() { return UncheckedSegmentScale("no reference track"); }

TwoViewConsistency Consistent() {
  TwoViewConsistency c;
  c.pairs = 100;
  c.disagreeing_pairs = 3;
  c.consistent = true;
  return c;
}

// A bent model: most frames fit to decimetres, the route's end metres off
// (the shape of the drive mapped with a 300-frame window).
TEST(ModelChecksTest, BentAlignmentFailsSoundOnePasses) {
  std::vector<double> bent(80, 0.2);
  for (int i = 0; i < 20; ++i) bent.push_back(2.0 + i);
  const ModelCheck failed =
      CheckAlignmentResiduals(AlignmentWith(bent), ModelCheckOptions());
  EXPECT_FALSE(failed.passed) << failed.detail;
  EXPECT_GT(failed.value, 4.0);
  EXPECT_NE(failed.detail.find("median 0.2 m"), std::string::npos)
      << failed.detail;

  std::vector<double> sound;
  for (int i = 0; i < 100; ++i) sound.push_back(0.1 + 0.01 * i);
  EXPECT_TRUE(CheckAlignmentResiduals(AlignmentWith(sound), ModelCheckOptions())
                  .passed);
}

// Millimetre residuals pass whatever their ratio: nothing downstream sees
// them.
TEST(ModelChecksTest, SmallRmsPassesWhateverTheRatio) {
  std::vector<double> residuals(99, 0.001);
  residuals.push_back(0.2);
  const AlignmentResult a = AlignmentWith(residuals);
  ModelCheckOptions options;
  EXPECT_TRUE(CheckAlignmentResiduals(a, options).passed);
  options.min_failing_alignment_rms_m = 0.0;
  options.min_failing_alignment_max_m = 0.0;
  EXPECT_FALSE(CheckAlignmentResiduals(a, options).passed);
}

// Monocular drift: residuals growing smoothly toward the map's end, their
// rms over 5x their median yet none metres off, pass; the same median with a
// stretch broken off (a bend: 2 to 21 m) fails.
TEST(ModelChecksTest, DriftPassesABreakFails) {
  std::vector<double> drift;
  for (int i = 0; i < 80; ++i)
    drift.push_back(0.1 + 2.5 * std::pow(i / 79.0, 6));
  const AlignmentResult drifted = AlignmentWith(drift);
  const ModelCheck passed =
      CheckAlignmentResiduals(drifted, ModelCheckOptions());
  EXPECT_GT(passed.value, 5.0);
  EXPECT_GT(drifted.rms_m, 0.5);
  EXPECT_TRUE(passed.passed) << passed.detail;
  EXPECT_NE(passed.detail.find("the largest 2.6 m"), std::string::npos)
      << passed.detail;

  std::vector<double> broken(drift.begin(), drift.begin() + 60);
  for (int i = 0; i < 20; ++i) broken.push_back(2.0 + i);
  const ModelCheck failed =
      CheckAlignmentResiduals(AlignmentWith(broken), ModelCheckOptions());
  EXPECT_FALSE(failed.passed) << failed.detail;

  // The same drift, held to a 2 m largest residual, fails.
  ModelCheckOptions strict;
  strict.min_failing_alignment_max_m = 2.0;
  EXPECT_FALSE(CheckAlignmentResiduals(drifted, strict).passed);
}

// A model of every frame of the survey, with `points` and `descriptors`.
ModelContents Contents(long points, long descriptors) {
  ModelContents contents;
  contents.points = points;
  contents.descriptors = descriptors;
  contents.registered_frames = contents.selected_frames = 20;
  return contents;
}

// A model of one stretch of a survey that fell apart fails, forceably.
TEST(ModelChecksTest, ModelOfTooFewFramesFails) {
  ModelContents part = Contents(500, 600);
  part.registered_frames = 10;
  part.selected_frames = 27;
  const ModelJudgement judgement =
      JudgeModel(Consistent(), TwoViewConsistencyOptions(),
                 AlignmentWith({0.1}), NoScale(), part, ModelCheckOptions());
  EXPECT_FALSE(judgement.passed());
  EXPECT_TRUE(judgement.forceable());
  EXPECT_EQ(judgement.Failures(),
            "registered_frames: 10 of 27 selected frames registered (37%; at "
            "least 50% needed)");
  part.registered_frames = 14;
  EXPECT_TRUE(CheckRegisteredFrames(part.registered_frames,
                                    part.selected_frames, ModelCheckOptions())
                  .passed);
  EXPECT_FALSE(CheckRegisteredFrames(0, 0, ModelCheckOptions()).passed);
  ModelCheckOptions bad;
  bad.min_registered_fraction = 1.5;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(ModelChecksTest, EmptyModelFails) {
  const ModelJudgement empty = JudgeModel(
      Consistent(), TwoViewConsistencyOptions(), AlignmentWith({0.1, 0.1, 0.1}),
      NoScale(), Contents(0, 0), ModelCheckOptions());
  EXPECT_FALSE(empty.passed());
  EXPECT_EQ(empty.Failures().rfind("points_after_compression: 0 points", 0), 0u)
      << empty.Failures();
  const ModelJudgement full = JudgeModel(
      Consistent(), TwoViewConsistencyOptions(), AlignmentWith({0.1, 0.1, 0.1}),
      NoScale(), Contents(500, 600), ModelCheckOptions());
  EXPECT_TRUE(full.passed()) << full.Failures();
  EXPECT_EQ(full.checks.size(), 5u);
  EXPECT_EQ(full.Failures(), "");
}

// An empty model is refused even with --force.
TEST(ModelChecksTest, EmptyModelIsRefusedEvenForced) {
  BuildResult result;
  result.judgement = JudgeModel(Consistent(), TwoViewConsistencyOptions(),
                                AlignmentWith({0.1}), NoScale(), Contents(0, 0),
                                ModelCheckOptions());
  EXPECT_FALSE(result.judgement.forceable());
  BuildOptions options;
  options.force = true;
  const std::string refusal = BuildRefusal(result, options);
  EXPECT_NE(refusal.find("not even with --force"), std::string::npos)
      << refusal;
  EXPECT_NE(refusal.find("points_after_compression: 0 points"),
            std::string::npos)
      << refusal;
  // Bent and empty: the unforceable failure is named first.
  TwoViewConsistency bent = Consistent();
  bent.disagreeing_pairs = 30;
  bent.consistent = false;
  result.judgement =
      JudgeModel(bent, TwoViewConsistencyOptions(), AlignmentWith({0.1}),
                 NoScale(), Contents(0, 0), ModelCheckOptions());
  const std::string both = result.judgement.Failures();
  EXPECT_EQ(both.rfind("points_after_compression: 0 points", 0), 0u) << both;
  EXPECT_NE(both.find("; two_view_consistency: 30/100"), std::string::npos)
      << both;
  EXPECT_NE(BuildRefusal(result, options).find("not even with --force"),
            std::string::npos);
  // Points but no descriptors: as empty.
  result.judgement = JudgeModel(Consistent(), TwoViewConsistencyOptions(),
                                AlignmentWith({0.1}), NoScale(),
                                Contents(500, 0), ModelCheckOptions());
  EXPECT_NE(BuildRefusal(result, options), "");
}

TEST(ModelChecksTest, InconsistentPairsFail) {
  TwoViewConsistency c = Consistent();
  c.disagreeing_pairs = 30;
  c.consistent = false;
  const ModelCheck check =
      CheckTwoViewConsistency(c, TwoViewConsistencyOptions());
  EXPECT_FALSE(check.passed);
  EXPECT_DOUBLE_EQ(check.value, 0.3);
}

// A model failing its checks is refused unless forced.
TEST(ModelChecksTest, RefusalUnlessForced) {
  TwoViewConsistency bent = Consistent();
  bent.disagreeing_pairs = 30;
  bent.consistent = false;
  BuildResult result;
  result.judgement =
      JudgeModel(bent, TwoViewConsistencyOptions(), AlignmentWith({0.1}),
                 NoScale(), Contents(500, 600), ModelCheckOptions());
  BuildOptions options;
  EXPECT_NE(BuildRefusal(result, options).find("two_view_consistency"),
            std::string::npos);
  options.force = true;
  EXPECT_EQ(BuildRefusal(result, options), "");
  options.force = false;
  result.judgement = JudgeModel(Consistent(), TwoViewConsistencyOptions(),
                                AlignmentWith({0.1}), NoScale(),
                                Contents(500, 600), ModelCheckOptions());
  EXPECT_EQ(BuildRefusal(result, options), "");
  EXPECT_THROW(
      [] {
        ModelCheckOptions bad;
        bad.max_alignment_rms_to_median = 1.0;
        bad.Check();
      }(),
      ConfigError);
  EXPECT_THROW(
      [] {
        ModelCheckOptions bad;
        bad.min_failing_alignment_max_m = -1.0;
        bad.Check();
      }(),
      ConfigError);
}

// A route whose second half is mapped at 1.5 times the first's scale fails;
// the same route at one scale (any scale) passes.
TEST(ModelChecksTest, SegmentScaleFlagsAStretchAtAnotherScale) {
  std::vector<Eigen::Vector3d> reference, aligned, uniform;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  for (int i = 0; i <= 100; ++i) {
    reference.push_back(Eigen::Vector3d(i, 0.1 * (i % 3), 0));
    uniform.push_back(2.0 * reference.back());
    if (i > 0) at += (i > 60 ? 1.5 : 1.0) * (reference[i] - reference[i - 1]);
    aligned.push_back(at);
  }
  ModelCheckOptions options;
  const ModelCheck bent = CheckSegmentScale(aligned, reference, 20.0, options);
  EXPECT_EQ(bent.name, "segment_scale");
  EXPECT_FALSE(bent.passed) << bent.detail;
  EXPECT_NEAR(bent.value, 0.5, 0.05);
  EXPECT_DOUBLE_EQ(bent.limit, 0.25);
  EXPECT_NE(bent.detail.find("of 5 segments of 20 m"), std::string::npos)
      << bent.detail;
  const ModelCheck sound = CheckSegmentScale(uniform, reference, 20.0, options);
  EXPECT_TRUE(sound.passed) << sound.detail;
  EXPECT_NEAR(sound.value, 0.0, 0.01);
  // The tolerance is the option's.
  options.max_segment_scale_deviation = 0.6;
  EXPECT_TRUE(CheckSegmentScale(aligned, reference, 20.0, options).passed);
  // Too short a route to compare segments passes, saying so.
  const ModelCheck short_route =
      CheckSegmentScale(aligned, reference, 60.0, ModelCheckOptions());
  EXPECT_TRUE(short_route.passed);
  EXPECT_NE(short_route.detail.find("too few"), std::string::npos)
      << short_route.detail;
  // A failing scale fails the judgement.
  EXPECT_FALSE(JudgeMappedModel(Consistent(), TwoViewConsistencyOptions(),
                                AlignmentWith({0.1}), bent, ModelCheckOptions())
                   .passed());
  options.max_segment_scale_deviation = 0.0;
  EXPECT_THROW(options.Check(), ConfigError);
}

}  // namespace
}  // namespace vl
