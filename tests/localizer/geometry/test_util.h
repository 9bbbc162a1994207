#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace vl::testing_util {

// A fresh, empty folder per test case.
inline std::filesystem::path TempDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vl::testing_util
