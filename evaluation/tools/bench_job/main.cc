// vl-bench-job JOB: runs one job of a vl-bench sweep from its spec (JobSpec
// in evaluation/bench/job.h, as `vl-bench --executor slurm` writes them,
// with or without a "#!" first line) and records its outcome, with the node
// and CPU model, in the job's output folder (job.json). Exits 0 when the job
// succeeded, 1 when not. The Slurm executor makes it the interpreter of each
// batch job's script.
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "evaluation/bench/job.h"
#include "localizer/base/command_line.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/base/tool_main.h"

namespace {

namespace fs = std::filesystem;

int Main(int argc, char** argv) {
  CLI::App app{
      "Runs one job of a vl-bench sweep from its spec file and records its "
      "outcome in the job's output folder (job.json)."};
  std::string spec_file;
  std::string log_level = "info";
  app.add_option("job", spec_file, "Job spec (JSON, as vl-bench writes it)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "warn, info or debug");
  if (const auto exit_code = vl::ParseCommandLine(app, argc, argv)) {
    return *exit_code;
  }
  vl::SetLogLevel(log_level);
  std::string text = vl::ReadFile(spec_file);
  if (text.rfind("#!", 0) == 0) text.erase(0, text.find('\n'));
  nlohmann::json spec;
  try {
    spec = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw vl::FileError(spec_file, std::string("not JSON: ") + e.what());
  }
  fs::path bench_dir;
  const vl::Job job = vl::JobFromSpec(spec, spec_file, &bench_dir);
  const vl::JobOutcome outcome = vl::RunJob(job, bench_dir);
  std::printf("%s: %s (%s) on %s, %s, %.1f s%s%s\n", job.name.c_str(),
              outcome.ok() ? "done" : "failed", outcome.exit.c_str(),
              outcome.node.c_str(), outcome.cpu_model.c_str(), outcome.wall_s,
              outcome.ok() ? "" : ": ", outcome.error.c_str());
  return outcome.ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return vl::RunTool("vl-bench-job", [&] { return Main(argc, argv); });
}
