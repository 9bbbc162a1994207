#pragma once

#include <string>
#include <vector>

#include "localizer/base/process.h"
#include "tests/localizer/base/build_paths.h"

namespace vl::testing_util {

// Runs one of the build's tools (ToolPath(TOOL); a path as it is)
// with `args`, its output captured.
inline ProcessResult RunTool(const std::string& tool,
                             const std::vector<std::string>& args) {
  ProcessOptions po;
  po.argv = {tool.find('/') == std::string::npos ? ToolPath(tool).string()
                                                 : tool};
  po.argv.insert(po.argv.end(), args.begin(), args.end());
  po.capture_stdout = po.capture_stderr = true;
  return RunProcess(po);
}

}  // namespace vl::testing_util
