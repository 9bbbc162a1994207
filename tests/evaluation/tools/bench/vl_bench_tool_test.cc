// The CI gate end to end: vl-bench on fabricated runs (the fake tools of
// tests/evaluation/bench) exits 0 when its expectations are met and 3 when one
// is tightened beyond what was achieved, saying which run and figure.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "tests/evaluation/bench/fake_bench.h"
#include "tests/localizer/base/build_paths.h"
#include "tests/localizer/base/orphans.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

class VlBenchToolTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::FreshDir("tool"); }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs vl-bench on a scenario with `expect`; returns the exit code and
  // leaves its output in output_.
  int Bench(const std::string& expect,
            std::vector<std::string> extra = {"--no-report"}) {
    const fs::path scenario = dir_ / "fake.yaml";
    testing::WriteText(scenario, testing::FakeScenario(expect));
    ProcessOptions po;
    po.argv = {vl::testing_util::ToolPath("vl-bench").string(),
               scenario.string(),
               "--out",
               (dir_ / "out").string(),
               "--tools-dir",
               testing::FakeToolsDir().string()};
    po.argv.insert(po.argv.end(), extra.begin(), extra.end());
    po.log_file = dir_ / "output.txt";
    const ProcessResult r = RunProcess(po);
    output_ = ReadFile(po.log_file);
    return r.exit_code;
  }

  fs::path dir_;
  std::string output_;
};

// vl-bench killed (SIGKILL) while a tool runs a job: the tool goes with it,
// so that a rerun never meets it still writing the job's folder.
TEST_F(VlBenchToolTest, AToolDoesNotOutliveAKilledVlBench) {
  testing::OrphanCatcher catcher;
  const fs::path pid_file = dir_ / "vl-build.pid";
  testing::WriteText(dir_ / "fake.yaml", testing::FakeScenario());
  ProcessOptions po;
  po.argv = {vl::testing_util::ToolPath("vl-bench").string(),
             (dir_ / "fake.yaml").string(),
             "--out",
             (dir_ / "out").string(),
             "--tools-dir",
             testing::FakeToolsDir().string(),
             "--no-report"};
  po.environment = {"VL_FAKE_HANG=" + pid_file.string()};
  po.log_file = dir_ / "output.txt";
  std::atomic<int> bench_pid{0};
  po.on_start = [&](int pid) { bench_pid = pid; };
  std::thread bench([&] { RunProcess(po); });
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(pid_file) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(bench_pid.load(), 0);
  ::kill(bench_pid, SIGKILL);
  bench.join();
  ASSERT_TRUE(fs::exists(pid_file)) << ReadFile(po.log_file);
  const int tool_pid = std::stoi(ReadFile(pid_file));
  EXPECT_EQ(testing::OrphanCatcher::SignalThatEnds(
                tool_pid, std::chrono::milliseconds(2000)),
            SIGKILL);
}

// The fake runs achieve a median of 0.1 m (uncompressed) and 0.33 m
// (min_frames 10, mean descriptors), coverage 0.9.
TEST_F(VlBenchToolTest, GatePassesWhenExpectationsAreMet) {
  EXPECT_EQ(Bench("expect:\n  - {dataset: street, query: same-day, median_m: "
                  "0.4, coverage: 0.85}\n"),
            0)
      << output_;
  EXPECT_NE(output_.find("all 1 expectations met"), std::string::npos)
      << output_;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "results.json"));
}

TEST_F(VlBenchToolTest, GateExitsThreeWhenAnExpectationIsTightened) {
  ASSERT_EQ(Bench("expect:\n  - {dataset: street, median_m: 0.4}\n"), 0)
      << output_;
  // Tightened below the compressed model's 0.33 m: those runs fail; resumed,
  // so nothing is rerun.
  EXPECT_EQ(Bench("expect:\n  - {dataset: street, median_m: 0.3}\n"), 3)
      << output_;
  EXPECT_NE(output_.find("EXPECTATION FAILED: run "
                         "street_same-day_mf10-mean_c2_offline: median_m = "
                         "0.33, expected <= 0.3 (short by 0.03"),
            std::string::npos)
      << output_;
  EXPECT_EQ(output_.find("mf0-all_c2_offline: median_m"), std::string::npos)
      << output_;
  EXPECT_EQ(Bench("expect:\n  - {dataset: street, coverage: 0.95}\n"), 3)
      << output_;
  EXPECT_NE(output_.find("coverage = 0.9, expected >= 0.95"), std::string::npos)
      << output_;
  // The gate alone, on the results already there.
  EXPECT_EQ(Bench("expect:\n  - {dataset: street, median_m: 0.3}\n",
                  {"--no-report", "--report-only"}),
            3)
      << output_;
}

TEST_F(VlBenchToolTest, UsageAndScenarioErrors) {
  ProcessOptions po;
  po.argv = {vl::testing_util::ToolPath("vl-bench").string(), "--bogus"};
  po.log_file = dir_ / "usage.txt";
  EXPECT_EQ(RunProcess(po).exit_code, 2);
  po.argv = {vl::testing_util::ToolPath("vl-bench").string(), "--help"};
  EXPECT_EQ(RunProcess(po).exit_code, 0);
  EXPECT_EQ(Bench("bogus_key: 1\n"), 1);
  EXPECT_NE(output_.find("line 12: 'bogus_key'"), std::string::npos) << output_;
}

}  // namespace
}  // namespace vl
