#include "localizer/dataset/manifest.h"

#include <fstream>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "tests/localizer/base/temp_dir.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

void Touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x\n";
}

// A dataset folder with every file a full manifest references.
fs::path MakeDatasetFolder() {
  const fs::path dir = testing_util::TempDir("vl_manifest");
  for (const char* f : {"camera.yaml", "survey.mp4", "survey_gt.txt",
                        "survey.gpx", "q1.mp4", "q1_gt.txt", "times.txt",
                        "control_points.csv", "landmarks.csv", "path.csv"}) {
    Touch(dir / f);
  }
  fs::create_directories(dir / "marks");
  fs::create_directories(dir / "q2");
  return dir;
}

std::string ErrorOf(const fs::path& manifest, const std::string& text) {
  std::ofstream(manifest) << text;
  try {
    ReadDatasetManifest(manifest);
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Manifest, ReadsSpecExample) {
  const fs::path dir = MakeDatasetFolder();
  std::ofstream(dir / "dataset.yaml") << R"(name: street-60m
camera: camera.yaml
geo_origin: {lat: 41.8708, lon: -87.6505, alt: 181.0}   # optional
survey:
  video: survey.mp4
  times: null
  fps: 30
  ground_truth: survey_gt.txt
  gps: survey.gpx
queries:
  - name: same-day
    video: q1.mp4
    ground_truth: q1_gt.txt
    kind: continuous
  - name: marks
    video: q2
    times: times.txt
    kind: intermittent
control_points: control_points.csv
landmarks: landmarks.csv
marks: {photos: marks/, spacing_m: 1.524, path: path.csv}
)";
  const DatasetManifest m = ReadDatasetManifest(dir / "dataset.yaml");
  EXPECT_EQ(m.name, "street-60m");
  EXPECT_EQ(m.camera, dir / "camera.yaml");
  ASSERT_TRUE(m.geo_origin.has_value());
  EXPECT_DOUBLE_EQ(m.geo_origin->lon, -87.6505);
  EXPECT_EQ(m.survey.name, "survey");
  EXPECT_EQ(m.survey.video, dir / "survey.mp4");
  EXPECT_TRUE(m.survey.times.empty());
  EXPECT_EQ(m.survey.fps, 30.0);
  EXPECT_EQ(m.survey.gps, dir / "survey.gpx");
  ASSERT_EQ(m.queries.size(), 2u);
  EXPECT_EQ(m.Query("marks").kind, "intermittent");
  EXPECT_EQ(m.Query("marks").times, dir / "times.txt");
  EXPECT_EQ(m.Query("same-day").ground_truth, dir / "q1_gt.txt");
  ASSERT_TRUE(m.marks.has_value());
  EXPECT_DOUBLE_EQ(m.marks->spacing_m, 1.524);
  EXPECT_EQ(m.landmarks, dir / "landmarks.csv");
  try {
    m.Query("night");
    ADD_FAILURE() << "unknown query accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("same-day, marks"), std::string::npos)
        << e.what();
  }
}

TEST(Manifest, RoundTripWritesRelativePaths) {
  const fs::path dir = MakeDatasetFolder();
  DatasetManifest m;
  m.name = "trip";
  m.camera = dir / "camera.yaml";
  m.geo_origin = GeoPoint{47.5, 8.25, 400.0};
  m.survey.name = "survey";
  m.survey.video = dir / "survey.mp4";
  m.survey.fps = 29.97;
  m.survey.ground_truth = dir / "survey_gt.txt";
  Sequence q;
  q.name = "q2";
  q.video = dir / "q2";
  q.times = dir / "times.txt";
  q.kind = "intermittent";
  m.queries.push_back(q);
  m.control_points = dir / "control_points.csv";
  m.marks = MarksSurvey{dir / "marks", 2.0, dir / "path.csv"};
  WriteDatasetManifest(dir / "dataset.yaml", m);

  const std::string text = ReadFile(dir / "dataset.yaml");
  EXPECT_EQ(text.find(dir.string()), std::string::npos)
      << text;  // Relative on disk.

  const DatasetManifest back = ReadDatasetManifest(dir / "dataset.yaml");
  EXPECT_EQ(back.file, dir / "dataset.yaml");
  EXPECT_EQ(back.name, m.name);
  EXPECT_EQ(back.camera, m.camera);
  ASSERT_TRUE(back.geo_origin.has_value());
  EXPECT_DOUBLE_EQ(back.geo_origin->lat, 47.5);
  EXPECT_DOUBLE_EQ(back.geo_origin->alt, 400.0);
  EXPECT_EQ(back.survey.video, m.survey.video);
  EXPECT_DOUBLE_EQ(back.survey.fps, 29.97);
  EXPECT_EQ(back.survey.ground_truth, m.survey.ground_truth);
  EXPECT_TRUE(back.survey.gps.empty());
  ASSERT_EQ(back.queries.size(), 1u);
  EXPECT_EQ(back.queries[0].video, q.video);
  EXPECT_EQ(back.queries[0].times, q.times);
  EXPECT_EQ(back.queries[0].kind, "intermittent");
  EXPECT_EQ(back.control_points, m.control_points);
  EXPECT_TRUE(back.landmarks.empty());
  ASSERT_TRUE(back.marks.has_value());
  EXPECT_EQ(back.marks->photos, m.marks->photos);
  EXPECT_DOUBLE_EQ(back.marks->spacing_m, 2.0);
}

TEST(Manifest, PathsRelativeToTheWorkingDirectory) {
  const fs::path dir = MakeDatasetFolder();
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.parent_path());
  // As a tool given `--out <name>` would fill it in.
  const fs::path out = dir.filename();
  DatasetManifest m;
  m.name = "relative";
  m.camera = out / "camera.yaml";
  m.survey.video = out / "survey.mp4";
  WriteDatasetManifest(out / "dataset.yaml", m);
  fs::current_path(cwd);
  const DatasetManifest back = ReadDatasetManifest(dir / "dataset.yaml");
  EXPECT_EQ(back.camera, dir / "camera.yaml");
  EXPECT_EQ(back.survey.video, dir / "survey.mp4");
}

TEST(Manifest, ErrorsNameFileKeyAndLine) {
  const fs::path dir = MakeDatasetFolder();
  const fs::path file = dir / "dataset.yaml";
  std::string e = ErrorOf(file, "name: x\nsurvey:\n  video: survey.mp4\n");
  EXPECT_NE(e.find(file.string()), std::string::npos) << e;
  EXPECT_NE(e.find("'camera'"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;

  e = ErrorOf(file, "name: x\ncamera: camera.yaml\nsurvey:\n  fps: 30\n");
  EXPECT_NE(e.find("'survey.video' (line 4)"), std::string::npos) << e;

  e = ErrorOf(file,
              "name: x\ncamera: camera.yaml\nsurvey:\n  video: survey.mp4\n  "
              "fps: fast\n");
  EXPECT_NE(e.find("'survey.fps' (line 5)"), std::string::npos) << e;
  EXPECT_NE(e.find("number"), std::string::npos) << e;

  e = ErrorOf(file,
              "name: x\ncamera: camera.yaml\nsurvey:\n  video: survey.mp4\n  "
              "vidoe: a\n");
  EXPECT_NE(e.find("'survey.vidoe' (line 5)"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  e = ErrorOf(file,
              "name: x\ncamera: camera.yaml\nsurvey:\n  video: nothere.mp4\n");
  EXPECT_NE(e.find("'survey.video' (line 4)"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;

  e = ErrorOf(
      file,
      "name: x\ncamera: camera.yaml\nsurvey: {video: survey.mp4}\n"
      "queries:\n  - name: a\n    video: q1.mp4\n    kind: sometimes\n");
  EXPECT_NE(e.find("'queries[0].kind' (line 7)"), std::string::npos) << e;

  e = ErrorOf(file,
              "name: x\ncamera: camera.yaml\nsurvey: {video: survey.mp4}\n"
              "queries: {name: a}\n");
  EXPECT_NE(e.find("'queries'"), std::string::npos) << e;
  EXPECT_NE(e.find("list"), std::string::npos) << e;

  e = ErrorOf(file,
              "name: x\ncamera: camera.yaml\nsurvey: {video: survey.mp4}\n"
              "geo_origin: {lat: 91, lon: 0}\n");
  EXPECT_NE(e.find("'geo_origin.lat'"), std::string::npos) << e;

  e = ErrorOf(file, "name: [x\n");
  EXPECT_NE(e.find("YAML"), std::string::npos) << e;

  e = ErrorOf(
      file, "name: {a: 1}\ncamera: camera.yaml\nsurvey: {video: survey.mp4}\n");
  EXPECT_NE(e.find("'name' (line 1)"), std::string::npos) << e;

  EXPECT_THROW(ReadDatasetManifest(dir / "none.yaml"), FileError);
}

}  // namespace
}  // namespace vl
