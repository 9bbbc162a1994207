#include "localizer/base/file_util.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

fs::path TempDir() {
  fs::path dir =
      fs::temp_directory_path() /
      ("vl_file_util_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(FileUtil, AtomicWriteRoundTrip) {
  const fs::path file = TempDir() / "a.txt";
  WriteFileAtomic(file, "hello\n");
  EXPECT_EQ(ReadFile(file), "hello\n");
  WriteFileAtomic(file, "again");
  EXPECT_EQ(ReadFile(file), "again");
}

TEST(FileUtil, UncommittedWriteLeavesOldFileAndNoTemp) {
  const fs::path dir = TempDir();
  const fs::path file = dir / "keep.txt";
  WriteFileAtomic(file, "old");
  {
    AtomicFile f(file);
    f.stream() << "new but abandoned";
  }
  EXPECT_EQ(ReadFile(file), "old");
  EXPECT_EQ(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(FileUtil, MissingFileErrorNamesFile) {
  try {
    ReadFile("/nonexistent/vl/x.yaml");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/vl/x.yaml"),
              std::string::npos);
  }
}

TEST(FileUtil, UnwritableDirectoryThrows) {
  EXPECT_THROW(AtomicFile("/proc/vl_cannot_write_here/x"), FileError);
}

}  // namespace
}  // namespace vl
