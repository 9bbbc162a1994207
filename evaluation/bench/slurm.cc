#include "evaluation/bench/slurm.h"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "localizer/base/cpu_affinity.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"

namespace vl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// squeue failures in a row after which the jobs still out are given up as
// failed (with the poll interval, a few minutes of an unreachable
// controller), so that vl-bench never waits forever; --resume takes them
// over again.
constexpr int kMaxQueueFailures = 40;
// Looks at the queue after a job ended, spanning at least the poll interval,
// before its missing record makes it a failure (a shared filesystem may show
// the file late).
constexpr int kRecordGracePolls = 3;
// The kernel's limit on a "#!" line, less room for the newline (Linux).
constexpr std::size_t kMaxShebang = 250;

// Slurm's states of a job that has not ended yet (squeue %T).
bool IsActive(const std::string& state) {
  static const char* const kActive[] = {
      "PENDING",   "RUNNING",     "CONFIGURING",  "COMPLETING", "SUSPENDED",
      "REQUEUED",  "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING",   "SIGNALING",
      "STAGE_OUT", "STOPPED",     "RESV_DEL_HOLD"};
  return std::any_of(std::begin(kActive), std::end(kActive),
                     [&](const char* s) { return state == s; });
}

std::string Trimmed(std::string text) {
  while (!text.empty() &&
         std::isspace(static_cast<unsigned char>(text.back()))) {
    text.pop_back();
  }
  const auto start = text.find_first_not_of(" \t\n");
  return start == std::string::npos ? "" : text.substr(start);
}

ProcessResult RunSlurmCommand(std::vector<std::string> argv) {
  ProcessOptions po;
  po.argv = std::move(argv);
  po.capture_stdout = true;
  po.capture_stderr = true;
  po.timeout_s = 300.0;  // A controller that never answers is a failure.
  return RunProcess(po);
}

std::string Failure(const std::string& what, const ProcessResult& r) {
  const std::string said = Trimmed(r.stderr_text);
  return what + " " + r.Describe() + (said.empty() ? "" : ": " + said);
}

struct QueueEntry {
  std::string state;   // squeue %T: "PENDING", "RUNNING", "COMPLETED", ...
  std::string reason;  // squeue %r: "Dependency", "Resources", "None", ...
  std::string script;  // squeue %o: the batch script's path.
};
using QueueSnapshot = std::map<std::string, QueueEntry>;  // By job id.

// This user's jobs in every state the controller still remembers; nullopt
// with *error when squeue fails.
std::optional<QueueSnapshot> ReadQueue(std::string* error) {
  const ProcessResult r = RunSlurmCommand(
      {"squeue", "--me", "--noheader", "--states=all", "--format=%i|%T|%r|%o"});
  if (!r.ok()) {
    *error = Failure("squeue", r);
    return std::nullopt;
  }
  QueueSnapshot queue;
  std::istringstream lines(r.stdout_text);
  for (std::string line; std::getline(lines, line);) {
    const auto a = line.find('|');
    const auto b = line.find('|', a == std::string::npos ? a : a + 1);
    const auto c = line.find('|', b == std::string::npos ? b : b + 1);
    if (c == std::string::npos) continue;
    queue[Trimmed(line.substr(0, a))] = {line.substr(a + 1, b - a - 1),
                                         Trimmed(line.substr(b + 1, c - b - 1)),
                                         Trimmed(line.substr(c + 1))};
  }
  return queue;
}

// How a job the queue no longer lists ended, from accounting; "" when
// accounting is off or does not know it.
std::string AccountedState(const std::string& id) {
  const ProcessResult r =
      RunSlurmCommand({"sacct", "--noheader", "--parsable2", "--allocations",
                       "--jobs", id, "--format=State,ExitCode"});
  if (!r.ok()) return "";
  return Trimmed(r.stdout_text.substr(0, r.stdout_text.find('\n')));
}

// Wakes vl-bench when a job's Slurm log is closed, which is when the job's
// process ended, so that its end is seen at once rather than at the next
// look at the queue. Where the filesystem does not report it (another node's
// writes to a network filesystem, or no inotify) Wait just sleeps.
class LogWatch {
 public:
  explicit LogWatch(const fs::path& logs)
      : fd_(inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {
    if (fd_ >= 0 && inotify_add_watch(fd_, logs.c_str(), IN_CLOSE_WRITE) < 0) {
      close(fd_);
      fd_ = -1;
    }
    if (fd_ < 0) spdlog::debug("no inotify on {}: polling only", logs.string());
  }
  ~LogWatch() {
    if (fd_ >= 0) close(fd_);
  }
  LogWatch(const LogWatch&) = delete;
  LogWatch& operator=(const LogWatch&) = delete;

  // Blocks until a log is closed or `timeout` passes.
  void Wait(std::chrono::duration<double> timeout) {
    if (fd_ < 0) {
      std::this_thread::sleep_for(timeout);
      return;
    }
    pollfd p = {fd_, POLLIN, 0};
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(timeout);
    if (poll(&p, 1, static_cast<int>(ms.count())) <= 0) return;
    alignas(inotify_event) char events[4096];
    while (read(fd_, events, sizeof(events)) > 0) {
    }
  }

 private:
  int fd_;
};

// DIR/slurm/submitted.json: the Slurm job id of each job key submitted on
// DIR, rewritten atomically after every submission.
class SubmissionLog {
 public:
  explicit SubmissionLog(fs::path file) : file_(std::move(file)) {
    if (!fs::exists(file_)) return;
    try {
      entries_ = json::parse(ReadFile(file_));
    } catch (const json::exception& e) {
      throw FileError(file_.string(), std::string("not JSON: ") + e.what());
    }
  }
  std::string IdOf(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? "" : it->value("id", "");
  }
  void Set(const Job& job, const std::string& id) {
    entries_[job.key] = {{"id", id}, {"name", job.name}};
    WriteFileAtomic(file_, entries_.dump(2) + "\n");
  }

 private:
  fs::path file_;
  json entries_ = json::object();
};

// One Execute call: every job's outcome, found cached, run here (in-process
// jobs), or submitted and watched in the queue until it ends.
class SlurmSweep {
 public:
  SlurmSweep(const fs::path& bench_dir, const SlurmOptions& options,
             const fs::path& runner, const ProgressCallback& progress,
             const std::vector<Job>& jobs)
      : bench_dir_(bench_dir),
        options_(options),
        runner_(runner),
        progress_(progress),
        jobs_(jobs),
        outcomes_(jobs.size()),
        tracked_(jobs.size()),
        log_(bench_dir / "slurm" / "submitted.json") {}

  std::vector<JobOutcome> Run();

 private:
  struct Tracked {
    std::string id;      // Slurm job id; empty = not submitted.
    int pass = 0;        // The pass that submitted it.
    int unrecorded = 0;  // Looks since it ended without a record.
    // When it was first seen ended without a record.
    std::chrono::steady_clock::time_point ended;
  };

  void TakeOverEarlierJobs();
  bool Step(const QueueSnapshot& queue);
  bool StepJob(std::size_t i, const QueueSnapshot& queue);
  void Submit(std::size_t i);
  std::vector<std::string> SbatchArgv(const Job& job,
                                      const std::vector<std::string>& after,
                                      const fs::path& script) const;
  std::optional<JobOutcome> Ended(std::size_t i, const QueueEntry* entry);
  void Resolve(std::size_t i, JobOutcome outcome);
  void GiveUp(const std::string& why);
  void Report(const QueueSnapshot& queue) const;
  std::string LiveJobOf(std::size_t i, const QueueSnapshot& queue) const;
  // The job's batch script: its spec, run by the job runner on its "#!"
  // line.
  fs::path Script(std::size_t i) const {
    return (bench_dir_ / "slurm" / "jobs" /
            (SafeName(jobs_[i].name) + "-" + jobs_[i].key + ".job"))
        .lexically_normal();
  }
  fs::path SlurmLog(std::size_t i) const {
    return bench_dir_ / "slurm" / "logs" /
           (SafeName(jobs_[i].name) + "-" + tracked_[i].id + ".log");
  }
  bool AllResolved() const {
    return std::all_of(outcomes_.begin(), outcomes_.end(),
                       [](const auto& o) { return o.has_value(); });
  }

  const fs::path& bench_dir_;
  const SlurmOptions& options_;
  const fs::path& runner_;
  const ProgressCallback& progress_;
  const std::vector<Job>& jobs_;
  std::vector<std::optional<JobOutcome>> outcomes_;
  std::vector<Tracked> tracked_;
  SubmissionLog log_;
  int pass_ = 0;
  int ran_ = 0;  // Jobs that ended in this call (for the rate).
  std::chrono::steady_clock::time_point start_ =
      std::chrono::steady_clock::now();
};

std::vector<JobOutcome> SlurmSweep::Run() {
  for (std::size_t i = 0; i < jobs_.size(); ++i) {
    outcomes_[i] = CachedOutcome(jobs_[i]);
  }
  TakeOverEarlierJobs();
  QueueSnapshot queue;
  int queue_failures = 0;
  LogWatch watch(bench_dir_ / "slurm" / "logs");
  auto wait = std::chrono::duration<double>(std::min(1.0, options_.poll_s));
  for (pass_ = 1;; ++pass_) {
    const bool changed = Step(queue);
    Report(queue);
    if (AllResolved()) break;
    if (!changed) {
      watch.Wait(wait);
      wait =
          std::min(wait * 1.5, std::chrono::duration<double>(options_.poll_s));
    }
    std::string error;
    if (auto read = ReadQueue(&error)) {
      queue = std::move(*read);
      queue_failures = 0;
    } else if (++queue_failures >= kMaxQueueFailures) {
      GiveUp(error);
    } else {
      spdlog::warn("{} (try {} of {})", error, queue_failures,
                   kMaxQueueFailures);
    }
  }
  std::vector<JobOutcome> outcomes;
  for (auto& o : outcomes_) outcomes.push_back(std::move(*o));
  return outcomes;
}

// Jobs an earlier vl-bench submitted on this folder and the queue still
// holds: with `resume` they are watched as if submitted now; without, two
// sets of jobs would write the same folders, so vl-bench refuses to start.
// A job is found by the id submitted.json logs for it or, when vl-bench died
// between sbatch and logging the id, by its script in the queue.
void SlurmSweep::TakeOverEarlierJobs() {
  std::vector<std::size_t> earlier;
  for (std::size_t i = 0; i < jobs_.size(); ++i) {
    if (!outcomes_[i] && !jobs_[i].action &&
        (!log_.IdOf(jobs_[i].key).empty() || fs::exists(Script(i)))) {
      earlier.push_back(i);
    }
  }
  if (earlier.empty()) return;
  std::string error;
  const std::optional<QueueSnapshot> queue = ReadQueue(&error);
  if (!queue) throw ConfigError("--executor slurm: " + error);
  std::vector<std::string> live;
  for (std::size_t i : earlier) {
    const std::string id = LiveJobOf(i, *queue);
    if (id.empty()) {
      // It may have ended after Run looked for its record and before this
      // look at the queue; a job's record is written before it leaves it.
      outcomes_[i] = CachedOutcome(jobs_[i]);
      continue;
    }
    if (!options_.resume) {
      live.push_back(id);
      continue;
    }
    tracked_[i] = {id, 0, 0, {}};
    if (log_.IdOf(jobs_[i].key) != id) log_.Set(jobs_[i], id);
    spdlog::info("taking over slurm job {} ({})", id, jobs_[i].name);
  }
  if (!live.empty()) {
    std::string ids;
    for (const auto& id : live) ids += (ids.empty() ? "" : " ") + id;
    throw ConfigError(std::to_string(live.size()) +
                      " jobs an earlier vl-bench submitted on " +
                      bench_dir_.string() +
                      " are still queued or running (slurm " + ids +
                      "): rerun with --resume to wait for them, or scancel "
                      "them");
  }
}

// The id of job i's submission that is still queued or running, "" if none.
std::string SlurmSweep::LiveJobOf(std::size_t i,
                                  const QueueSnapshot& queue) const {
  const std::string logged = log_.IdOf(jobs_[i].key);
  const auto it = queue.find(logged);
  if (it != queue.end() && IsActive(it->second.state)) return logged;
  const std::string script = Script(i).string();
  std::string found;
  for (const auto& [id, entry] : queue) {
    if (entry.script == script && IsActive(entry.state)) found = id;
  }
  return found;
}

// One look at every job not yet resolved, in dependency order; true when a
// job was submitted or resolved.
bool SlurmSweep::Step(const QueueSnapshot& queue) {
  bool changed = false;
  for (std::size_t i = 0; i < jobs_.size(); ++i) {
    if (!outcomes_[i]) changed |= StepJob(i, queue);
  }
  return changed;
}

bool SlurmSweep::StepJob(std::size_t i, const QueueSnapshot& queue) {
  const Job& job = jobs_[i];
  bool waiting_here = false;      // On a dependency not yet in Slurm's hands.
  bool waiting_on_slurm = false;  // On a submitted dependency.
  for (int d : job.depends_on) {
    if (outcomes_[d] && !outcomes_[d]->ok()) {
      if (!tracked_[i].id.empty()) RunSlurmCommand({"scancel", tracked_[i].id});
      JobOutcome skipped;
      skipped.state = JobState::kSkipped;
      skipped.error = outcomes_[d]->error;
      Resolve(i, skipped);
      return true;
    }
    if (!outcomes_[d]) {
      (tracked_[d].id.empty() ? waiting_here : waiting_on_slurm) = true;
    }
  }
  if (job.action) {
    if (waiting_here) return false;
    spdlog::info("{} runs here, not in slurm", job.name);
    Resolve(i, RunJob(job, bench_dir_));
    return true;
  }
  if (tracked_[i].id.empty()) {
    if (waiting_here) return false;
    Submit(i);
    return true;
  }
  // Its record is the last thing a job writes, and the one it left before
  // was removed when it was submitted: a job with a record has ended,
  // whatever the queue says yet.
  if (auto recorded = RecordedOutcome(job)) {
    Resolve(i, std::move(*recorded));
    return true;
  }
  // Not in this snapshot yet; or a dependency's end is not known, which
  // decides whether this job failed or was skipped.
  if (tracked_[i].pass >= pass_ || waiting_on_slurm) return false;
  const auto it = queue.find(tracked_[i].id);
  const QueueEntry* entry = it == queue.end() ? nullptr : &it->second;
  if (entry && IsActive(entry->state)) return false;
  if (auto ended = Ended(i, entry)) {
    Resolve(i, std::move(*ended));
    return true;
  }
  return false;
}

// The outcome of a submitted job that left the queue (or is listed as
// ended): its record, or after a grace period a failure naming its log.
std::optional<JobOutcome> SlurmSweep::Ended(std::size_t i,
                                            const QueueEntry* entry) {
  if (auto recorded = RecordedOutcome(jobs_[i])) return recorded;
  const auto now = std::chrono::steady_clock::now();
  if (tracked_[i].unrecorded++ == 0) tracked_[i].ended = now;
  if (tracked_[i].unrecorded < kRecordGracePolls ||
      now - tracked_[i].ended <
          std::chrono::duration<double>(options_.poll_s)) {
    return std::nullopt;
  }
  std::string state = entry ? entry->state : AccountedState(tracked_[i].id);
  if (state.empty()) state = "(no longer known to squeue or sacct)";
  JobOutcome failed;
  failed.state = JobState::kFailed;
  failed.exit = "slurm " + state;
  failed.error = "slurm job " + tracked_[i].id + " ended " + state +
                 " without finishing " + jobs_[i].tool + ", see " +
                 SlurmLog(i).string();
  return failed;
}

void SlurmSweep::Submit(std::size_t i) {
  const Job& job = jobs_[i];
  std::vector<std::string> after;
  for (int d : job.depends_on) {
    if (!outcomes_[d]) after.push_back(tracked_[d].id);
  }
  // No shell runs the script, so no quoting of paths.
  const fs::path script = Script(i);
  WriteFileAtomic(script, "#!" + runner_.string() + "\n" +
                              JobSpec(job, bench_dir_).dump(2) + "\n");
  ForgetOutcome(job);  // Only the new run's record counts.
  const ProcessResult r = RunSlurmCommand(SbatchArgv(job, after, script));
  const std::string id =
      Trimmed(r.stdout_text.substr(0, r.stdout_text.find(';')));
  if (!r.ok() || id.empty() ||
      id.find_first_not_of("0123456789_") != std::string::npos) {
    JobOutcome failed;
    failed.state = JobState::kFailed;
    failed.exit = "not submitted";
    failed.error = Failure("sbatch", r) + " (" + job.name + ")";
    Resolve(i, failed);
    return;
  }
  tracked_[i] = {id, pass_, 0, {}};
  log_.Set(job, id);
  spdlog::info("submitted {} as slurm job {}", job.name, id);
}

std::vector<std::string> SlurmSweep::SbatchArgv(
    const Job& job, const std::vector<std::string>& after,
    const fs::path& script) const {
  const int cpus = job.cores > 0               ? job.cores
                   : options_.default_cpus > 0 ? options_.default_cpus
                                               : AllowedCpuCount();
  const fs::path log =
      bench_dir_ / "slurm" / "logs" / (SafeName(job.name) + "-%j.log");
  std::vector<std::string> argv = {"sbatch",
                                   "--parsable",
                                   "--job-name=" + SafeName("vl " + job.name),
                                   "--output=" + log.string(),
                                   "--cpus-per-task=" + std::to_string(cpus),
                                   "--kill-on-invalid-dep=yes"};
  const std::pair<const char*, const std::string*> settings[] = {
      {"--mem=", &options_.memory},
      {"--partition=", &options_.partition},
      {"--account=", &options_.account},
      {"--time=", &options_.time}};
  for (const auto& [flag, value] : settings) {
    if (!value->empty()) argv.push_back(flag + *value);
  }
  if (!after.empty()) {
    std::string dependency = "--dependency=afterok";
    for (const std::string& id : after) dependency += ":" + id;
    argv.push_back(dependency);
  }
  argv.insert(argv.end(), options_.sbatch_args.begin(),
              options_.sbatch_args.end());
  argv.push_back(script.string());
  return argv;
}

void SlurmSweep::Resolve(std::size_t i, JobOutcome outcome) {
  if (outcome.state == JobState::kFailed) {
    spdlog::warn("{} failed: {}", jobs_[i].name, outcome.error);
  }
  outcomes_[i] = std::move(outcome);
  ++ran_;
}

// The queue cannot be read any more: every job still out fails, so that
// vl-bench ends; a rerun with --resume finds what they did.
void SlurmSweep::GiveUp(const std::string& why) {
  for (std::size_t i = 0; i < jobs_.size(); ++i) {
    if (outcomes_[i]) continue;
    JobOutcome failed;
    failed.state = JobState::kFailed;
    failed.exit = "lost";
    failed.error = "lost track of " + jobs_[i].name + ": " + why;
    if (auto recorded = RecordedOutcome(jobs_[i])) failed = *recorded;
    Resolve(i, failed);
  }
}

void SlurmSweep::Report(const QueueSnapshot& queue) const {
  if (!progress_) return;
  long done = 0;
  int queued = 0, running = 0;
  for (std::size_t i = 0; i < jobs_.size(); ++i) {
    if (outcomes_[i]) {
      ++done;
    } else if (!tracked_[i].id.empty()) {
      const auto it = queue.find(tracked_[i].id);
      const bool runs = it != queue.end() && it->second.state != "PENDING";
      ++(runs ? running : queued);
    }
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  const int e = static_cast<int>(elapsed);
  char stage[160];
  std::snprintf(stage, sizeof(stage),
                "vl-bench [%d:%02d elapsed] slurm: %d queued, %d running",
                e / 60, e % 60, queued, running);
  Progress p;
  p.stage = stage;
  p.done = done;
  p.total = static_cast<long>(jobs_.size());
  p.rate = elapsed > 0 ? ran_ / elapsed : 0.0;
  p.eta_s = p.rate > 0 ? (p.total - done) / p.rate : 0.0;
  progress_(p);
}

}  // namespace

void SlurmOptions::Check() const {
  CheckOption(default_cpus >= 0, "--executor slurm: default cpus must be >= 0");
  CheckOption(poll_s > 0, "--executor slurm: poll interval must be > 0 s");
}

SlurmExecutor::SlurmExecutor(fs::path bench_dir, SlurmOptions options,
                             ProgressCallback progress)
    : bench_dir_(std::move(bench_dir)),
      options_(std::move(options)),
      progress_(std::move(progress)) {
  options_.Check();
  for (const char* tool : {"sbatch", "squeue", "scancel"}) {
    CheckOption(!FindOnPath(tool).empty(),
                std::string("--executor slurm: ") + tool +
                    " is not on PATH (Debian: apt-get install slurm-client)");
  }
  job_runner_ = options_.job_runner.empty() ? FindTool("vl-bench-job", {})
                                            : options_.job_runner;
  CheckOption(!job_runner_.empty() && fs::exists(job_runner_),
              "--executor slurm: the job runner vl-bench-job is not next to "
              "vl-bench or on PATH");
  job_runner_ = fs::absolute(job_runner_);
  CheckOption(job_runner_.string().size() < kMaxShebang,
              "--executor slurm: the path of vl-bench-job is longer than a "
              "script's #! line allows: " +
                  job_runner_.string());
  for (const char* sub : {"jobs", "logs"}) {
    EnsureWritableDirectory(bench_dir_ / "slurm" / sub);
  }
}

std::vector<JobOutcome> SlurmExecutor::Execute(const std::vector<Job>& jobs) {
  return SlurmSweep(bench_dir_, options_, job_runner_, progress_, jobs).Run();
}

}  // namespace vl
