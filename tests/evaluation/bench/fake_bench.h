#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/localizer/base/build_paths.h"

// Helpers for tests that run vl-bench against the fake tools of fake_tools/.
namespace vl::testing {

inline std::filesystem::path FakeToolsDir() {
  return vl::testing_util::SourceDir() / "tests" / "evaluation" / "bench" /
         "fake_tools";
}

// A fresh, empty folder under the system temp folder.
inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vl_bench_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void WriteText(const std::filesystem::path& path,
                      const std::string& text) {
  std::ofstream(path) << text;
}

// A scenario over the fake street dataset: two compressions, two core
// budgets, offline only, with `expect` appended verbatim.
inline std::string FakeScenario(const std::string& expect = "") {
  return "name: fake\n"
         "datasets:\n"
         "  - name: street\n"
         "    synthetic: {world: street, seed: 3, quick: true}\n"
         "build: {frame_step: 5, window: 50}\n"
         "sweep:\n"
         "  compression:\n"
         "    - {min_frames: 0, descriptors: all}\n"
         "    - {min_frames: 10, descriptors: mean}\n"
         "  cores: [2, 1]\n"
         "  mode: [offline]\n" +
         expect;
}

}  // namespace vl::testing
