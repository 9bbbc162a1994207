#include "evaluation/bench/runner.h"

#include <cstdlib>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evaluation/bench/executor.h"
#include "evaluation/bench/jobs.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/metrics/trajectory_evaluation.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/cpu_affinity.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/geometry/tum.h"
#include "tests/evaluation/bench/fake_bench.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

int CountLines(const fs::path& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind(prefix, 0) == 0;
  return n;
}

class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshDir("runner");
    log_ = dir_ / "invocations.log";
    ::setenv("VL_FAKE_LOG", log_.c_str(), 1);
    testing::WriteText(dir_ / "fake.yaml", testing::FakeScenario());
    scenario_ = ReadScenario(dir_ / "fake.yaml");
    options_.out_dir = dir_ / "out";
    options_.tools_dir = testing::FakeToolsDir();
  }
  void TearDown() override {
    ::unsetenv("VL_FAKE_LOG");
    fs::remove_all(dir_);
  }

  fs::path dir_, log_;
  Scenario scenario_;
  BenchOptions options_;
};

TEST_F(RunnerTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(BenchOptions().Check());
}

TEST_F(RunnerTest, StatisticsAgreeWithTheTrajectoriesTheyName) {
  const ScenarioResult results = RunScenario(scenario_, options_);
  // 2 queries x 2 compressions x 2 core budgets.
  ASSERT_EQ(results.runs.size(), 8u);
  const ScenarioResult on_disk =
      ReadScenarioResult(options_.out_dir / "results.json");
  EXPECT_EQ(ToJson(on_disk), ToJson(results));
  for (const RunResult& run : results.runs) {
    SCOPED_TRACE(run.id);
    ASSERT_TRUE(run.ok()) << run.error;
    ASSERT_TRUE(run.errors && run.raw && run.timing && run.build);
    const Trajectory gt = ReadTum(run.files.ground_truth);
    const Trajectory est = ReadTum(options_.out_dir / run.files.trajectory);
    const TrajectoryEvaluation m =
        EvaluateTrajectory(gt, est, scenario_.Evaluation());
    EXPECT_DOUBLE_EQ(run.errors->position_m.median, m.ape_m.median);
    EXPECT_DOUBLE_EQ(run.errors->position_m.p95, m.ape_m.p95);
    EXPECT_DOUBLE_EQ(run.errors->position_m.rmse, m.ape_m.rmse);
    EXPECT_DOUBLE_EQ(run.errors->coverage, m.coverage);
    ASSERT_TRUE(run.errors->motion.has_value());
    EXPECT_DOUBLE_EQ(run.errors->motion->rpe_m_per_m, m.rpe.translation_per_m);
    EXPECT_DOUBLE_EQ(run.errors->motion->jitter_m.median, m.jitter_m.median);
    // And the fabricated errors are the known ones: 0.1 m (+0.02 per
    // min-frames above 1, +0.05 for mean descriptors), 1 degree, every 10th
    // frame missing; raw poses twice as far off.
    const bool compressed = run.settings.compression.min_frames == 10;
    const double offset = compressed ? 0.33 : 0.1;
    EXPECT_NEAR(run.errors->position_m.median, offset, 1e-6);
    EXPECT_NEAR(run.errors->position_m.max, offset, 1e-6);
    EXPECT_NEAR(run.errors->rotation_deg.median, 1.0, 1e-6);
    EXPECT_NEAR(run.errors->coverage, 0.9, 1e-12);
    EXPECT_NEAR(run.errors->Within(0.25).value(), compressed ? 0.0 : 0.9,
                1e-12);
    EXPECT_NEAR(run.errors->Within(0.5).value(), 0.9, 1e-12);
    EXPECT_NEAR(run.raw->position_m.median, 2 * offset, 1e-6);
    EXPECT_DOUBLE_EQ(run.timing->stages.at("extract").median_ms,
                     20.0 / run.settings.cores);
    EXPECT_EQ(run.model_bytes, compressed ? 500 * 140 : 1000 * 540);
    EXPECT_EQ(run.build->points, compressed ? 500 : 1000);
    EXPECT_TRUE(fs::exists(options_.out_dir / run.files.errors_csv));
  }
  EXPECT_EQ(CountLines(log_, "vl-synth"), 1);
  EXPECT_EQ(CountLines(log_, "vl-build"), 2);  // Once per compression.
  EXPECT_EQ(CountLines(log_, "vl-localize"), 8);
}

// Runs the jobs with the peer's actions replaced by a failure (COLMAP is not
// run), recording the peer's jobs.
class PeerRecordingExecutor : public Executor {
 public:
  explicit PeerRecordingExecutor(const fs::path& bench_dir)
      : local_(bench_dir, nullptr) {}
  std::vector<JobOutcome> Execute(const std::vector<Job>& jobs) override {
    std::vector<Job> run = jobs;
    for (Job& job : run) {
      if (job.kind != JobKind::kPeerMap && job.kind != JobKind::kPeerQuery) {
        continue;
      }
      peer_jobs_.push_back(job);
      job.action = [](const fs::path&) { return std::string("not run"); };
    }
    return local_.Execute(run);
  }
  const std::vector<Job>& peer_jobs() const { return peer_jobs_; }

 private:
  LocalExecutor local_;
  std::vector<Job> peer_jobs_;
};

// peer_repeat: N plans N COLMAP maps of each dataset (seeds 0 to N-1), each
// with its own key, and every query on each of them; each run's peer lists
// every repeat by seed.
TEST_F(RunnerTest, PeerRepeatPlansOneMapPerSeed) {
  const fs::path tools = dir_ / "tools";
  fs::create_directories(tools);
  for (const char* tool : {"vl-synth", "vl-build", "vl-localize"}) {
    fs::create_symlink(testing::FakeToolsDir() / tool, tools / tool);
  }
  testing::WriteText(tools / "colmap", "#!/bin/sh\nexit 1\n");
  fs::permissions(tools / "colmap", fs::perms::owner_all);
  options_.tools_dir = tools;
  ::setenv("VL_FAKE_IMAGES", "1", 1);
  testing::WriteText(
      dir_ / "peer.yaml",
      testing::FakeScenario("methods: [vl, colmap]\npeer_repeat: 3\n"));
  PeerRecordingExecutor executor(options_.out_dir);
  const ScenarioResult results =
      RunScenario(ReadScenario(dir_ / "peer.yaml"), options_, executor);
  ::unsetenv("VL_FAKE_IMAGES");
  std::set<std::string> map_keys;
  std::vector<std::string> map_names;
  int queries = 0;
  for (const Job& job : executor.peer_jobs()) {
    if (job.kind == JobKind::kPeerMap) {
      map_keys.insert(job.key);
      map_names.push_back(job.name);
    }
    queries += job.kind == JobKind::kPeerQuery;
  }
  EXPECT_EQ(map_keys.size(), 3u);
  EXPECT_EQ(map_names, (std::vector<std::string>{"peer map street",
                                                 "peer map street seed 1",
                                                 "peer map street seed 2"}));
  EXPECT_EQ(queries, 2 * 3);  // Both queries on each map.
  ASSERT_EQ(results.runs.size(), 8u);
  for (const RunResult& run : results.runs) {
    SCOPED_TRACE(run.id);
    ASSERT_TRUE(run.peer.has_value());
    ASSERT_EQ(run.peer->repeats.size(), 3u);
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(run.peer->repeats[r].seed, r);
      EXPECT_EQ(run.peer->repeats[r].status, RunStatus::kFailed);
    }
    EXPECT_EQ(run.peer->status, RunStatus::kFailed);
    EXPECT_EQ(run.peer->error, "not run");
  }
}

TEST_F(RunnerTest, FileMethodsAreScoredBesideVl) {
  const ScenarioResult first = RunScenario(scenario_, options_);
  ASSERT_TRUE(first.runs[0].ok());
  // Another system's same-day trajectory: the ground truth 0.05 m off.
  Trajectory other;
  for (const RunResult& run : first.runs) {
    if (run.query != "same-day") continue;
    other = ReadTum(run.files.ground_truth);
    break;
  }
  ASSERT_FALSE(other.empty());
  for (StampedPose& p : other) p.world_from_cam.translation.y() += 0.05;
  WriteTum(dir_ / "other-street-same-day.txt", other);
  testing::WriteText(dir_ / "fake.yaml",
                     testing::FakeScenario() +
                         "methods: [vl, {name: other, file: "
                         "\"other-{dataset}-{query}.txt\"}]\n");
  scenario_ = ReadScenario(dir_ / "fake.yaml");
  fs::remove(log_);
  const ScenarioResult results = RunScenario(scenario_, options_);
  EXPECT_EQ(CountLines(log_, "vl-localize"), 0);  // Nothing redone.
  ASSERT_EQ(results.runs.size(), 8u);
  for (const RunResult& run : results.runs) {
    SCOPED_TRACE(run.id);
    ASSERT_EQ(run.methods.size(), 1u);
    const MethodResult& m = run.methods[0];
    EXPECT_EQ(m.name, "other");
    if (run.query != "same-day") {
      EXPECT_EQ(m.status, RunStatus::kFailed);
      EXPECT_NE(m.error.find("no such file"), std::string::npos) << m.error;
      continue;
    }
    ASSERT_EQ(m.status, RunStatus::kOk) << m.error;
    ASSERT_TRUE(m.errors.has_value());
    EXPECT_NEAR(m.errors->position_m.median, 0.05, 1e-6);
    EXPECT_DOUBLE_EQ(m.errors->coverage, 1.0);
    EXPECT_NEAR(m.median_ratio.value(), run.errors->position_m.median / 0.05,
                1e-9);
    EXPECT_TRUE(fs::exists(options_.out_dir / m.files.errors_csv));
  }
  const ScenarioResult on_disk =
      ReadScenarioResult(options_.out_dir / "results.json");
  EXPECT_EQ(ToJson(on_disk), ToJson(results));
}

TEST_F(RunnerTest, ResumesWithoutRedoingFinishedRuns) {
  RunScenario(scenario_, options_);
  // An interrupted sweep: one run's outputs are gone.
  const fs::path runs = options_.out_dir / "runs";
  fs::remove_all(runs / "street_same-day_mf0-all_c1_offline");
  fs::remove(log_);
  const ScenarioResult results = RunScenario(scenario_, options_);
  EXPECT_EQ(results.runs.size(), 8u);
  EXPECT_EQ(CountLines(log_, "vl-synth"), 0);
  EXPECT_EQ(CountLines(log_, "vl-build"), 0);
  EXPECT_EQ(CountLines(log_, "vl-localize"), 1);
  EXPECT_EQ(CountLines(log_, "vl-localize same-day 1 offline"), 1);
  // A changed build setting is a new model, so its runs are redone.
  scenario_.build.window = 60;
  fs::remove(log_);
  RunScenario(scenario_, options_);
  EXPECT_EQ(CountLines(log_, "vl-build"), 2);
  EXPECT_EQ(CountLines(log_, "vl-localize"), 8);
}

TEST_F(RunnerTest, ChangedToolRedoesWhatItMade) {
  // A copy of the fake tools, so one can be changed as a rebuild would.
  const fs::path tools = dir_ / "tools";
  fs::copy(testing::FakeToolsDir(), tools, fs::copy_options::recursive);
  options_.tools_dir = tools;
  RunScenario(scenario_, options_);
  const auto change = [&](const std::string& tool) {
    std::ofstream(tools / tool, std::ios::app) << "# rebuilt\n";
  };
  change("vl-localize");
  fs::remove(log_);
  RunScenario(scenario_, options_);
  EXPECT_EQ(CountLines(log_, "vl-build"), 0);
  EXPECT_EQ(CountLines(log_, "vl-localize"), 8);
  change("vl-build");
  fs::remove(log_);
  RunScenario(scenario_, options_);
  EXPECT_EQ(CountLines(log_, "vl-synth"), 0);
  EXPECT_EQ(CountLines(log_, "vl-build"), 2);
  EXPECT_EQ(CountLines(log_, "vl-localize"), 8);
  // Unchanged tools: everything is reused.
  fs::remove(log_);
  RunScenario(scenario_, options_);
  EXPECT_EQ(CountLines(log_, "vl-build"), 0);
  EXPECT_EQ(CountLines(log_, "vl-localize"), 0);
}

TEST_F(RunnerTest, MissingToolMarksRunsFailed) {
  options_.tools_dir = dir_ / "no-tools";
  const ScenarioResult results = RunScenario(scenario_, options_);
  ASSERT_FALSE(results.runs.empty());
  for (const RunResult& run : results.runs) {
    EXPECT_EQ(run.status, RunStatus::kFailed);
    EXPECT_NE(run.error.find("vl-synth not found"), std::string::npos);
  }
}

TEST(SubprocessTest, ExitCodesAffinityAndLogs) {
  const fs::path dir = testing::FreshDir("subprocess");
  ProcessOptions po;
  po.argv = {"/bin/sh", "-c",
             "grep Cpus_allowed_list /proc/self/status; exit 4"};
  po.log_file = dir / "log.txt";
  po.cpus = 1;
  const ProcessResult r = RunProcess(po);
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_FALSE(r.ok());
  const std::string log = ReadFile(po.log_file);
  const std::string first = std::to_string(AllowedCpus().front());
  EXPECT_NE(log.find("Cpus_allowed_list:\t" + first + "\n"), std::string::npos)
      << log;
  po.argv = {(dir / "missing").string()};
  EXPECT_FALSE(RunProcess(po).started);
  EXPECT_EQ(FindTool("sh", dir), fs::path());
  EXPECT_FALSE(FindTool("sh", "").empty());
  fs::remove_all(dir);
}

TEST(ContentHashTest, StableAndSensitive) {
  EXPECT_EQ(ContentHash(""), "cbf29ce484222325");
  EXPECT_NE(ContentHash("a"), ContentHash("b"));
  EXPECT_EQ(ContentHash("abc").size(), 16u);
}

}  // namespace
}  // namespace vl
