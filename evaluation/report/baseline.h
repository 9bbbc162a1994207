#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "evaluation/results/run_result.h"

namespace vl {

// The runs of a baseline results.json that a report compares with, by id.
struct Baseline {
  std::filesystem::path file;  // The file compared with; empty = none.
  std::map<std::string, RunResult> runs;

  // The baseline run of the same id, or nullptr.
  const RunResult* Find(const std::string& id) const;
};

// The baseline of scenario `scenario`: `file` when it is of that scenario,
// else NAME/results.json beside it (reports/baseline/indoor/results.json),
// read in any form results.json has had. A baseline of another scenario or
// one that cannot be read has no runs, and a warning says why.
Baseline LoadBaseline(const std::filesystem::path& file,
                      const std::string& scenario,
                      std::vector<std::string>* warnings);

}  // namespace vl
