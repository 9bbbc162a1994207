#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace vl::testing_util {

// A fresh, empty folder per test case (and process: the same test run at once
// from two build trees does not share it); outside a test case (a suite's
// SetUpTestSuite), per prefix and process.
inline std::filesystem::path TempDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix + "_" + std::to_string(::getpid());
  if (info)
    name += std::string("_") + info->test_suite_name() + "_" + info->name();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vl::testing_util
