#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "evaluation/bench/executor.h"
#include "localizer/base/progress.h"

namespace vl {

// How a sweep's jobs are submitted to Slurm. Every field but the last three
// is an sbatch setting; empty = the cluster's default.
struct SlurmOptions {
  std::string partition;      // sbatch --partition.
  std::string account;        // sbatch --account.
  std::string time;           // sbatch --time per job ("30", "2:00:00", ...).
  std::string memory = "8G";  // sbatch --mem per job (Slurm's units: M, G).
  // More sbatch arguments, passed as they are ("--qos=short",
  // "--constraint=avx2"); they come after vl-bench's own, so they win.
  std::vector<std::string> sbatch_args;
  // --cpus-per-task of jobs without a core budget (datasets, models), which
  // are planned with the CPUs vl-bench may use as their thread count;
  // 0 = that count.
  int default_cpus = 0;
  // Longest wait between two looks at the queue, s; a job's end is seen at
  // once where the filesystem reports its Slurm log closed (inotify).
  double poll_s = 5.0;
  // Take over the jobs an earlier vl-bench on the same folder left queued or
  // running instead of refusing to start beside them.
  bool resume = false;
  // The job runner (vl-bench-job); empty = next to the running executable,
  // then PATH.
  std::filesystem::path job_runner;

  void Check() const;
};

// Runs a sweep's jobs as Slurm batch jobs: each command job is one sbatch
// job asking for its core budget (--cpus-per-task; vl-bench-job pins the
// tool to the CPUs Slurm gave it) and `memory`, depending on the jobs it
// needs (--dependency=afterok, cancelled when one fails). The job's script is
// its JobSpec, run by vl-bench-job on the node, which leaves the same job.json
// record a local run does (with the node and CPU model), so outcomes are read
// from the shared output folder: a job with its record is done, whatever the
// queue lists yet. In-process jobs (the COLMAP peer's) run here once their
// dependencies are done.
//
// A job that ends without a successful record is a failed job naming its
// Slurm log; one whose dependency failed is skipped. Submitted job ids are
// kept in DIR/slurm/submitted.json: a later vl-bench with `resume` waits for
// those still queued or running instead of submitting them again (finished
// jobs are found by their records, as always). Progress: jobs done, queued
// and running.
class SlurmExecutor : public Executor {
 public:
  // Throws ConfigError when sbatch, squeue or the job runner is not found.
  SlurmExecutor(std::filesystem::path bench_dir, SlurmOptions options,
                ProgressCallback progress);
  std::vector<JobOutcome> Execute(const std::vector<Job>& jobs) override;

 private:
  std::filesystem::path bench_dir_;
  SlurmOptions options_;
  std::filesystem::path job_runner_;
  ProgressCallback progress_;
};

}  // namespace vl
