#include "evaluation/bench/scenario.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "evaluation/bench/plan.h"
#include "localizer/base/error.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

const std::filesystem::path kFile = "/tmp/scenarios/test.yaml";

// The FileError message for parsing `text`, or "" if it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, kFile);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, ExampleParsesWithAllKeys) {
  const Scenario s = ReadScenario(vl::testing_util::SourceDir() / "scenarios" /
                                  "example.yaml");
  EXPECT_EQ(s.name, "example");
  ASSERT_EQ(s.datasets.size(), 2u);
  EXPECT_FALSE(s.datasets[0].sweep);
  ASSERT_TRUE(s.datasets[1].sweep);
  EXPECT_EQ(s.SweepOf(1).mode, std::vector<std::string>{"realtime"});
  EXPECT_EQ(s.SweepOf(1).cores, s.sweep.cores);
  EXPECT_EQ(s.SweepOf(0).mode.size(), 2u);
  EXPECT_EQ(s.sweep.publish,
            (std::vector<std::string>{"estimate", "predicted"}));
  ASSERT_TRUE(s.datasets[0].synthetic);
  EXPECT_EQ(s.datasets[0].synthetic->world, "street");
  EXPECT_TRUE(s.datasets[0].synthetic->quick);
  EXPECT_EQ(s.datasets[0].queries.size(), 3u);
  ASSERT_EQ(s.sweep.compression.size(), 3u);
  EXPECT_EQ(s.sweep.compression[2].descriptors, "mean");
  EXPECT_EQ(s.sweep.compression[2].min_frames, 10);
  EXPECT_EQ(s.sweep.cores, (std::vector<int>{2, 1}));
  EXPECT_EQ(s.sweep.mode.size(), 2u);
  EXPECT_EQ(s.sweep.gate, (std::vector<std::string>{"joint", "per-component"}));
  EXPECT_FALSE(s.build.force);
  ASSERT_EQ(s.expect.size(), 2u);
  EXPECT_EQ(s.expect[0].query, "same-day");
  EXPECT_DOUBLE_EQ(s.expect[0].bounds.at("median_m"), 0.15);
  EXPECT_FALSE(s.expect[0].bounds.count("p95_m"));
  EXPECT_FALSE(s.expect[0].relative_to);
  EXPECT_GT(s.expect[0].line, 1);
  ASSERT_TRUE(s.expect[1].relative_to);
  EXPECT_EQ(s.expect[1].relative_to->dataset, "street");
  EXPECT_EQ(s.expect[1].relative_to->query, "same-day");
  EXPECT_FALSE(s.expect[1].relative_to->mode);
  EXPECT_DOUBLE_EQ(s.expect[1].bounds.at("median_m"), 8.0);
}

TEST(ScenarioTest, EveryShippedScenarioParses) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           vl::testing_util::SourceDir() / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(ReadScenario(entry.path()));
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(ScenarioTest, DefaultsAreDocumentedValues) {
  const Scenario s = ParseScenario(
      "name: x\ndatasets:\n  - name: d\n    manifest: data/dataset.yaml\n",
      kFile);
  EXPECT_NO_THROW(s.Check());
  EXPECT_EQ(s.build.frame_step, 10);
  EXPECT_EQ(s.build.window, 300);
  EXPECT_EQ(s.build.align, "survey-gt");
  EXPECT_FALSE(s.build.force);
  ASSERT_EQ(s.sweep.compression.size(), 1u);
  EXPECT_EQ(s.sweep.compression[0].min_frames, 0);
  EXPECT_EQ(s.sweep.compression[0].descriptors, "all");
  EXPECT_EQ(s.sweep.cores, std::vector<int>{2});
  EXPECT_EQ(s.sweep.mode, std::vector<std::string>{"offline"});
  EXPECT_EQ(s.sweep.gate, std::vector<std::string>{""});
  EXPECT_EQ(s.sweep.publish, std::vector<std::string>{""});
  EXPECT_FALSE(s.datasets[0].sweep);
  EXPECT_TRUE(s.datasets[0].queries.empty());
  EXPECT_EQ(s.datasets[0].manifest, "/tmp/scenarios/data/dataset.yaml");
  EXPECT_DOUBLE_EQ(s.max_dt_s, 0.02);
  EXPECT_FALSE(s.datasets[0].leave_one_out);
  EXPECT_EQ(s.peer, "none");
  EXPECT_FALSE(s.interpolate);
  EXPECT_EQ(s.metrics.position_thresholds_m,
            ErrorMetricsOptions().position_thresholds_m);
  EXPECT_EQ(s.metrics.bins.size(), 3u);
}

TEST(ScenarioTest, MethodsListVlColmapAndFiles) {
  const Scenario s = ParseScenario(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n"
      "methods: [vl, colmap, {name: orb, file: \"orb/{dataset}_{query}.txt\"},"
      " {file: \"/k/{query}.kitti\", format: kitti,"
      " times: \"/k/{query}.times\"}]\n",
      kFile);
  ASSERT_EQ(s.methods.size(), 4u);
  EXPECT_EQ(s.peer, "colmap");  // colmap in methods is peer: colmap.
  EXPECT_FALSE(s.methods[1].IsFile());
  EXPECT_EQ(s.methods[2].name, "orb");
  const TrajectoryFile orb = s.methods[2].For("d", "same-day");
  EXPECT_EQ(orb.path, "/tmp/scenarios/orb/d_same-day.txt");
  EXPECT_EQ(orb.format, TrajectoryFormat::kTum);
  EXPECT_EQ(s.methods[3].name, "file-4");
  const TrajectoryFile kitti = s.methods[3].For("d", "q");
  EXPECT_EQ(kitti.path, "/k/q.kitti");
  EXPECT_EQ(kitti.times, "/k/q.times");
  EXPECT_EQ(kitti.format, TrajectoryFormat::kKitti);
  // peer: colmap alone is the method colmap.
  const Scenario p = ParseScenario(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\npeer: colmap\n",
      kFile);
  ASSERT_EQ(p.methods.size(), 2u);
  EXPECT_EQ(p.methods[1].name, "colmap");
  const std::string base =
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n";
  EXPECT_NE(ErrorOf(base + "methods: [vl, orb]\n").find("methods[1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "methods: [colmap, vl]\n").find("start with vl"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "methods: [vl, {name: vl, file: a.txt}]\n")
                .find("other than vl"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "methods: [vl, {file: a.txt, format: bag}]\n")
                .find("methods[1].format"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "methods: [vl, {name: a}]\n").find("file"),
            std::string::npos);
}

TEST(ScenarioTest, ScoringKeysSetTheEvaluation) {
  const Scenario s = ParseScenario(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n"
      "max_dt_s: 0.05\ninterpolate: true\nthresholds_m: [0.1, 2]\n"
      "bins: [[0.1, 1], [1, 10]]\n",
      kFile);
  const TrajectoryEvaluationOptions e = s.Evaluation();
  EXPECT_DOUBLE_EQ(e.max_dt_s, 0.05);
  EXPECT_TRUE(e.interpolate);
  EXPECT_EQ(e.recall.position_thresholds_m, (std::vector<double>{0.1, 2}));
  ASSERT_EQ(e.recall.bins.size(), 2u);
  EXPECT_DOUBLE_EQ(e.recall.bins[0].position_m, 0.1);
  EXPECT_DOUBLE_EQ(e.recall.bins[1].rotation_deg, 10);
  EXPECT_EQ(e.align, TrajectoryAlignment::kNone);
}

// The gate axis multiplies the runs; a run without one keeps its old id.
TEST(ScenarioTest, GateAxisNamesItsRuns) {
  Sweep sweep;
  EXPECT_EQ(ExpandSweep(sweep, BuildSettings(), false).size(), 1u);
  EXPECT_EQ(RunId("d", "q", ExpandSweep(sweep, BuildSettings(), false)[0]),
            "d_q_mf0-all_c2_offline");
  sweep.gate = {"joint", "per-component"};
  const std::vector<RunSettings> runs =
      ExpandSweep(sweep, BuildSettings(), false);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(RunId("d", "q", runs[0]), "d_q_mf0-all_c2_offline_joint");
  EXPECT_EQ(RunId("d", "q", runs[1]), "d_q_mf0-all_c2_offline_per-component");
  EXPECT_EQ(SettingLabel(runs[1]), "mf0-all c2 offline per-component");
}

// Publish multiplies the real-time runs only; a dataset's own sweep
// replaces the axes it lists.
TEST(ScenarioTest, PublishAxisAndADatasetsOwnSweep) {
  const Scenario s = ParseScenario(
      "name: x\nsweep: {mode: [offline], publish: [estimate, predicted]}\n"
      "datasets:\n  - name: d\n    manifest: a.yaml\n"
      "  - name: e\n    manifest: b.yaml\n"
      "    sweep: {mode: [realtime], slowdown: [1, 10]}\n",
      kFile);
  EXPECT_NO_THROW(s.Check());
  const std::vector<RunSettings> offline =
      ExpandSweep(s.SweepOf(0), BuildSettings(), false);
  ASSERT_EQ(offline.size(), 1u);
  EXPECT_EQ(offline[0].publish, "");
  const std::vector<RunSettings> live =
      ExpandSweep(s.SweepOf(1), BuildSettings(), false, 2);
  ASSERT_EQ(live.size(), 8u);  // 2 slowdowns x 2 publish x 2 repeats.
  EXPECT_EQ(RunId("e", "q", live[2]), "e_q_mf0-all_c2_realtime_predicted");
  EXPECT_EQ(RunId("e", "q", live[7]),
            "e_q_mf0-all_c2_realtime_x10_predicted_r1");
  EXPECT_EQ(SettingLabel(live[7]), "mf0-all c2 realtime x10 predicted");
  EXPECT_FALSE(SameSetting(live[0], live[2]));
  EXPECT_TRUE(SameSetting(live[2], live[3]));
}

TEST(ScenarioTest, SlowdownAxisRepeatsAndSelectors) {
  const Scenario s = ParseScenario(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n"
      "sweep: {mode: [offline, realtime], slowdown: [1, 2.5, 10]}\n"
      "repeat: 3\nexpect:\n"
      "  - {dataset: d, mode: realtime, slowdown: 10, cores: 1,\n"
      "     availability: 0.9, device_poses_per_s: 8}\n",
      kFile);
  EXPECT_EQ(s.sweep.slowdown, (std::vector<double>{1, 2.5, 10}));
  EXPECT_EQ(s.repeat, 3);
  ASSERT_EQ(s.expect.size(), 1u);
  EXPECT_EQ(s.expect[0].mode, "realtime");
  EXPECT_EQ(s.expect[0].slowdown, 10.0);
  EXPECT_EQ(s.expect[0].cores, 1);
  EXPECT_DOUBLE_EQ(s.expect[0].bounds.at("device_poses_per_s"), 8.0);
  EXPECT_EQ(ParseScenario("name: x\ndatasets:\n  - name: d\n    manifest: "
                          "a.yaml\n",
                          kFile)
                .repeat,
            1);
  const std::string base =
      "name: x\ndatasets:\n  - name: d\n    manifest: "
      "a.yaml\n";
  EXPECT_NE(ErrorOf(base + "sweep: {slowdown: [0.5]}\n").find("slowdown"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "repeat: 0\n").find("repeat"), std::string::npos);
}

TEST(ScenarioTest, LeaveOneOutAndPeerKeys) {
  const Scenario s = ParseScenario(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n"
      "    leave_one_out: true\npeer: colmap\nexpect:\n"
      "  - {dataset: d, peer_median_ratio: 1.2, peer_time_ratio: 0.1}\n",
      kFile);
  EXPECT_TRUE(s.datasets[0].leave_one_out);
  EXPECT_EQ(s.peer, "colmap");
  EXPECT_DOUBLE_EQ(s.expect[0].bounds.at("peer_median_ratio"), 1.2);
  EXPECT_DOUBLE_EQ(s.expect[0].bounds.at("peer_time_ratio"), 0.1);
  const std::string base =
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n";
  const std::string flag = ErrorOf(base + "    leave_one_out: often\n");
  EXPECT_NE(flag.find("line 5"), std::string::npos) << flag;
  EXPECT_NE(flag.find("datasets[0].leave_one_out"), std::string::npos) << flag;
  EXPECT_NE(flag.find("true or false"), std::string::npos) << flag;
  const std::string both =
      ErrorOf(base + "    queries: [q]\n    leave_one_out: true\n");
  EXPECT_NE(both.find("line 6"), std::string::npos) << both;
  EXPECT_NE(both.find("cannot be combined with 'queries'"), std::string::npos)
      << both;
  const std::string peer = ErrorOf(base + "peer: orb-slam\n");
  EXPECT_NE(peer.find("line 5"), std::string::npos) << peer;
  EXPECT_NE(peer.find("'peer'"), std::string::npos) << peer;
  EXPECT_NE(peer.find("orb-slam"), std::string::npos) << peer;
  const std::string ratio =
      ErrorOf(base + "expect:\n  - {dataset: d, peer_time_ratio: fast}\n");
  EXPECT_NE(ratio.find("line 6"), std::string::npos) << ratio;
  EXPECT_NE(ratio.find("expect[0].peer_time_ratio"), std::string::npos)
      << ratio;
}

TEST(ScenarioTest, UnknownKeyNamesKeyAndLine) {
  const std::string e = ErrorOf(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\n"
      "build: {frame_step: 5, windw: 3}\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("line 5"), std::string::npos) << e;
  EXPECT_NE(e.find("build.windw"), std::string::npos) << e;
  const std::string top = ErrorOf(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\nexpects: []\n");
  EXPECT_NE(top.find("line 5"), std::string::npos) << top;
  EXPECT_NE(top.find("'expects'"), std::string::npos) << top;
}

TEST(ScenarioTest, WrongTypeNamesKeyAndLine) {
  const std::string e = ErrorOf(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\nsweep:\n"
      "  cores: [2, two]\n");
  EXPECT_NE(e.find("line 6"), std::string::npos) << e;
  EXPECT_NE(e.find("sweep.cores"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  const std::string seed = ErrorOf(
      "name: x\ndatasets:\n  - name: d\n"
      "    synthetic: {world: street, seed: 1.5}\n");
  EXPECT_NE(seed.find("line 4"), std::string::npos) << seed;
  EXPECT_NE(seed.find("datasets[0].synthetic.seed"), std::string::npos) << seed;
  const std::string bound = ErrorOf(
      "name: x\ndatasets:\n  - name: d\n    manifest: a.yaml\nexpect:\n"
      "  - {dataset: d, median_m: small}\n");
  EXPECT_NE(bound.find("line 6"), std::string::npos) << bound;
  EXPECT_NE(bound.find("expect[0].median_m"), std::string::npos) << bound;
}

TEST(ScenarioTest, PhoneImportNeedsThePhone) {
  const std::string base =
      "name: x\ndatasets:\n  - name: d\n    synthetic: {world: street, ";
  const Scenario s =
      ParseScenario(base + "phone: true, import: self-calibration}\n", kFile);
  ASSERT_TRUE(s.datasets[0].synthetic);
  EXPECT_TRUE(s.datasets[0].synthetic->phone);
  EXPECT_EQ(s.datasets[0].synthetic->import, "self-calibration");
  EXPECT_NE(ErrorOf(base + "import: calibration}\n").find("needs phone"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "phone: true, import: exif}\n")
                .find("datasets[0].synthetic.import"),
            std::string::npos);
}

TEST(ScenarioTest, InvalidValuesAreRejected) {
  const std::string base = "name: x\ndatasets:\n  - name: d\n";
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\n    synthetic: {world: "
                           "street}\n")
                .find("exactly one"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    synthetic: {world: moon}\n").find("world"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nsweep: {mode: [fast]}\n")
                .find("sweep.mode"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nsweep: {gate: [sideways]}\n")
                .find("sweep.gate"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {force: maybe}\n")
                .find("build.force"),
            std::string::npos);
  EXPECT_TRUE(ParseScenario(
                  base + "    manifest: a.yaml\nbuild: {force: true}\n", kFile)
                  .build.force);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {priors: gps.gpx}\n")
                .find("build.priors"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(base + "    manifest: a.yaml\nbuild: {prior_sigma_m: 0.05}\n")
          .find("needs build.priors"),
      std::string::npos);
  const Scenario priors = ParseScenario(
      base +
          "    manifest: a.yaml\nbuild: {priors: survey-gt, prior_sigma_m: "
          "0.05}\n",
      kFile);
  EXPECT_EQ(priors.build.priors, "survey-gt");
  EXPECT_DOUBLE_EQ(priors.build.prior_sigma_m, 0.05);
  const Scenario oriented = ParseScenario(
      base +
          "    manifest: a.yaml\nbuild: {align: \"distance:P1,P2,10\", "
          "orient: gps, gps_offset: 6.4}\n",
      kFile);
  EXPECT_EQ(oriented.build.orient, "gps");
  EXPECT_EQ(oriented.build.gps_offset, "6.4");
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {orient: north}\n")
                .find("build.orient"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {orient: gps}\n")
                .find("needs build.align distance"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {gps_offset: soon}\n")
                .find("build.gps_offset"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(
      ParseScenario(
          base + "    manifest: a.yaml\nbuild: {sift_contrast: 0.02}\n", kFile)
          .build.sift_contrast,
      0.02);
  EXPECT_DOUBLE_EQ(
      ParseScenario(base + "    manifest: a.yaml\nbuild: {ratio: 0.8}\n", kFile)
          .build.ratio,
      0.8);
  EXPECT_EQ(
      ParseScenario(base + "    manifest: a.yaml\nbuild: {window: 0}\n", kFile)
          .build.window,
      0);
  EXPECT_FALSE(ParseScenario(base + "    manifest: a.yaml\n", kFile)
                   .build.refine_intrinsics);
  EXPECT_TRUE(ParseScenario(base + "    manifest: a.yaml\nbuild: "
                                   "{refine_intrinsics: true}\n",
                            kFile)
                  .build.refine_intrinsics);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: "
                           "{refine_intrinsics: sometimes}\n")
                .find("refine_intrinsics"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {window: -1}\n")
                .find("build.window"),
            std::string::npos);
  for (const char* bad : {"-0.01", "1.5", ".nan", "low"}) {
    EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbuild: {sift_contrast: " +
                      bad + "}\n")
                  .find("sift_contrast"),
              std::string::npos)
        << bad;
  }
  EXPECT_EQ(ParseScenario(base + "    manifest: a.yaml\n", kFile).peer_repeat,
            1);
  EXPECT_EQ(ParseScenario(base + "    manifest: a.yaml\nmethods: [vl, "
                                 "colmap]\npeer_repeat: 3\n",
                          kFile)
                .peer_repeat,
            3);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\npeer_repeat: 3\n")
                .find("peer_repeat needs the colmap method"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\npeer: colmap\n"
                           "peer_repeat: 0\n")
                .find("peer_repeat must be >= 1"),
            std::string::npos);
  for (const char* bad : {"-0.1", "1", ".nan", "loose"}) {
    EXPECT_NE(
        ErrorOf(base + "    manifest: a.yaml\nbuild: {ratio: " + bad + "}\n")
            .find("ratio"),
        std::string::npos)
        << bad;
  }
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nsweep: {publish: [now]}\n")
                .find("sweep.publish"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\n    sweep: {speed: [1]}\n")
                .find("datasets[0].sweep"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nexpect:\n  - {dataset: e}\n")
                .find("unknown dataset 'e'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nexpect:\n"
                           "  - {dataset: d, coverage: 1.5}\n")
                .find("coverage"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbins: [[0.5]]\n")
                .find("'bins[0]' must be [metres, degrees]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nbins: [[0.5, -1]]\n")
                .find("positive"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "    manifest: a.yaml\nthresholds_m: 0.5\n")
                .find("'thresholds_m' must be a list"),
            std::string::npos);
  EXPECT_NE(ErrorOf("datasets: []\n").find("'name' is required"),
            std::string::npos);
  EXPECT_NE(ErrorOf("name: [x\n").find("line"), std::string::npos);
}

}  // namespace
}  // namespace vl
