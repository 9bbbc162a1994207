#include "evaluation/report/baseline.h"

#include "evaluation/results/result_json.h"

namespace vl {
namespace fs = std::filesystem;

const RunResult* Baseline::Find(const std::string& id) const {
  const auto it = runs.find(id);
  return it == runs.end() ? nullptr : &it->second;
}

Baseline LoadBaseline(const fs::path& file, const std::string& scenario,
                      std::vector<std::string>* warnings) {
  Baseline baseline;
  if (file.empty()) return baseline;
  baseline.file = file;
  try {
    ScenarioResult base = ReadScenarioResult(file);
    // Run ids repeat across scenarios (a quick and a full street are both
    // "street"), so only a baseline of the same scenario is comparable.
    const fs::path sibling = file.parent_path() / scenario / "results.json";
    if (base.scenario != scenario && !scenario.empty() && fs::exists(sibling)) {
      base = ReadScenarioResult(sibling);
      baseline.file = sibling;
    }
    if (base.scenario != scenario) {
      warnings->push_back("baseline " + file.string() + " is of scenario '" +
                          base.scenario + "', not '" + scenario +
                          "' (and there is no " + sibling.string() +
                          "); no comparison");
      return baseline;
    }
    for (RunResult& run : base.runs) baseline.runs[run.id] = std::move(run);
  } catch (const std::exception& e) {
    warnings->push_back(std::string("baseline ignored: ") + e.what());
  }
  return baseline;
}

}  // namespace vl
