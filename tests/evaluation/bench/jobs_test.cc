#include "evaluation/bench/jobs.h"

#include <algorithm>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "evaluation/bench/executor.h"
#include "evaluation/bench/plan.h"
#include "localizer/base/file_util.h"
#include "tests/evaluation/bench/fake_bench.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

const ToolRef kLocalize{"vl-localize", "/opt/a/vl-localize", "1111"};
const ToolRef kBuild{"vl-build", "/opt/a/vl-build", "2222"};

Job Localize(const fs::path& bench, const RunSettings& settings) {
  return LocalizeJob("r", {bench / "cache/datasets/d-1/dataset.yaml", "aaaa"},
                     "same-day", {bench / "cache/models/m-2/model.vlm", "bbbb"},
                     settings, kLocalize, bench / "runs" / "r", bench);
}

TEST(JobKeyTest, AFlagAddedToACommandChangesItsKey) {
  const std::vector<std::string> args = {"--out", "{out}/model.vlm"};
  std::vector<std::string> more = args;
  more.push_back("--refine-intrinsics");
  EXPECT_NE(CommandJob("m", JobKind::kModel, kBuild, args, 0, {}).key,
            CommandJob("m", JobKind::kModel, kBuild, more, 0, {}).key);
  // The builders take the key from the command they build: realtime adds
  // --realtime, and so changes the key.
  RunSettings offline, realtime;
  realtime.mode = "realtime";
  const Job a = Localize("/tmp/bench", offline);
  const Job b = Localize("/tmp/bench", realtime);
  EXPECT_EQ(std::count(b.argv.begin(), b.argv.end(), "--realtime"), 1);
  EXPECT_NE(a.key, b.key);
}

// Slowdown and repeats multiply the real-time runs only; slowdown 1 and
// the first repeat keep the ids and commands runs had without them.
TEST(SweepTest, SlowdownAndRepeatsOfRealTimeRuns) {
  Sweep sweep;
  sweep.mode = {"offline", "realtime"};
  sweep.slowdown = {1, 10};
  const std::vector<RunSettings> runs = ExpandSweep(sweep, {}, false, 2);
  ASSERT_EQ(runs.size(), 5u);  // Offline once; real time 2 slowdowns x 2.
  EXPECT_EQ(runs[0].mode, "offline");
  EXPECT_EQ(runs[0].slowdown, 1.0);
  EXPECT_EQ(RunId("s", "q", runs[0]), "s_q_mf0-all_c2_offline");
  EXPECT_EQ(RunId("s", "q", runs[1]), "s_q_mf0-all_c2_realtime");
  EXPECT_EQ(RunId("s", "q", runs[2]), "s_q_mf0-all_c2_realtime_r1");
  EXPECT_EQ(RunId("s", "q", runs[4]), "s_q_mf0-all_c2_realtime_x10_r1");
  EXPECT_EQ(SettingLabel(runs[4]), "mf0-all c2 realtime x10");
  EXPECT_TRUE(SameSetting(runs[3], runs[4]));
  EXPECT_FALSE(SameSetting(runs[2], runs[4]));
  const Job plain = Localize("/tmp/bench", runs[1]);
  EXPECT_EQ(std::count(plain.argv.begin(), plain.argv.end(), "--slowdown"), 0);
  EXPECT_EQ(std::count(plain.argv.begin(), plain.argv.end(), "--seed"), 0);
  const Job slow = Localize("/tmp/bench", runs[4]);
  const auto flag = std::find(slow.argv.begin(), slow.argv.end(), "--slowdown");
  ASSERT_NE(flag, slow.argv.end());
  EXPECT_EQ(*std::next(flag), "10");
  EXPECT_EQ(std::count(slow.argv.begin(), slow.argv.end(), "--seed"), 1);
  EXPECT_NE(Localize("/tmp/bench", runs[3]).key, slow.key);
}

// A scenario's build.force is vl-build --force, and a model of its own.
TEST(JobKeyTest, ForcedBuildPassesForceAndHasItsOwnKey) {
  BuildSettings build;
  const DatasetInput dataset{"/tmp/bench/cache/datasets/d-1/dataset.yaml",
                             "aaaa"};
  const Job plain =
      BuildJob("d", dataset, build, Compression{}, 2, kBuild, "/tmp/bench");
  build.force = true;
  const Job forced =
      BuildJob("d", dataset, build, Compression{}, 2, kBuild, "/tmp/bench");
  EXPECT_EQ(std::count(plain.argv.begin(), plain.argv.end(), "--force"), 0);
  EXPECT_EQ(std::count(forced.argv.begin(), forced.argv.end(), "--force"), 1);
  EXPECT_NE(plain.key, forced.key);
  EXPECT_NE(plain.output, forced.output);
}

// build.priors and build.prior_sigma_m are vl-build --priors and
// --prior-sigma-m, and a model of their own.
TEST(JobKeyTest, PriorsBuildPassesPriorsAndSigmaAndHasItsOwnKey) {
  BuildSettings build;
  const DatasetInput dataset{"/tmp/bench/cache/datasets/d-1/dataset.yaml",
                             "aaaa"};
  const Job plain =
      BuildJob("d", dataset, build, Compression{}, 2, kBuild, "/tmp/bench");
  build.priors = "survey-gt";
  const Job priors =
      BuildJob("d", dataset, build, Compression{}, 2, kBuild, "/tmp/bench");
  build.prior_sigma_m = 0.03;
  const Job sigma =
      BuildJob("d", dataset, build, Compression{}, 2, kBuild, "/tmp/bench");
  EXPECT_EQ(std::count(plain.argv.begin(), plain.argv.end(), "--priors"), 0);
  const auto flag = std::find(sigma.argv.begin(), sigma.argv.end(), "--priors");
  ASSERT_NE(flag, sigma.argv.end());
  EXPECT_EQ(*std::next(flag), "survey-gt");
  EXPECT_EQ(
      std::count(priors.argv.begin(), priors.argv.end(), "--prior-sigma-m"), 0);
  const auto s =
      std::find(sigma.argv.begin(), sigma.argv.end(), "--prior-sigma-m");
  ASSERT_NE(s, sigma.argv.end());
  EXPECT_EQ(*std::next(s), "0.03");
  EXPECT_NE(plain.key, priors.key);
  EXPECT_NE(priors.key, sigma.key);
}

// The model job of dataset "d" built with `build`.
Job ModelJob(const BuildSettings& build) {
  const DatasetInput dataset{"/tmp/bench/cache/datasets/d-1/dataset.yaml",
                             "aaaa"};
  return BuildJob("d", dataset, build, Compression{}, 2, kBuild, "/tmp/bench");
}

// The value after `flag` on the job's command line; nullopt without the flag.
std::optional<std::string> ArgAfter(const Job& job, const std::string& flag) {
  const auto it = std::find(job.argv.begin(), job.argv.end(), flag);
  if (it == job.argv.end() || std::next(it) == job.argv.end()) {
    return std::nullopt;
  }
  return *std::next(it);
}

// build.orient and build.gps_offset are vl-build --orient and --gps-offset,
// and a model of their own.
TEST(JobKeyTest, OrientedBuildPassesOrientAndOffsetAndHasItsOwnKey) {
  BuildSettings build;
  build.align = "distance:P1,P2,10";
  const Job local = ModelJob(build);
  build.orient = "gps";
  build.gps_offset = "auto";
  const Job oriented = ModelJob(build);
  EXPECT_EQ(ArgAfter(local, "--orient"), std::nullopt);
  EXPECT_EQ(ArgAfter(local, "--gps-offset"), std::nullopt);
  EXPECT_EQ(ArgAfter(oriented, "--orient"), "gps");
  EXPECT_EQ(ArgAfter(oriented, "--gps-offset"), "auto");
  EXPECT_NE(local.key, oriented.key);
}

// build.sift_contrast and build.ratio are vl-build --sift-contrast and
// --ratio (left out at 0, vl-build's defaults), each a model of its own.
TEST(JobKeyTest, SiftContrastAndRatioArePassedAndHaveTheirOwnKeys) {
  struct Case {
    double BuildSettings::*field;
    double value;
    const char* flag;
    const char* text;
  };
  for (const Case& c :
       {Case{&BuildSettings::sift_contrast, 0.02, "--sift-contrast", "0.02"},
        Case{&BuildSettings::ratio, 0.8, "--ratio", "0.8"}}) {
    BuildSettings build;
    const Job plain = ModelJob(build);
    build.*c.field = c.value;
    const Job set = ModelJob(build);
    EXPECT_EQ(ArgAfter(plain, c.flag), std::nullopt) << c.flag;
    EXPECT_EQ(ArgAfter(set, c.flag), c.text) << c.flag;
    EXPECT_NE(plain.key, set.key) << c.flag;
  }
}

// build.refine_intrinsics is self-calibration: vl-build --refine-intrinsics,
// a model of its own, and vl-localize --model-camera, which uses the model's
// refined camera instead of the dataset's.
TEST(JobKeyTest, RefineIntrinsicsBuildsAndLocalizesWithTheRefinedCamera) {
  BuildSettings build;
  const Job fixed = ModelJob(build);
  build.refine_intrinsics = true;
  const Job refined = ModelJob(build);
  const auto has = [](const Job& job, const std::string& flag) {
    return std::count(job.argv.begin(), job.argv.end(), flag) == 1;
  };
  EXPECT_FALSE(has(fixed, "--refine-intrinsics"));
  EXPECT_TRUE(has(refined, "--refine-intrinsics"));
  EXPECT_NE(fixed.key, refined.key);
  RunSettings s;
  EXPECT_FALSE(has(Localize("/tmp/bench", s), "--model-camera"));
  s.build.refine_intrinsics = true;
  EXPECT_TRUE(has(Localize("/tmp/bench", s), "--model-camera"));
}

// build.window is vl-build --window in frames; 0 leaves vl-build's default
// window (seconds and metres), with a model of its own.
TEST(JobKeyTest, WindowZeroLeavesVlBuildsDefault) {
  BuildSettings build;
  const Job frames = ModelJob(build);
  build.window = 0;
  const Job by_default = ModelJob(build);
  EXPECT_EQ(ArgAfter(frames, "--window"), "300");
  EXPECT_EQ(ArgAfter(by_default, "--window"), std::nullopt);
  EXPECT_NE(frames.key, by_default.key);
}

TEST(JobKeyTest, ToolInputsAndCoresChangeTheKey) {
  RunSettings s;
  const Job base = Localize("/tmp/bench", s);
  ToolRef rebuilt = kLocalize;
  rebuilt.hash = "1112";
  EXPECT_NE(LocalizeJob("r", {"/d/dataset.yaml", "aaaa"}, "same-day",
                        {"/m/model.vlm", "bbbb"}, s, kLocalize, "/r", "/b")
                .key,
            LocalizeJob("r", {"/d/dataset.yaml", "aaaa"}, "same-day",
                        {"/m/model.vlm", "bbbb"}, s, rebuilt, "/r", "/b")
                .key);
  EXPECT_NE(LocalizeJob("r", {"/d/dataset.yaml", "aaaa"}, "same-day",
                        {"/m/model.vlm", "bbbb"}, s, kLocalize, "/r", "/b")
                .key,
            LocalizeJob("r", {"/d/dataset.yaml", "aaaa"}, "same-day",
                        {"/m/model.vlm", "cccc"}, s, kLocalize, "/r", "/b")
                .key);
  s.cores = 1;
  EXPECT_NE(base.key, Localize("/tmp/bench", s).key);
  EXPECT_EQ(Localize("/tmp/bench", s).cores, 1);
}

TEST(JobKeyTest, KeysDoNotDependOnWhereTheBenchFolderIs) {
  RunSettings s;
  const Job a = Localize("/tmp/one", s);
  const Job b = Localize("/var/two/bench", s);
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.output, fs::path("/tmp/one/runs/r"));
  EXPECT_EQ(ExpandJobText(a.argv[2], a.output, "/tmp/one"),
            "/tmp/one/cache/models/m-2/model.vlm");
  EXPECT_EQ(ExpandJobText(a.log, a.output, "/tmp/one"),
            "/tmp/one/runs/r/localize.log");
  SyntheticDataset street;
  street.world = "street";
  const ToolRef synth{"vl-synth", "/x/vl-synth", "3333"};
  const Job d1 = SynthJob("street", street, synth, "/tmp/one");
  const Job d2 = SynthJob("street", street, synth, "/var/two/bench");
  EXPECT_EQ(d1.key, d2.key);
  EXPECT_EQ(d1.output, fs::path("/tmp/one/cache/datasets/street-" + d1.key));
  // vl-synth's own content hash keys the dataset.
  ToolRef other = synth;
  other.hash = "3334";
  EXPECT_NE(SynthJob("street", street, other, "/tmp/one").key, d1.key);
  // Paths outside the bench folder stay absolute, so they key the job.
  EXPECT_EQ(BenchPath("/data/kitti/dataset.yaml", "/tmp/one"),
            "/data/kitti/dataset.yaml");
  EXPECT_EQ(BenchPath("/tmp/one/cache/x", "/tmp/one"), "{bench}/cache/x");
}

TEST(JobKeyTest, PhoneImportRunsVlDataOnTheRecordingAndSelfCalibrates) {
  SyntheticDataset phone;
  phone.world = "street";
  phone.phone = true;
  phone.import = "calibration";
  const ToolRef synth{"vl-synth", "/x/vl-synth", "3333"};
  const ToolRef data{"vl-data", "/x/vl-data", "4444"};
  const Job recording = SynthJob("phone", phone, synth, "/tmp/one");
  EXPECT_NE(std::find(recording.argv.begin(), recording.argv.end(), "--phone"),
            recording.argv.end());
  const Job calibrated =
      ImportJob("phone", phone, recording, 3, data, "/tmp/one");
  EXPECT_EQ(calibrated.depends_on, std::vector<int>{3});
  EXPECT_EQ(calibrated.product, "dataset.yaml");
  const std::string command = [&] {
    std::string text;
    for (const std::string& a : calibrated.argv) text += a + " ";
    return text;
  }();
  EXPECT_NE(command.find("import video {bench}/cache/datasets/phone-" +
                         recording.key + "/survey.mp4"),
            std::string::npos)
      << command;
  EXPECT_NE(command.find("--calibration"), std::string::npos) << command;
  EXPECT_NE(command.find("--ground-truth different-day="), std::string::npos);
  phone.import = "self-calibration";
  const Job self = ImportJob("phone", phone, recording, 3, data, "/tmp/one");
  EXPECT_NE(self.key, calibrated.key);
  EXPECT_NE(std::find(self.argv.begin(), self.argv.end(), "--camera"),
            self.argv.end());
  // Self-calibration builds with --refine-intrinsics and localizes with the
  // model's camera.
  DatasetInput input{"/d/dataset.yaml", "aaaa"};
  input.self_calibration = true;
  const ToolRef build{"vl-build", "/x/vl-build", "5555"};
  const Job model =
      BuildJob("m", input, BuildSettings(), Compression(), 2, build, "/b");
  EXPECT_NE(
      std::find(model.argv.begin(), model.argv.end(), "--refine-intrinsics"),
      model.argv.end());
  const Job run = LocalizeJob("r", input, "same-day", {"/m/model.vlm", "cccc"},
                              RunSettings(), kLocalize, "/r", "/b");
  EXPECT_NE(std::find(run.argv.begin(), run.argv.end(), "--model-camera"),
            run.argv.end());
}

// Jobs of /bin/sh: `script` run with the output folder as $1.
Job Shell(const std::string& name, const std::string& script,
          const fs::path& bench) {
  const ToolRef sh{"sh", "/bin/sh", "0"};
  Job job = CommandJob(name, JobKind::kLocalize, sh,
                       {"-c", script, "sh", "{out}"}, 0, {});
  job.output = bench / name;
  job.log = "{out}/log.txt";
  return job;
}

TEST(LocalExecutorTest, RunsOnceSkipsWhatFollowsAFailureAndRecords) {
  const fs::path bench = testing::FreshDir("executor");
  std::vector<Job> jobs = {Shell("a", "echo a >> \"$1/../count\"", bench),
                           Shell("b", "exit 3", bench),
                           Shell("c", "true", bench)};
  jobs[2].depends_on = {1};
  LocalExecutor executor(bench, {});
  const std::vector<JobOutcome> first = executor.Execute(jobs);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[0].state, JobState::kDone);
  EXPECT_EQ(first[1].state, JobState::kFailed);
  EXPECT_EQ(first[1].exit, "exit 3");
  EXPECT_NE(first[1].error.find("sh failed (exit 3), see " +
                                (bench / "b" / "log.txt").string()),
            std::string::npos)
      << first[1].error;
  EXPECT_EQ(first[2].state, JobState::kSkipped);
  EXPECT_EQ(first[2].error, first[1].error);
  EXPECT_TRUE(fs::exists(bench / "a" / "job.json"));
  const std::vector<JobOutcome> second = executor.Execute(jobs);
  EXPECT_EQ(second[0].state, JobState::kCached);
  EXPECT_EQ(second[1].state, JobState::kFailed);  // Failures are retried.
  EXPECT_EQ(ReadFile(bench / "count"), "a\n");
  jobs[0].rerun = true;
  EXPECT_EQ(executor.Execute(jobs)[0].state, JobState::kDone);
  EXPECT_EQ(ReadFile(bench / "count"), "a\na\n");
  fs::remove_all(bench);
}

}  // namespace
}  // namespace vl
