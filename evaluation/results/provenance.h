#pragma once

#include <filesystem>

#include "evaluation/results/run_result.h"

namespace vl {

// This machine, now, and the git commit checked out at `source_dir` (empty
// when it is not in a git work tree or git is missing): what results.json
// records, so that reports of several commits show their trend.
Provenance CurrentProvenance(const std::filesystem::path& source_dir);

}  // namespace vl
