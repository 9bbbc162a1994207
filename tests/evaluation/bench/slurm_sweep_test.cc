// The CI scenario through a real Slurm: a single-node cluster on this
// machine that slurm_test.sh starts (it sets SLURM_CONF and VL_SLURM_WORK,
// a scratch folder) and stops. The Slurm executor's deterministic results
// must be identical to the local executor's, and a vl-bench killed mid-sweep
// and rerun with --resume must neither lose nor repeat a job. Wall times, and
// whether the real-time runs met the scenario's expectations, are printed,
// not asserted: both depend on the machine's load.
//
// VL_SLURM_DATASETS may name an earlier output folder of the CI scenario
// (CI's accuracy gate, out/bench/ci): the executor comparison then starts
// both executors from its generated datasets (DIR/cache/datasets, reused by
// their keys when the same vl-synth made them), so that it times and compares
// the models and runs. The resume sweep always starts cold, so that a
// dataset made through Slurm is compared with the local executor's too.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/base/csv.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// frames.csv columns that are measured times, so differ between any two runs.
const std::set<std::string> kTimingColumns = {
    "extract_ms", "match_ms", "track_ms", "pose_ms", "filter_ms", "latency_ms"};

fs::path Work() { return std::getenv("VL_SLURM_WORK"); }

ProcessResult Bench(const fs::path& out, std::vector<std::string> extra,
                    std::function<void(int)> on_start = {}) {
  ProcessOptions po;
  po.argv = {vl::testing_util::ToolPath("vl-bench").string(),
             (vl::testing_util::SourceDir() / "scenarios" / "ci.yaml").string(),
             "--out", out.string()};
  po.argv.insert(po.argv.end(), extra.begin(), extra.end());
  po.log_file = out.string() + ".log";
  po.append_log = true;
  po.on_start = std::move(on_start);
  return RunProcess(po);
}

std::vector<std::string> DataLines(const fs::path& path) {
  std::vector<std::string> lines;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind('#', 0) != 0) lines.push_back(line);
  }
  return lines;
}

std::vector<std::vector<std::string>> FramesWithoutTiming(
    const fs::path& path) {
  const CsvTable table = ReadCsv(path);
  std::vector<std::vector<std::string>> rows = {{}};
  for (const std::string& name : table.header()) {
    if (!kTimingColumns.count(name)) rows[0].push_back(name);
  }
  for (const CsvRow& row : table.rows()) {
    rows.emplace_back();
    for (std::size_t c = 0; c < table.header().size(); ++c) {
      if (!kTimingColumns.count(table.header()[c])) {
        rows.back().push_back(row.fields[c]);
      }
    }
  }
  return rows;
}

// The figures of a results.json run that do not depend on timing.
json Figures(const json& run) {
  json figures;
  for (const char* key : {"status", "position_error_m", "rotation_error_deg",
                          "coverage", "within_m", "bins", "gt_frames",
                          "matched_frames", "raw", "key", "model_hash"}) {
    figures[key] = run.value(key, json());
  }
  const json build = run.value("build", json::object());
  for (const char* key :
       {"points", "descriptors", "registered_frames", "selected_frames"}) {
    figures["build"][key] = build.value(key, json());
  }
  return figures;
}

json Results(const fs::path& dir) {
  return json::parse(ReadFile(dir / "results.json"));
}

// What differs between two output folders of the CI scenario: each offline
// run's trajectory, per-frame errors and frames.csv (timing columns left
// out), and its results figures.
std::vector<std::string> Differences(const fs::path& a, const fs::path& b) {
  std::vector<std::string> diffs;
  std::map<std::string, json> runs_b;
  for (const json& run : Results(b)["runs"]) runs_b[run["id"]] = run;
  for (const json& run : Results(a)["runs"]) {
    const std::string id = run["id"];
    if (!runs_b.count(id)) {
      diffs.push_back("run " + id + " missing");
      continue;
    }
    // A real-time run's poses depend on the machine's timing: only that it
    // was made, of the same key and model, is compared.
    if (run["settings"].value("mode", "") == "realtime") {
      for (const char* key : {"status", "key", "model_hash"}) {
        if (run.value(key, json()) != runs_b[id].value(key, json())) {
          diffs.push_back(std::string(key) + " of " + id);
        }
      }
      continue;
    }
    if (Figures(run) != Figures(runs_b[id])) {
      diffs.push_back("results figures of " + id + ": " + Figures(run).dump() +
                      " vs " + Figures(runs_b[id]).dump());
    }
    const fs::path ra = a / "runs" / id, rb = b / "runs" / id;
    for (const char* file :
         {"trajectory.txt", "errors.csv", "errors_raw.csv"}) {
      if (!fs::exists(rb / file) ||
          DataLines(ra / file) != DataLines(rb / file)) {
        diffs.push_back(id + "/" + file);
      }
    }
    if (!fs::exists(rb / "frames.csv") ||
        FramesWithoutTiming(ra / "frames.csv") !=
            FramesWithoutTiming(rb / "frames.csv")) {
      diffs.push_back(id + "/frames.csv");
    }
  }
  return diffs;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

// Every job.json below `dir`, by path, with its contents.
std::map<fs::path, std::string> JobRecords(const fs::path& dir) {
  std::map<fs::path, std::string> records;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename() == "job.json") records[e.path()] = ReadFile(e);
  }
  return records;
}

// Copies the generated datasets of VL_SLURM_DATASETS's folder into `out`'s
// cache; returns their job records (none when there is nothing to copy).
std::map<fs::path, std::string> SeedDatasets(const fs::path& out) {
  const char* from = std::getenv("VL_SLURM_DATASETS");
  if (!from || !*from) return {};
  const fs::path datasets = fs::path(from) / "cache" / "datasets";
  if (!fs::is_directory(datasets)) return {};
  fs::create_directories(out / "cache");
  fs::copy(datasets, out / "cache" / "datasets",
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return JobRecords(out / "cache" / "datasets");
}

// How often each job script below `dir` was submitted, from the queue
// (the test cluster keeps ended jobs listed for an hour).
std::map<std::string, int> Submissions(const fs::path& dir) {
  ProcessOptions po;
  po.argv = {"squeue", "--me", "--noheader", "--states=all", "--format=%o"};
  po.capture_stdout = true;
  const ProcessResult r = RunProcess(po);
  EXPECT_TRUE(r.ok()) << r.Describe();
  std::map<std::string, int> count;
  std::istringstream lines(r.stdout_text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(dir.string(), 0) == 0) ++count[line];
  }
  return count;
}

int EntriesIn(const fs::path& submitted) {
  try {
    return fs::exists(submitted)
               ? static_cast<int>(json::parse(ReadFile(submitted)).size())
               : 0;
  } catch (const json::exception&) {
    return 0;  // Being replaced (atomic rename): look again.
  }
}

class SlurmSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::getenv("SLURM_CONF") || !std::getenv("VL_SLURM_WORK")) {
      GTEST_SKIP() << "needs the single-node Slurm that slurm_test.sh starts";
    }
  }
};

TEST_F(SlurmSweep, GivesTheLocalExecutorsResults) {
  const auto seeded_local = SeedDatasets(Work() / "local");
  const auto seeded_slurm = SeedDatasets(Work() / "slurm");
  const ProcessResult local = Bench(Work() / "local", {});
  ASSERT_TRUE(local.exit_code == 0 || local.exit_code == 3)
      << local.Describe() << ", see " << Work() << "/local.log";
  const ProcessResult slurm =
      Bench(Work() / "slurm", {"--executor", "slurm", "--poll", "1"});
  // Not the same exit code: whether the real-time runs meet the scenario's
  // expectations (else exit 3) depends on the machine's load while they run.
  // What must agree, every offline figure, is compared below.
  ASSERT_TRUE(slurm.exit_code == 0 || slurm.exit_code == 3)
      << slurm.Describe() << ", see " << Work() << "/slurm.log";
  const std::vector<std::string> diffs =
      Differences(Work() / "local", Work() / "slurm");
  EXPECT_TRUE(diffs.empty()) << Joined(diffs);
  for (const json& run : Results(Work() / "slurm")["runs"]) {
    EXPECT_FALSE(run.value("node", "").empty()) << run["id"];
    EXPECT_FALSE(run.value("cpu_model", "").empty()) << run["id"];
  }
  // The seeded datasets were reused when their records were left alone.
  const bool reused =
      !seeded_local.empty() &&
      JobRecords(Work() / "local" / "cache" / "datasets") == seeded_local &&
      JobRecords(Work() / "slurm" / "cache" / "datasets") == seeded_slurm;
  const int jobs = EntriesIn(Work() / "slurm" / "slurm" / "submitted.json");
  std::printf(
      "CI scenario from %s: local executor %.1f s, slurm executor %.1f s "
      "wall: slurm/local %.2fx (target <= 1.2x), %+.2f s per slurm job (%d "
      "jobs); results %s; exit codes %d (local), %d (slurm)\n",
      reused ? "cached datasets (models and runs made)" : "cold caches",
      local.wall_s, slurm.wall_s, slurm.wall_s / local.wall_s,
      (slurm.wall_s - local.wall_s) / std::max(jobs, 1), jobs,
      diffs.empty() ? "IDENTICAL" : "DIFFERENT", local.exit_code,
      slurm.exit_code);
}

TEST_F(SlurmSweep, ResumesAfterVlBenchIsKilledMidSweep) {
  const fs::path dir = Work() / "resume";
  const std::vector<std::string> slurm = {"--executor", "slurm", "--poll", "1"};
  std::atomic<int> pid{0};
  std::thread first([&] { Bench(dir, slurm, [&](int p) { pid = p; }); });
  // Mid-sweep: the dataset is made and the model and runs are submitted.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::minutes(30);
  while (EntriesIn(dir / "slurm" / "submitted.json") < 2 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_GT(pid.load(), 0);
  ::kill(pid, SIGKILL);
  first.join();
  const std::map<fs::path, std::string> finished = JobRecords(dir);
  const int submitted = EntriesIn(dir / "slurm" / "submitted.json");
  ASSERT_GE(submitted, 2) << "vl-bench did not reach the second wave";

  const ProcessResult again =
      Bench(dir, {"--executor", "slurm", "--poll", "1", "--resume"});
  ASSERT_TRUE(again.exit_code == 0 || again.exit_code == 3)
      << again.Describe() << ", see " << dir << ".log";
  const std::map<fs::path, std::string> after = JobRecords(dir);
  int unchanged = 0;
  for (const auto& [path, record] : finished) {
    ASSERT_TRUE(after.count(path)) << path << " lost";
    EXPECT_EQ(after.at(path), record) << path << " was run again";
    unchanged += after.at(path) == record;
  }
  int repeated = 0;
  for (const auto& [script, times] : Submissions(dir)) {
    EXPECT_EQ(times, 1) << script << " submitted " << times << " times";
    repeated += times - 1;
  }
  for (const json& run : Results(dir)["runs"]) {
    EXPECT_EQ(run.value("status", ""), "ok") << run["id"];
  }
  if (fs::exists(Work() / "local" / "results.json")) {
    const std::vector<std::string> diffs = Differences(Work() / "local", dir);
    EXPECT_TRUE(diffs.empty()) << Joined(diffs);
  }
  std::printf(
      "resume: vl-bench killed with %zu jobs finished and %d submitted; "
      "rerun with --resume: %d of the %zu finished records unchanged, %d "
      "jobs submitted twice, %zu jobs in all\n",
      finished.size(), submitted, unchanged, finished.size(), repeated,
      after.size());
}

}  // namespace
}  // namespace vl
