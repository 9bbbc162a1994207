#include "evaluation/metrics/diagnostics.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"

namespace vl {
namespace {

std::filesystem::path WriteTemp(const std::string& name,
                                const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("vl_diag_" + std::to_string(::getpid()) + name);
  std::ofstream(path) << text;
  return path;
}

TEST(DiagnosticsTest, ReadsColumnsByName) {
  const auto path = WriteTemp("a.csv",
                              "# comment\nt,tracked,inliers,status\n"
                              "0.0,100,50,ok\n0.1, 90 ,,lost\n0.2,80\n");
  const CsvTable t = ReadCsvTable(path);
  EXPECT_EQ(t.rows, 3);
  ASSERT_TRUE(t.Has("tracked"));
  EXPECT_FALSE(t.Has("raw_tx"));
  EXPECT_TRUE(t.Column("raw_tx").empty());
  EXPECT_DOUBLE_EQ(t.Column("tracked")[1], 90.0);
  EXPECT_TRUE(std::isnan(t.Column("inliers")[1]));
  EXPECT_TRUE(std::isnan(t.Column("status")[0]));
  EXPECT_TRUE(std::isnan(t.Column("inliers")[2]));
  std::filesystem::remove(path);
}

TEST(DiagnosticsTest, RejectsRowsWiderThanHeader) {
  const auto path = WriteTemp("b.csv", "t,x\n1,2,3\n");
  EXPECT_THROW(ReadCsvTable(path), FileError);
  std::filesystem::remove(path);
  EXPECT_THROW(ReadCsvTable(path), FileError);
}

}  // namespace
}  // namespace vl
