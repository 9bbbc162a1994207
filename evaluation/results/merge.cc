#include "evaluation/results/merge.h"

#include <set>
#include <string>

#include "evaluation/results/result_json.h"
#include "localizer/base/error.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

void MakeAbsolute(const fs::path& dir, fs::path* path) {
  if (!path->empty() && path->is_relative()) {
    *path = (dir / *path).lexically_normal();
  }
}

void MakeAbsolute(const fs::path& dir, RunFiles* f) {
  for (fs::path* p : {&f->manifest, &f->ground_truth, &f->trajectory,
                      &f->errors_csv, &f->raw_errors_csv, &f->diagnostics,
                      &f->timing_file, &f->log, &f->build_report}) {
    MakeAbsolute(dir, p);
  }
}

void MakeAbsolute(const fs::path& dir, RunResult* run) {
  MakeAbsolute(dir, &run->files);
  if (run->peer) MakeAbsolute(dir, &run->peer->files);
  for (MethodResult& m : run->methods) MakeAbsolute(dir, &m.files);
  for (FoldResult& f : run->folds) {
    MakeAbsolute(dir, &f.dir);
    MakeAbsolute(dir, &f.log);
  }
}

// `id`, or id~2, id~3, ... when taken.
std::string FreeId(const std::string& id, std::set<std::string>* taken) {
  std::string candidate = id;
  for (int n = 2; !taken->insert(candidate).second; ++n) {
    candidate = id + "~" + std::to_string(n);
  }
  return candidate;
}

}  // namespace

ScenarioResult MergeResults(const std::vector<fs::path>& results_files) {
  if (results_files.empty()) {
    throw ConfigError("merge needs at least one results.json");
  }
  ScenarioResult merged;
  std::set<std::string> scenarios, ids;
  for (const fs::path& file : results_files) {
    ScenarioResult part = ReadScenarioResult(file);
    const fs::path dir = fs::absolute(file).parent_path();
    scenarios.insert(part.scenario);
    if (merged.scenario_file.empty()) merged.scenario_file = part.scenario_file;
    if (!merged.provenance) merged.provenance = part.provenance;
    for (RunResult& run : part.runs) {
      MakeAbsolute(dir, &run);
      run.id = FreeId(run.id, &ids);
      merged.runs.push_back(std::move(run));
    }
  }
  merged.scenario = scenarios.size() == 1 ? *scenarios.begin() : "merged";
  return merged;
}

}  // namespace vl
