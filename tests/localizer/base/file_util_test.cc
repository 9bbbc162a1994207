#include "localizer/base/file_util.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

TEST(FileUtil, AtomicWriteRoundTrip) {
  const fs::path file = testing_util::TempDir("vl_file_util") / "a.txt";
  WriteFileAtomic(file, "hello\n");
  EXPECT_EQ(ReadFile(file), "hello\n");
  WriteFileAtomic(file, "again");
  EXPECT_EQ(ReadFile(file), "again");
}

TEST(FileUtil, UncommittedWriteLeavesOldFileAndNoTemp) {
  const fs::path dir = testing_util::TempDir("vl_file_util");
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

TEST(FileUtil, DataLinesSkipBlankAndCommentLinesAndKeepLineNumbers) {
  const auto lines =
      DataLines("# header\n1.0\n\n  \t\r\n  # indented\n2 x\r\n3");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], std::make_pair(2, std::string("1.0")));
  EXPECT_EQ(lines[1], std::make_pair(6, std::string("2 x\r")));
  EXPECT_EQ(lines[2], std::make_pair(7, std::string("3")));
  EXPECT_TRUE(DataLines("").empty());
}

TEST(FileUtil, ParseSingleNumberAcceptsOneFiniteNumberOnly) {
  EXPECT_EQ(ParseSingleNumber("1.5"), 1.5);
  EXPECT_EQ(ParseSingleNumber("  -2e3 \t\r"), -2000.0);
  EXPECT_EQ(ParseSingleNumber("+0.25"), 0.25);
  EXPECT_EQ(ParseSingleNumber(".5"), 0.5);
  for (const char* bad : {"", "  ", "1.5 2", "1.5x", "x", "nan", "inf", "-inf",
                          "1e999", "+", "+-1", "0x10", "1,5"}) {
    EXPECT_FALSE(ParseSingleNumber(bad).has_value()) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace vl
