#include "evaluation/results/merge.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "evaluation/results/provenance.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/error.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

ScenarioResult Results(const std::string& scenario, const std::string& date) {
  ScenarioResult r;
  r.scenario = scenario;
  r.provenance = Provenance{"c-" + date, date, "m"};
  RunResult run;
  run.id = "street_same-day";
  run.dataset = "street";
  run.query = "same-day";
  run.status = RunStatus::kOk;
  run.files.trajectory = "runs/street_same-day/trajectory.txt";
  run.files.ground_truth = "/data/gt.txt";
  ErrorSummary e;
  e.position_m.median = date == "day1" ? 0.1 : 0.2;
  run.errors = e;
  MethodResult m;
  m.name = "orb";
  m.files.errors_csv = "runs/street_same-day/orb-errors.csv";
  run.methods = {m};
  FoldResult f;
  f.dir = "runs/street_same-day/folds/a";
  run.folds = {f};
  r.runs = {run};
  return r;
}

TEST(MergeTest, TwoRunsOfOneScenarioMakeOneResultWithAbsolutePaths) {
  const fs::path dir = fs::temp_directory_path() / "vl_merge_test";
  fs::remove_all(dir);
  for (const char* sub : {"a", "b", "c", "merged"}) {
    fs::create_directories(dir / sub);
  }
  WriteScenarioResult(dir / "a" / "results.json", Results("ci", "day1"));
  WriteScenarioResult(dir / "b" / "results.json", Results("ci", "day2"));
  const ScenarioResult m =
      MergeResults({dir / "a" / "results.json", dir / "b" / "results.json"});
  EXPECT_EQ(m.scenario, "ci");
  EXPECT_EQ(m.provenance->date, "day1");
  ASSERT_EQ(m.runs.size(), 2u);
  EXPECT_EQ(m.runs[0].id, "street_same-day");
  EXPECT_EQ(m.runs[1].id, "street_same-day~2");
  EXPECT_DOUBLE_EQ(m.runs[1].errors->position_m.median, 0.2);
  EXPECT_EQ(m.runs[0].files.trajectory,
            dir / "a" / "runs/street_same-day/trajectory.txt");
  EXPECT_EQ(m.runs[1].files.trajectory,
            dir / "b" / "runs/street_same-day/trajectory.txt");
  EXPECT_EQ(m.runs[1].files.ground_truth, "/data/gt.txt");
  EXPECT_EQ(m.runs[1].methods[0].files.errors_csv,
            dir / "b" / "runs/street_same-day/orb-errors.csv");
  EXPECT_EQ(m.runs[0].folds[0].dir, dir / "a" / "runs/street_same-day/folds/a");
  // Written elsewhere, the merged results read back the same.
  WriteScenarioResult(dir / "merged" / "results.json", m);
  EXPECT_EQ(ToJson(ReadScenarioResult(dir / "merged" / "results.json")),
            ToJson(m));
  // Of two scenarios, the merge is "merged".
  WriteScenarioResult(dir / "c" / "results.json", Results("kitti", "day3"));
  EXPECT_EQ(
      MergeResults({dir / "a" / "results.json", dir / "c" / "results.json"})
          .scenario,
      "merged");
  EXPECT_THROW(MergeResults({}), ConfigError);
  EXPECT_THROW(MergeResults({dir / "none.json"}), FileError);
  fs::remove_all(dir);
}

TEST(ProvenanceTest, DateAndMachineAlwaysCommitInAGitTree) {
  const Provenance p = CurrentProvenance(vl::testing_util::SourceDir());
  EXPECT_EQ(p.date.size(), 20u);  // 2026-01-31T12:00:00Z
  EXPECT_EQ(p.date.back(), 'Z');
  EXPECT_NE(p.machine.find("cpus"), std::string::npos);
  const Provenance none = CurrentProvenance(fs::temp_directory_path());
  EXPECT_TRUE(none.commit.empty() || none.commit.size() == 40u);
}

}  // namespace
}  // namespace vl
