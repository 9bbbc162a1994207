#include "localizer/mapping/build_stages.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"

namespace vl {
namespace {

BuildResult::MapperAttempt Attempt(bool consistent, int frames, int pairs,
                                   int disagreeing) {
  BuildResult::MapperAttempt a;
  a.registered_frames = frames;
  a.consistency.consistent = consistent;
  a.consistency.pairs = pairs;
  a.consistency.disagreeing_pairs = disagreeing;
  return a;
}

TEST(BuildStagesTest, MapperSettingsAreTheMappersThenTheRetries) {
  BuildOptions options;
  SetMapperInitialPairs("0.9:16,1:2", &options);
  const std::vector<InitialPairSetting> settings = MapperSettingsToTry(options);
  ASSERT_EQ(settings.size(), 2u);
  EXPECT_DOUBLE_EQ(settings[0].max_forward_motion, 0.9);
  EXPECT_DOUBLE_EQ(settings[0].min_tri_angle_deg, 16.0);
  EXPECT_DOUBLE_EQ(settings[1].max_forward_motion, 1.0);
  EXPECT_DOUBLE_EQ(settings[1].min_tri_angle_deg, 2.0);
  // A forced initial pair is tried once, with the mapper's own settings.
  options.mapper.init_image_id1 = 3;
  options.mapper.init_image_id2 = 4;
  EXPECT_EQ(MapperSettingsToTry(options).size(), 1u);
}

TEST(BuildStagesTest, KeptMapperRunIsConsistentThenLargestThenLeastBent) {
  // Consistency first, however many frames the others have.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(false, 100, 10, 5), Attempt(true, 50, 10, 1)}),
      1u);
  // Then frames.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(false, 40, 10, 1), Attempt(false, 60, 10, 9)}),
      1u);
  // Then the smaller disagreeing fraction.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(false, 60, 10, 5), Attempt(false, 60, 10, 2),
                         Attempt(false, 60, 10, 3)}),
      1u);
  // Ties keep the earlier run.
  EXPECT_EQ(
      BestMapperAttempt({Attempt(true, 60, 10, 0), Attempt(true, 60, 10, 0)}),
      0u);
}

TEST(BuildStagesTest, ProvenanceRecordsSettingsAndTheKeptRun) {
  BuildOptions options;
  options.dataset = "dataset.yaml";
  DatasetManifest manifest;
  manifest.file = "/data/dataset.yaml";
  std::vector<BuildResult::MapperAttempt> attempts = {Attempt(false, 10, 10, 5),
                                                      Attempt(true, 20, 10, 0)};
  attempts[1].setting = {1.0, 2.0};
  attempts[1].kept = true;
  const ModelProvenance p = BuildProvenance(options, manifest, attempts);
  EXPECT_EQ(p.tool_version.rfind("vl-build ", 0), 0u);
  EXPECT_EQ(p.dataset, "/data/dataset.yaml");
  EXPECT_EQ(p.created_utc.size(), 20u);  // YYYY-MM-DDTHH:MM:SSZ.
  const nlohmann::json settings = nlohmann::json::parse(p.settings_json);
  EXPECT_EQ(settings["mapper_runs"], 2);
  EXPECT_DOUBLE_EQ(settings["mapper_init_max_forward_motion"].get<double>(),
                   1.0);
  EXPECT_DOUBLE_EQ(settings["mapper_init_min_tri_angle_deg"].get<double>(),
                   2.0);
  // The default window is in seconds and metres; its frames limit is unused.
  EXPECT_TRUE(settings["window"]["frames"].is_null());
  EXPECT_EQ(settings["window"]["seconds"]["window"],
            options.matching.schedule.window_s);
  EXPECT_EQ(settings["window"]["metres"]["window"],
            options.matching.schedule.window_m);
  EXPECT_EQ(nlohmann::json::parse(BuildSettingsJson(options))["dataset"],
            "dataset.yaml");
}

TEST(BuildStagesTest, ColmapComparisonPresetIsValid) {
  BuildOptions options = BuildOptions::ForColmapComparison();
  options.dataset = "dataset.yaml";
  EXPECT_EQ(options.selection.frame_step, 2);
  EXPECT_EQ(options.matching.schedule.window, 20);
  EXPECT_EQ(options.compression.min_frames, 10);
  EXPECT_EQ(options.compression.descriptors, DescriptorMode::kMean);
  // Its window is in video frames only, its full gap fitted to it.
  EXPECT_EQ(options.matching.schedule.window_s, 0.0);
  EXPECT_EQ(options.matching.schedule.window_m, 0.0);
  EXPECT_EQ(options.matching.schedule.full_gap_frames, 20);
  EXPECT_NO_THROW(options.Check());
}

TEST(BuildStagesTest, UnreadableDatasetIsAFileError) {
  BuildOptions options;
  options.dataset = "/nonexistent/dataset.yaml";
  EXPECT_THROW(ReadBuildInputs(options), FileError);
}

}  // namespace
}  // namespace vl
