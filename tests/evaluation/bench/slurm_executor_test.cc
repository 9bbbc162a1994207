// The Slurm executor's bookkeeping against the fake sbatch/squeue/scancel of
// fake_slurm/ (which run each job at once) and the fake tools: what it asks
// Slurm for, failed and vanished jobs, refusing and resuming. The real
// scheduler is slurm_sweep_test's.
#include "evaluation/bench/slurm.h"

#include <cstdlib>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evaluation/bench/runner.h"
#include "evaluation/bench/scenario.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "tests/evaluation/bench/fake_bench.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kRun[] = "street_same-day_mf0-all_c1_offline";

class SlurmExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshDir("slurm");
    queue_ = dir_ / "queue";
    fs::create_directories(queue_);
    ::setenv("VL_FAKE_SLURM", queue_.c_str(), 1);
    path_ = std::getenv("PATH");
    const fs::path fakes = vl::testing_util::SourceDir() / "tests" /
                           "evaluation" / "bench" / "fake_slurm";
    ::setenv("PATH", (fakes.string() + ":" + path_).c_str(), 1);
    testing::WriteText(dir_ / "fake.yaml", testing::FakeScenario());
    scenario_ = ReadScenario(dir_ / "fake.yaml");
    options_.out_dir = dir_ / "out";
    options_.tools_dir = testing::FakeToolsDir();
    options_.executor = "slurm";
    options_.slurm.job_runner = vl::testing_util::ToolPath("vl-bench-job");
    options_.slurm.poll_s = 0.05;
  }
  void TearDown() override {
    ::setenv("PATH", path_.c_str(), 1);
    ::unsetenv("VL_FAKE_SLURM");
    ::unsetenv("VL_FAKE_SLURM_KILL");
    ::unsetenv("VL_FAKE_SLURM_COMPLETING");
    fs::remove_all(dir_);
  }

  // sbatch's arguments by job id, and how many jobs were submitted.
  std::map<int, std::string> Submitted() const {
    std::map<int, std::string> args;
    for (const auto& e : fs::directory_iterator(queue_)) {
      if (e.path().extension() == ".args") {
        args[std::stoi(e.path().stem().string())] = ReadFile(e.path());
      }
    }
    return args;
  }
  std::string SlurmIdOf(const std::string& job_name) const {
    const json log =
        json::parse(ReadFile(options_.out_dir / "slurm" / "submitted.json"));
    for (const auto& [key, entry] : log.items()) {
      if (entry["name"] == job_name) return entry["id"];
    }
    return "";
  }
  static const RunResult& Run(const ScenarioResult& results,
                              const std::string& id) {
    for (const RunResult& r : results.runs) {
      if (r.id == id) return r;
    }
    throw std::runtime_error("no run " + id);
  }

  fs::path dir_, queue_;
  std::string path_;
  Scenario scenario_;
  BenchOptions options_;
};

TEST_F(SlurmExecutorTest, GivesTheLocalExecutorsResults) {
  BenchOptions local = options_;
  local.executor = "local";
  local.out_dir = dir_ / "local";
  const ScenarioResult expected = RunScenario(scenario_, local);
  const ScenarioResult results = RunScenario(scenario_, options_);
  ASSERT_EQ(results.runs.size(), expected.runs.size());
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    const RunResult& r = results.runs[i];
    ASSERT_TRUE(r.ok()) << r.id << ": " << r.error;
    EXPECT_EQ(r.id, expected.runs[i].id);
    EXPECT_EQ(r.key, expected.runs[i].key);
    EXPECT_EQ(r.errors->position_m.median,
              expected.runs[i].errors->position_m.median);
    EXPECT_FALSE(r.node.empty());
    EXPECT_FALSE(r.cpu_model.empty());
  }
  // One dataset, two models, eight runs; each run asks for its cores and
  // waits for its model.
  const std::map<int, std::string> submitted = Submitted();
  ASSERT_EQ(submitted.size(), 11u);
  const std::string model = SlurmIdOf("model street mf0-all");
  const std::string& run =
      submitted.at(std::stoi(SlurmIdOf(std::string("run ") + kRun)));
  EXPECT_NE(run.find("--cpus-per-task=1\n"), std::string::npos) << run;
  EXPECT_NE(run.find("--mem=8G\n"), std::string::npos) << run;
  EXPECT_NE(run.find("--dependency=afterok:" + model + "\n"), std::string::npos)
      << run;
  // Everything done is found done: nothing is submitted again.
  RunScenario(scenario_, options_);
  EXPECT_EQ(Submitted().size(), 11u);
}

// A job's record is the last thing it writes: the job is done when its record
// is there, though the queue still lists it as ending.
TEST_F(SlurmExecutorTest, AJobIsDoneWhenItsRecordIsThere) {
  ::setenv("VL_FAKE_SLURM_COMPLETING", "200", 1);
  const ScenarioResult results = RunScenario(scenario_, options_);
  for (const RunResult& r : results.runs) EXPECT_TRUE(r.ok()) << r.id;
  const std::map<int, std::string> submitted = Submitted();
  ASSERT_EQ(submitted.size(), 11u);
  for (const auto& [id, args] : submitted) {
    const fs::path completing = queue_ / (std::to_string(id) + ".completing");
    ASSERT_TRUE(fs::exists(completing)) << "job " << id;
    EXPECT_GT(std::stoi(ReadFile(completing)), 0) << "job " << id;
  }
}

TEST_F(SlurmExecutorTest, PassesSiteSettingsThrough) {
  options_.slurm.partition = "short";
  options_.slurm.account = "lab";
  options_.slurm.time = "30";
  options_.slurm.sbatch_args = {"--qos=low"};
  RunScenario(scenario_, options_);
  // A copy: Submitted() returns a temporary map.
  const std::string args = Submitted().at(1);
  for (const char* flag : {"--partition=short\n", "--account=lab\n",
                           "--time=30\n", "--qos=low\n"}) {
    EXPECT_NE(args.find(flag), std::string::npos) << flag << " in " << args;
  }
}

TEST_F(SlurmExecutorTest, AKilledJobIsAFailedRunWithItsLog) {
  ::setenv("VL_FAKE_SLURM_KILL", (std::string("run_") + kRun).c_str(), 1);
  const ScenarioResult results = RunScenario(scenario_, options_);
  int ok = 0;
  for (const RunResult& r : results.runs) ok += r.ok();
  EXPECT_EQ(ok, 7);
  const RunResult& killed = Run(results, kRun);
  EXPECT_FALSE(killed.ok());
  EXPECT_NE(killed.error.find("OUT_OF_MEMORY"), std::string::npos)
      << killed.error;
  const auto log = killed.error.substr(killed.error.find(", see ") + 6);
  EXPECT_NE(ReadFile(log).find("oom_kill"), std::string::npos) << log;
}

TEST_F(SlurmExecutorTest, AFailedModelFailsItsRuns) {
  ::setenv("VL_FAKE_SLURM_KILL", "model_street_mf0-all", 1);
  const ScenarioResult results = RunScenario(scenario_, options_);
  for (const RunResult& r : results.runs) {
    const bool of_model = r.settings.compression.min_frames == 0;
    EXPECT_EQ(r.ok(), !of_model) << r.id << ": " << r.error;
    if (of_model) {
      EXPECT_NE(r.error.find("OUT_OF_MEMORY"), std::string::npos) << r.error;
    }
  }
}

TEST_F(SlurmExecutorTest, RefusesBesideLiveJobsAndResumesDeadOnes) {
  RunScenario(scenario_, options_);
  // vl-bench died while one run was still out: its output is gone and the
  // queue lists it running.
  fs::remove_all(options_.out_dir / "runs" / kRun);
  const std::string id = SlurmIdOf("run " + std::string(kRun));
  testing::WriteText(queue_ / id, "RUNNING\n");
  EXPECT_THROW(RunScenario(scenario_, options_), ConfigError);
  // Then the job died without finishing: --resume submits it again, and only
  // it.
  testing::WriteText(queue_ / id, "NODE_FAIL\n");
  options_.resume = true;
  const ScenarioResult results = RunScenario(scenario_, options_);
  for (const RunResult& r : results.runs) EXPECT_TRUE(r.ok()) << r.id;
  EXPECT_EQ(Submitted().size(), 12u);
  EXPECT_NE(SlurmIdOf("run " + std::string(kRun)), id);
}

TEST_F(SlurmExecutorTest, TakesOverAJobSubmittedButNotLogged) {
  RunScenario(scenario_, options_);
  // vl-bench died between sbatch and logging the job's id: the job is still
  // running, and only the queue (by its script) knows it.
  const std::string id = SlurmIdOf("run " + std::string(kRun));
  fs::remove_all(options_.out_dir / "runs" / kRun);
  const fs::path log_file = options_.out_dir / "slurm" / "submitted.json";
  json log = json::parse(ReadFile(log_file));
  for (auto it = log.begin(); it != log.end(); ++it) {
    if (it.value()["id"] == id) {
      log.erase(it);
      break;
    }
  }
  testing::WriteText(log_file, log.dump());
  testing::WriteText(queue_ / id, "RUNNING\n");
  EXPECT_THROW(RunScenario(scenario_, options_), ConfigError);
  // With --resume it is waited for (it ends on the queue's third listing),
  // not submitted again.
  testing::WriteText(queue_ / (id + ".polls"), "3\n");
  options_.resume = true;
  const ScenarioResult results = RunScenario(scenario_, options_);
  for (const RunResult& r : results.runs) EXPECT_TRUE(r.ok()) << r.id;
  EXPECT_EQ(Submitted().size(), 11u);
  EXPECT_EQ(SlurmIdOf("run " + std::string(kRun)), id);
  EXPECT_FALSE(fs::exists(queue_ / (id + ".polls")));
}

TEST_F(SlurmExecutorTest, AJobEndingAsTheResumeLooksIsNotSubmittedAgain) {
  RunScenario(scenario_, options_);
  // vl-bench died while a run was out, and the run ends just as the resumed
  // vl-bench first looks at the queue (after it looked for the run's record).
  const std::string id = SlurmIdOf("run " + std::string(kRun));
  fs::remove_all(options_.out_dir / "runs" / kRun);
  testing::WriteText(queue_ / id, "RUNNING\n");
  testing::WriteText(queue_ / (id + ".polls"), "1\n");
  options_.resume = true;
  const ScenarioResult results = RunScenario(scenario_, options_);
  for (const RunResult& r : results.runs) EXPECT_TRUE(r.ok()) << r.id;
  EXPECT_EQ(Submitted().size(), 11u);
  EXPECT_EQ(SlurmIdOf("run " + std::string(kRun)), id);
  EXPECT_TRUE(fs::exists(options_.out_dir / "runs" / kRun / "job.json"));
}

}  // namespace
}  // namespace vl
