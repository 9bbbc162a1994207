#include "localizer/geo/control_points.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

// The FileError ReadControlPoints throws for `text`, or "" if it reads it.
std::string Error(const fs::path& dir, const std::string& text) {
  const fs::path file = dir / "cp.csv";
  std::ofstream(file) << text;
  try {
    ReadControlPoints(file);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

TEST(ControlPoints, ReadsColumnsByNameWithCommentsAndQuotes) {
  const fs::path dir = testing_util::TempDir("vl_control_points");
  std::ofstream(dir / "cp.csv")
      << "# surveyed 2 points\r\n"
         "lat, lon ,alt,id,x,y,z,note\r\n"
         "41.5,-87.25,180,a,1,2,3,\"door, left\"\r\n"
         "\n"
         "-33.9,151.2,0.5,\"b \"\"2\"\"\",-4,5.5,6,\r\n";
  const std::vector<ControlPoint> p = ReadControlPoints(dir / "cp.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].id, "a");
  EXPECT_EQ(p[0].xyz, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(p[0].geo.lat, 41.5);
  EXPECT_DOUBLE_EQ(p[0].geo.lon, -87.25);
  EXPECT_DOUBLE_EQ(p[0].geo.alt, 180);
  EXPECT_EQ(p[0].line, 3);
  EXPECT_EQ(p[1].id, "b \"2\"");
  EXPECT_EQ(p[1].xyz, Eigen::Vector3d(-4, 5.5, 6));
  EXPECT_EQ(p[1].line, 5);
  fs::remove_all(dir);
}

TEST(ControlPoints, RejectsBadFilesNamingTheLine) {
  const fs::path dir = testing_util::TempDir("vl_control_points");
  const std::string header = "id,x,y,z,lat,lon,alt\n";
  EXPECT_NE(Error(dir, "").find("cp.csv"), std::string::npos);
  EXPECT_NE(Error(dir, header).find("no control points"), std::string::npos);
  EXPECT_NE(Error(dir, "id,x,y\na,1,2\n").find("missing column 'z'"),
            std::string::npos);
  EXPECT_NE(Error(dir, header + "a,1,2,3,41,-87,180\nb,1,zz,3,41,-87,180\n")
                .find("line 3: column 'y' is not a number"),
            std::string::npos);
  EXPECT_NE(Error(dir, header + "a,1,2,3,95,-87,180\n").find("line 2"),
            std::string::npos);
  EXPECT_NE(Error(dir, header + "a,1,2,3,41,-187,180\n").find("longitude"),
            std::string::npos);
  EXPECT_NE(Error(dir, header + "a,1,2,3,41,-87\n").find("line 2: 6 fields"),
            std::string::npos);
  EXPECT_NE(Error(dir, header + "a,1,2,3,nan,-87,180\n").find("line 2"),
            std::string::npos);
  EXPECT_NE(Error(dir, header + "\"a,1,2,3,41,-87,180\n").find("unterminated"),
            std::string::npos);
  EXPECT_EQ(Error(dir, header + "a,1,2,3,41,-87,180\n"), "");
  EXPECT_THROW(ReadControlPoints(dir / "missing.csv"), FileError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
