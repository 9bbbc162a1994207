#include "evaluation/results/result_json.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A run with every block filled.
RunResult FullRun() {
  RunResult run;
  run.id = "street_same-day_mf0-all_c2_offline";
  run.dataset = "street";
  run.query = "same-day";
  run.settings.cores = 1;
  run.settings.mode = "realtime";
  run.settings.slowdown = 10;
  run.settings.repeat = 1;
  run.status = RunStatus::kOk;
  run.key = "k";
  run.model_hash = "m";
  run.localizer_hash = "l";
  run.wall_s = 2.5;
  run.files.manifest = "/data/dataset.yaml";
  run.files.trajectory = "runs/x/trajectory.txt";
  run.files.ground_truth = "/data/gt.txt";
  ErrorSummary e;
  e.position_m = {10, 0.2, 0.1, 0.15, 0.3, 0.35, 0.5, 0.22};
  e.rotation_deg.median = 1.5;
  e.coverage = 0.9;
  e.gt_frames = 10;
  e.matched_frames = 9;
  e.within = {{0.25, 0.5}, {0.5, 0.8}, {1.0, 0.9}, {5.0, 0.9}, {10.0, 0.9}};
  e.bins = {{{0.25, 2.0}, 0.5}};
  MotionErrors motion;
  motion.rpe_m = {9, 0.03, 0.02, 0.03, 0.05, 0.06, 0.1, 0.035};
  motion.rpe_m_per_m = 0.12;
  motion.rpe_deg_per_s = 0.4;
  motion.jitter_m.median = 0.01;
  e.motion = motion;
  run.errors = e;
  run.raw = e;
  TimingSummary t;
  t.frames = 10;
  t.frames_with_pose = 9;
  t.poses_per_s = 28.5;
  t.stages["extract"] = {10, 1.0, 2.0, 3.0, 4.0};
  t.realtime = true;
  t.device_poses_per_s = 2.85;
  t.frames_dropped = 1;
  t.late_matches = 4;
  t.late_matches_discarded = 1;
  run.timing = t;
  run.live = LiveSummary{
      e.position_m, {9, 120, 100, 110, 150, 190, 300, 90, 130}, 0.8};
  run.build = SummarizeBuild(
      json{{"points", 700}, {"alignment", {{"rms_m", 0.01}}}, {"x", "y"}});
  run.model_bytes = 441590;
  run.time_per_frame_ms = 250.0;
  PeerResult peer;
  peer.status = RunStatus::kOk;
  peer.errors = e;
  peer.time_per_frame_ms = 1000.0;
  run.peer = peer;
  run.peer_ratio = PeerRatio{1.0, 0.25, std::nullopt};
  FoldResult fold;
  fold.image = "000001.jpg";
  fold.status = FoldStatus::kNoPose;
  fold.model_bytes = 1234;
  run.folds = {fold};
  MethodResult method;
  method.name = "orb";
  method.status = RunStatus::kOk;
  method.errors = e;
  method.median_ratio = 0.5;
  method.files.trajectory = "/elsewhere/orb.txt";
  MethodResult missing;
  missing.name = "hloc";
  missing.error = "/x.txt: no such file";
  run.methods = {method, missing};
  return run;
}

TEST(ResultJsonTest, RoundTripsEveryBlock) {
  ScenarioResult results;
  results.scenario = "ci";
  results.scenario_file = "/s/ci.yaml";
  results.provenance = Provenance{"0123abcd", "2026-01-31T12:00:00Z", "m"};
  results.runs = {FullRun()};
  RunResult failed;
  failed.id = "b";
  failed.error = "vl-build failed (exit 1), see x.log";
  results.runs.push_back(failed);
  const json j = ToJson(results);
  EXPECT_EQ(j["schema_version"], kResultsSchemaVersion);
  const ScenarioResult back = ParseScenarioResult(j.dump(), "results.json");
  EXPECT_EQ(ToJson(back), j);
  ASSERT_EQ(back.runs.size(), 2u);
  EXPECT_EQ(back.runs[0].errors->Within(10.0).value(), 0.9);
  EXPECT_EQ(back.runs[0].build->points.value(), 700);
  EXPECT_EQ(back.runs[0].build->alignment_rms_m.value(), 0.01);
  EXPECT_EQ(back.runs[0].folds[0].status, FoldStatus::kNoPose);
  EXPECT_EQ(back.runs[0].errors->motion->rpe_m_per_m, 0.12);
  ASSERT_EQ(back.runs[0].methods.size(), 2u);
  EXPECT_EQ(back.runs[0].methods[0].median_ratio.value(), 0.5);
  EXPECT_EQ(back.runs[0].methods[1].status, RunStatus::kFailed);
  EXPECT_EQ(back.provenance->commit, "0123abcd");
  EXPECT_EQ(j["provenance"]["date"], "2026-01-31T12:00:00Z");
  EXPECT_EQ(back.runs[1].status, RunStatus::kFailed);
  EXPECT_EQ(back.runs[1].error, failed.error);
  // Keys outside readers use, in their places.
  const json& run = j["runs"][0];
  for (const char* key :
       {"dataset", "query", "settings", "trajectory", "ground_truth",
        "position_error_m", "coverage", "timing_ms", "model_bytes"}) {
    EXPECT_TRUE(run.contains(key)) << key;
  }
  for (const char* key : {"median", "p90", "p95", "max"}) {
    EXPECT_TRUE(run["position_error_m"].contains(key)) << key;
  }
  EXPECT_EQ(run["within_m"]["0.25"], 0.5);
  EXPECT_EQ(run["settings"]["mode"], "realtime");
  EXPECT_EQ(run["setting"], "mf0-all c1 realtime x10");
  EXPECT_EQ(run["settings"]["slowdown"], 10.0);
  EXPECT_EQ(run["settings"]["repeat"], 1);
  EXPECT_EQ(run["late_matches"]["discarded"], 1);
  EXPECT_EQ(run["live"]["availability"], 0.8);
  EXPECT_EQ(run["live"]["age_ms"]["median"], 100.0);
  EXPECT_EQ(run["build"]["x"], "y");  // The build report is kept whole.
}

// A run's gate is written only when the sweep set one, and read back.
TEST(ResultJsonTest, GateRoundTrips) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["settings"].contains("gate"));
  run.settings.gate = "per-component";
  const json j = ToJson(run);
  EXPECT_EQ(j["settings"]["gate"], "per-component");
  EXPECT_EQ(RunResultFromJson(j).settings.gate, "per-component");
  EXPECT_FALSE(j["settings"].contains("publish"));
  run.settings.publish = "predicted";
  EXPECT_EQ(RunResultFromJson(ToJson(run)).settings.publish, "predicted");
}

// A forced build is written only when set, and read back.
TEST(ResultJsonTest, ForcedBuildRoundTrips) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["settings"].contains("force"));
  EXPECT_FALSE(RunResultFromJson(ToJson(run)).settings.build.force);
  run.settings.build.force = true;
  const json j = ToJson(run);
  EXPECT_EQ(j["settings"]["force"], true);
  EXPECT_TRUE(RunResultFromJson(j).settings.build.force);
}

// A GPS-oriented build's settings are written only when set, and read back.
TEST(ResultJsonTest, OrientedBuildRoundTrips) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["settings"].contains("orient"));
  EXPECT_FALSE(ToJson(run)["settings"].contains("gps_offset"));
  run.settings.build.orient = "gps";
  run.settings.build.gps_offset = "auto";
  const json j = ToJson(run);
  EXPECT_EQ(j["settings"]["orient"], "gps");
  EXPECT_EQ(RunResultFromJson(j).settings.build.orient, "gps");
  EXPECT_EQ(RunResultFromJson(j).settings.build.gps_offset, "auto");
}

// The survey's SIFT contrast is written only when set, and read back.
TEST(ResultJsonTest, SiftContrastRoundTrips) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["settings"].contains("sift_contrast"));
  run.settings.build.sift_contrast = 0.02;
  EXPECT_DOUBLE_EQ(RunResultFromJson(ToJson(run)).settings.build.sift_contrast,
                   0.02);
}

// A repeated peer's seed and every repeat's brief are written only with
// repeats, and read back.
TEST(ResultJsonTest, PeerRepeatsRoundTrip) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["peer"].contains("repeats"));
  run.peer->seed = 1;
  run.peer->repeats = {{0, RunStatus::kOk, "", 0.1, 0.2, 0.4, 1.0},
                       {1, RunStatus::kFailed, "mapper failed", 0.0,
                        std::nullopt, std::nullopt, std::nullopt}};
  const PeerResult back = *RunResultFromJson(ToJson(run)).peer;
  EXPECT_EQ(back.seed, 1);
  ASSERT_EQ(back.repeats.size(), 2u);
  EXPECT_EQ(back.repeats[0].status, RunStatus::kOk);
  EXPECT_DOUBLE_EQ(*back.repeats[0].median_m, 0.2);
  EXPECT_DOUBLE_EQ(*back.repeats[0].p95_m, 0.4);
  EXPECT_DOUBLE_EQ(*back.repeats[0].coverage, 1.0);
  EXPECT_DOUBLE_EQ(back.repeats[0].alignment_rms_m, 0.1);
  EXPECT_EQ(back.repeats[1].seed, 1);
  EXPECT_EQ(back.repeats[1].status, RunStatus::kFailed);
  EXPECT_EQ(back.repeats[1].error, "mapper failed");
  EXPECT_FALSE(back.repeats[1].median_m.has_value());
}

// The survey's ratio test is written only when set, and read back.
TEST(ResultJsonTest, RatioRoundTrips) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["settings"].contains("ratio"));
  run.settings.build.ratio = 0.8;
  EXPECT_DOUBLE_EQ(RunResultFromJson(ToJson(run)).settings.build.ratio, 0.8);
}

// Self-calibration is written only when set, and read back.
TEST(ResultJsonTest, RefineIntrinsicsRoundTrips) {
  RunResult run = FullRun();
  EXPECT_FALSE(ToJson(run)["settings"].contains("refine_intrinsics"));
  run.settings.build.refine_intrinsics = true;
  EXPECT_TRUE(RunResultFromJson(ToJson(run)).settings.build.refine_intrinsics);
}

TEST(ResultJsonTest, ReadsTheUnversionedForm) {
  const fs::path baseline =
      vl::testing_util::SourceDir() / "reports" / "baseline";
  // Baselines measured before results.json had a schema_version.
  for (const fs::path& file : {baseline / "outdoor" / "results.json",
                               baseline / "indoor" / "results.json"}) {
    SCOPED_TRACE(file);
    const json raw = json::parse(ReadFile(file));
    ASSERT_FALSE(raw.contains("schema_version"));
    const ScenarioResult results = ReadScenarioResult(file);
    EXPECT_EQ(results.scenario, raw["scenario"]);
    ASSERT_EQ(results.runs.size(), raw["runs"].size());
    for (std::size_t i = 0; i < results.runs.size(); ++i) {
      const RunResult& run = results.runs[i];
      const json& r = raw["runs"][i];
      EXPECT_EQ(run.id, r["id"]);
      ASSERT_TRUE(run.errors);
      EXPECT_EQ(run.errors->position_m.median,
                r["position_error_m"]["median"].get<double>());
      EXPECT_EQ(run.errors->Within(0.5).value(),
                r["within_m"]["0.5"].get<double>());
      EXPECT_EQ(run.errors->bins.size(), r["bins"].size());
      EXPECT_EQ(run.settings.compression.min_frames,
                r["settings"]["min_frames"].get<int>());
      EXPECT_EQ(run.build->points.value(), r["build"]["points"].get<double>());
      EXPECT_EQ(run.timing->stages.at("extract").median_ms,
                r["timing_ms"]["extract"]["median"].get<double>());
      // Written back in the current form, its figures are unchanged.
      const json now = ToJson(run);
      for (const char* key :
           {"position_error_m", "rotation_error_deg", "within_m", "bins", "raw",
            "timing_ms", "build", "coverage", "model_bytes"}) {
        EXPECT_EQ(now[key], r[key]) << key;
      }
    }
  }
}

TEST(ResultJsonTest, NewerSchemasAndBadFilesAreFileErrors) {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      ParseScenarioResult(text, "r.json");
    } catch (const FileError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of(R"({"schema_version": 99, "runs": []})")
                .find("r.json: schema_version 99"),
            std::string::npos);
  EXPECT_NE(error_of("{not json").find("r.json"), std::string::npos);
  EXPECT_NE(error_of(R"({"runs": [{"id": 3}]})").find("r.json: bad results"),
            std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("not an object"), std::string::npos);
  EXPECT_EQ(error_of(R"({"runs": []})"), "");
}

TEST(ResultJsonTest, ScoringOptionsComeFromTheRuns) {
  ScenarioResult results;
  EXPECT_EQ(ScoringOptions(results).position_thresholds_m,
            ErrorMetricsOptions().position_thresholds_m);
  results.runs = {FullRun()};
  const ErrorMetricsOptions options = ScoringOptions(results);
  EXPECT_EQ(options.position_thresholds_m,
            (std::vector<double>{0.25, 0.5, 1.0, 5.0, 10.0}));
  ASSERT_EQ(options.bins.size(), 1u);
  EXPECT_EQ(options.bins[0].rotation_deg, 2.0);
}

}  // namespace
}  // namespace vl
