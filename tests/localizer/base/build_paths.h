#pragma once

#include <filesystem>
#include <string>

// Where the checkout and the build are, for tests that read the repository's
// files or run the build's tools. Defined in a source that CMake writes into
// each build (build_paths.cc.in) rather than passed as macros, so that no test
// object holds an absolute path: a clone elsewhere hits the compiler cache.
namespace vl::testing_util {

// The repository's root (the folder of the top CMakeLists.txt).
const std::filesystem::path& SourceDir();

// The build folder; its bin/ holds the tools.
const std::filesystem::path& BinaryDir();

// BinaryDir()/bin/TOOL.
std::filesystem::path ToolPath(const std::string& tool);

}  // namespace vl::testing_util
