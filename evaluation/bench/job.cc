#include "evaluation/bench/job.h"

#include <cctype>
#include <chrono>
#include <cstdio>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/host_info.h"
#include "localizer/base/process.h"

namespace vl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr char kRecordFile[] = "job.json";

constexpr std::pair<JobKind, const char*> kKindNames[] = {
    {JobKind::kDataset, "dataset"},
    {JobKind::kModel, "model"},
    {JobKind::kLocalize, "localize"},
    {JobKind::kPeerMap, "peer-map"},
    {JobKind::kPeerQuery, "peer-query"}};

std::string ReplaceAll(std::string text, const std::string& from,
                       const std::string& to) {
  for (auto p = text.find(from); p != std::string::npos;
       p = text.find(from, p + to.size())) {
    text.replace(p, from.size(), to);
  }
  return text;
}

std::vector<std::string> ExpandedArgv(const Job& job, const fs::path& bench) {
  std::vector<std::string> argv;
  for (const std::string& a : job.argv) {
    argv.push_back(ExpandJobText(a, job.output, bench));
  }
  return argv;
}

// A command's outcome: it must exit 0 and leave its product.
JobOutcome CommandOutcome(const Job& job, const fs::path& bench) {
  ProcessOptions po;
  po.argv = ExpandedArgv(job, bench);
  po.log_file = ExpandJobText(job.log, job.output, bench);
  po.cpus = job.cores;
  const ProcessResult r = RunProcess(po);
  JobOutcome outcome;
  outcome.wall_s = r.wall_s;
  outcome.exit = r.Describe();
  const bool made = job.product.empty() || fs::exists(job.output / job.product);
  outcome.state = r.ok() && made ? JobState::kDone : JobState::kFailed;
  if (outcome.state == JobState::kFailed) {
    outcome.error = job.tool + " failed (" + r.Describe() + "), see " +
                    po.log_file.string();
  }
  return outcome;
}

JobOutcome ActionOutcome(const Job& job) {
  const auto start = std::chrono::steady_clock::now();
  JobOutcome outcome;
  try {
    outcome.error = job.action(job.output);
  } catch (const Error& e) {
    outcome.error = e.what();
  }
  outcome.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  outcome.state = outcome.error.empty() ? JobState::kDone : JobState::kFailed;
  return outcome;
}

}  // namespace

std::string ContentHash(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx",
                static_cast<unsigned long long>(h));
  return hex;
}

std::string SafeName(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.')
               ? c
               : '_';
  }
  return out;
}

std::string JobKey(const ToolRef& tool, const std::vector<std::string>& args,
                   int cores, const std::vector<std::string>& input_hashes) {
  std::string text = "tool " + tool.name + " " + tool.hash + "\n";
  for (const std::string& a : args) text += "arg " + a + "\n";
  text += "cores " + std::to_string(cores) + "\n";
  for (const std::string& h : input_hashes) text += "input " + h + "\n";
  return ContentHash(text);
}

Job CommandJob(std::string name, JobKind kind, const ToolRef& tool,
               std::vector<std::string> args, int cores,
               const std::vector<std::string>& input_hashes) {
  Job job;
  job.name = std::move(name);
  job.kind = kind;
  job.tool = tool.name;
  job.cores = cores;
  job.key = JobKey(tool, args, cores, input_hashes);
  job.argv = {tool.path.string()};
  job.argv.insert(job.argv.end(), args.begin(), args.end());
  return job;
}

std::string BenchPath(const fs::path& path, const fs::path& bench_dir) {
  const fs::path relative =
      path.lexically_normal().lexically_relative(bench_dir.lexically_normal());
  if (relative.empty() || *relative.begin() == "..") return path.string();
  return (fs::path(kBenchDirToken) / relative).string();
}

std::string ExpandJobText(const std::string& text, const fs::path& out,
                          const fs::path& bench_dir) {
  return ReplaceAll(ReplaceAll(text, kJobOutToken, out.string()),
                    kBenchDirToken, bench_dir.string());
}

std::optional<JobOutcome> RecordedOutcome(const Job& job) {
  const fs::path file = job.output / kRecordFile;
  if (!fs::exists(file)) return std::nullopt;
  try {
    const json record = json::parse(ReadFile(file));
    if (record.value("key", "") != job.key) return std::nullopt;
    JobOutcome outcome;
    outcome.state =
        record.value("state", "") == "ok" ? JobState::kDone : JobState::kFailed;
    outcome.error = record.value("error", "");
    outcome.wall_s = record.value("wall_s", 0.0);
    outcome.exit = record.value("exit", "");
    outcome.node = record.value("node", "");
    outcome.cpu_model = record.value("cpu_model", "");
    return outcome;
  } catch (const std::exception& e) {
    spdlog::warn("redoing {}: {}", job.name, e.what());
    return std::nullopt;
  }
}

std::optional<JobOutcome> CachedOutcome(const Job& job) {
  if (job.rerun) return std::nullopt;
  std::optional<JobOutcome> outcome = RecordedOutcome(job);
  if (!outcome || !outcome->ok()) return std::nullopt;
  outcome->state = JobState::kCached;
  return outcome;
}

void RecordOutcome(const Job& job, const std::vector<std::string>& argv,
                   const JobOutcome& outcome) {
  const json record = {{"name", job.name},
                       {"key", job.key},
                       {"tool", job.tool},
                       {"command", argv},
                       {"state", outcome.ok() ? "ok" : "failed"},
                       {"error", outcome.error},
                       {"exit", outcome.exit},
                       {"wall_s", outcome.wall_s},
                       {"node", outcome.node},
                       {"cpu_model", outcome.cpu_model}};
  WriteFileAtomic(job.output / kRecordFile, record.dump(2) + "\n");
}

void ForgetOutcome(const Job& job) { fs::remove(job.output / kRecordFile); }

JobOutcome RunJob(const Job& job, const fs::path& bench_dir) {
  fs::remove_all(job.output);
  EnsureWritableDirectory(job.output);
  spdlog::info("running {}", job.name);
  JobOutcome outcome =
      job.action ? ActionOutcome(job) : CommandOutcome(job, bench_dir);
  outcome.node = HostName();
  outcome.cpu_model = CpuModel();
  RecordOutcome(job, ExpandedArgv(job, bench_dir), outcome);
  if (!outcome.ok()) spdlog::warn("{} failed: {}", job.name, outcome.error);
  return outcome;
}

json JobSpec(const Job& job, const fs::path& bench_dir) {
  if (job.action) {
    throw ConfigError(job.name + " runs inside vl-bench and cannot be sent " +
                      "to another process");
  }
  std::string kind;
  for (const auto& [k, name] : kKindNames) {
    if (k == job.kind) kind = name;
  }
  return {{"name", job.name},
          {"kind", kind},
          {"tool", job.tool},
          {"argv", job.argv},
          {"key", job.key},
          {"output", job.output.string()},
          {"log", job.log},
          {"product", job.product},
          {"cores", job.cores},
          {"rerun", job.rerun},
          {"bench", bench_dir.string()}};
}

Job JobFromSpec(const json& spec, const std::string& source,
                fs::path* bench_dir) {
  Job job;
  try {
    job.name = spec.at("name").get<std::string>();
    const std::string kind = spec.at("kind").get<std::string>();
    bool known = false;
    for (const auto& [k, name] : kKindNames) {
      if (kind != name) continue;
      job.kind = k;
      known = true;
    }
    if (!known) throw FileError(source, "unknown job kind '" + kind + "'");
    job.tool = spec.at("tool").get<std::string>();
    job.argv = spec.at("argv").get<std::vector<std::string>>();
    job.key = spec.at("key").get<std::string>();
    job.output = spec.at("output").get<std::string>();
    job.log = spec.at("log").get<std::string>();
    job.product = spec.at("product").get<std::string>();
    job.cores = spec.at("cores").get<int>();
    job.rerun = spec.at("rerun").get<bool>();
    *bench_dir = spec.at("bench").get<std::string>();
  } catch (const json::exception& e) {
    throw FileError(source, std::string("not a job: ") + e.what());
  }
  if (job.argv.empty() || job.output.empty()) {
    throw FileError(source, "not a job: no command or output folder");
  }
  return job;
}

}  // namespace vl
