#pragma once

#include <filesystem>
#include <vector>

#include "evaluation/results/run_result.h"

namespace vl {

// Results of separate vl-bench runs (other machines, other days) as one, for
// one report (vl-bench merge).
//
// Reads each results.json and returns their runs in the order given, each
// file path made absolute against the folder of the results.json holding it,
// so the merged results can be written anywhere. A run id already taken is
// suffixed "~2", "~3", .... The scenario is the common one, else
// "merged"; the provenance that of the first file that has one. Throws
// FileError for an unreadable file and ConfigError for an empty list.
ScenarioResult MergeResults(
    const std::vector<std::filesystem::path>& results_files);

}  // namespace vl
