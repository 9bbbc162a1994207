#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vl {

// Placeholders in a job's command line, substituted when it runs: the job's
// own output folder and the bench output folder (DIR). Commands are written
// with them, so a command's text, and so its key, does not depend on where
// DIR is.
inline constexpr char kJobOutToken[] = "{out}";
inline constexpr char kBenchDirToken[] = "{bench}";

enum class JobKind { kDataset, kModel, kLocalize, kPeerMap, kPeerQuery };

// A tool a job runs, as found.
struct ToolRef {
  std::string name;            // "vl-build".
  std::filesystem::path path;  // The executable.
  std::string hash;            // ContentHash of the executable.
};

// One step of a sweep that makes one artefact in its own output folder: a
// synthetic dataset, a model, a localization, the peer's map or query.
struct Job {
  std::string name;  // For progress and logs: "model street mf0-all".
  JobKind kind = JobKind::kLocalize;
  std::string tool;  // The tool's name.
  // The command: argv[0] is the tool's path, the rest may hold the
  // placeholders. Empty for in-process jobs.
  std::vector<std::string> argv;
  // An in-process job (several commands steered by vl-bench, as the COLMAP
  // peer's) instead of a command: run with the output folder, it returns an
  // error, or "" on success. Its key is made from the commands it runs.
  std::function<std::string(const std::filesystem::path& out)> action;
  std::string key;               // Cache key (JobKey).
  std::filesystem::path output;  // The output folder (absolute).
  std::string log;               // The command's output, with placeholders.
  // A file the job must leave in its output folder to have succeeded
  // ("model.vlm"); empty = the exit status decides.
  std::string product;
  std::vector<int> depends_on;  // Jobs (indices) that must succeed first.
  int cores = 0;       // CPUs the job is pinned to; 0 = all the executor has.
  bool rerun = false;  // Run even when its record says it is done.
};

// The cache key of what a job runs: a hash of the tool's name and content
// hash, its arguments with placeholders (argv[1..], or the commands of an
// in-process job), its core budget and the content hashes of its inputs.
std::string JobKey(const ToolRef& tool, const std::vector<std::string>& args,
                   int cores, const std::vector<std::string>& input_hashes);

// A job running `tool` with `args`, its key from JobKey over that very
// command. Every job builder (jobs.h) makes its command through this, so no
// key is written apart from the command it stands for.
Job CommandJob(std::string name, JobKind kind, const ToolRef& tool,
               std::vector<std::string> args, int cores,
               const std::vector<std::string>& input_hashes);

// `path` as a command argument: below `bench_dir` it is written relative to
// kBenchDirToken; other paths stay absolute.
std::string BenchPath(const std::filesystem::path& path,
                      const std::filesystem::path& bench_dir);

// `text` with the placeholders replaced by `out` and `bench_dir`.
std::string ExpandJobText(const std::string& text,
                          const std::filesystem::path& out,
                          const std::filesystem::path& bench_dir);

// A stable 64-bit FNV-1a hash as 16 hex digits (cache keys).
std::string ContentHash(const std::string& bytes);

// File-name safe: letters, digits, '-' and '.' kept, others '_'.
std::string SafeName(const std::string& text);

enum class JobState {
  kDone,     // Ran now and succeeded.
  kCached,   // Succeeded earlier under the same key; not run.
  kFailed,   // Ran and failed.
  kSkipped,  // Not run: a job it depends on failed.
};

struct JobOutcome {
  JobState state = JobState::kSkipped;
  std::string error;    // Why it failed or was skipped.
  std::string exit;     // How a command ended: "exit 0", "signal 9", ...
  double wall_s = 0.0;  // Seconds it ran (when it ran, then or earlier).
  // Where it ran (HostName, CpuModel), so that timings from different
  // machines are not compared unawares. Empty when it did not run.
  std::string node;
  std::string cpu_model;

  bool ok() const {
    return state == JobState::kDone || state == JobState::kCached;
  }
};

// Each job's output folder holds job.json once it has run: its key, command,
// state, error, exit, wall seconds, node and CPU model. A job is done when
// that record has its key and succeeded (and the job is not marked rerun).
std::optional<JobOutcome> CachedOutcome(const Job& job);
// The outcome job.json records under the job's key, failed or not (state
// kDone or kFailed), whether or not the job is marked rerun; nullopt when
// there is no such record. How an executor learns what a job that ran
// elsewhere did.
std::optional<JobOutcome> RecordedOutcome(const Job& job);
void RecordOutcome(const Job& job, const std::vector<std::string>& argv,
                   const JobOutcome& outcome);
// Removes the job's record, so that only a run yet to come can leave one.
void ForgetOutcome(const Job& job);

// Runs one job now, in this process or as a child process, with its output
// folder emptied first; records and returns the outcome. Exceptions of an
// in-process job become its failure.
JobOutcome RunJob(const Job& job, const std::filesystem::path& bench_dir);

// A command job as a self-contained JSON document (name, kind, tool, argv,
// key, output, log, product, cores and the bench folder), so that another
// process, on another machine of a cluster, can run it with RunJob. In-process
// jobs (Job::action) cannot be written: ConfigError.
nlohmann::json JobSpec(const Job& job, const std::filesystem::path& bench_dir);
// The job and bench folder of a JobSpec document; FileError naming `source`
// when a field is missing or of the wrong type.
Job JobFromSpec(const nlohmann::json& spec, const std::string& source,
                std::filesystem::path* bench_dir);

}  // namespace vl
