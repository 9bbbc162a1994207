#include "localizer/dataset/landmark_passes.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

// A dataset with a survey, landmarks A, B, C and the given survey clicks.
DatasetManifest WriteDataset(const fs::path& dir, const std::string& clicks) {
  std::ofstream(dir / "camera.yaml") << "x\n";
  std::ofstream(dir / "survey.mp4") << "x\n";
  std::ofstream(dir / "landmarks.csv") << "id,distance_m\nA,0\nB,5\nC,12\n";
  std::ofstream(dir / "clicks.csv") << clicks;
  std::ofstream(dir / "dataset.yaml")
      << "name: d\ncamera: camera.yaml\nsurvey:\n  video: survey.mp4\n"
         "  clicks: clicks.csv\nlandmarks: landmarks.csv\n";
  return ReadDatasetManifest(dir / "dataset.yaml");
}

TEST(LandmarkPasses, KthClickIsKthLandmark) {
  const fs::path dir = testing_util::TempDir("vl_landmark_passes");
  const DatasetManifest m =
      WriteDataset(dir, "index,t,confidence\n0,1.5,0.9\n1,4.25,1\n2,9.0,0.5\n");
  EXPECT_EQ(m.survey.clicks, dir / "clicks.csv");
  const std::vector<LandmarkPass> passes = ReadLandmarkPasses(m);
  ASSERT_EQ(passes.size(), 3u);
  EXPECT_EQ(passes[1].id, "B");
  EXPECT_DOUBLE_EQ(passes[1].t, 4.25);
  EXPECT_EQ(passes[2].id, "C");
  const std::vector<ClickRow> rows = ReadClickRows(dir / "clicks.csv");
  EXPECT_DOUBLE_EQ(rows[2].confidence, 0.5);
  // The manifest writes the key back.
  WriteDatasetManifest(dir / "again.yaml", m);
  EXPECT_EQ(ReadDatasetManifest(dir / "again.yaml").survey.clicks,
            dir / "clicks.csv");
}

TEST(LandmarkPasses, MismatchesAreErrorsNamingTheFile) {
  const fs::path dir = testing_util::TempDir("vl_landmark_passes_bad");
  try {
    ReadLandmarkPasses(WriteDataset(dir, "index,t\n0,1.5\n1,4.25\n"));
    FAIL() << "two clicks for three landmarks";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("clicks.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("2 clicks"), std::string::npos);
  }
  EXPECT_THROW(
      ReadLandmarkPasses(WriteDataset(dir, "index,t\n0,2\n1,1\n2,3\n")),
      FileError);
  DatasetManifest m = WriteDataset(dir, "index,t\n0,1\n1,2\n2,3\n");
  m.survey.clicks.clear();
  EXPECT_THROW(ReadLandmarkPasses(m), ConfigError);
  m = WriteDataset(dir, "index,t\n0,1\n1,2\n2,3\n");
  std::ofstream(dir / "landmarks.csv") << "id,distance_m\nA,0\nB,5\nA,12\n";
  EXPECT_THROW(ReadLandmarkPasses(m), FileError);
}

}  // namespace
}  // namespace vl
