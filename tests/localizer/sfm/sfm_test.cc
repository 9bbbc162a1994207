#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "localizer/base/error.h"
#include "localizer/base/process.h"
#include "localizer/sfm/colmap_commands.h"
#include "localizer/sfm/colmap_database.h"
#include "localizer/sfm/colmap_model.h"
#include "localizer/sfm/prior_bundle_adjustment.h"
#include "localizer/sfm/reconstruction.h"
#include "tests/localizer/base/temp_dir.h"
#include "tests/localizer/sfm/synthetic_scene.h"

namespace vl {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  return testing_util::TempDir("vl_sfm_test_" + name);
}

bool ColmapAvailable() {
  ProcessOptions po;
  po.argv = {"colmap", "-h"};
  po.capture_stdout = po.capture_stderr = true;
  return RunProcess(po).ok();
}

TEST(ImageNames, RoundTrip) {
  EXPECT_EQ(ImageNameForFrame(123), "frame_000123.png");
  EXPECT_EQ(FrameIndexFromImageName(ImageNameForFrame(0)), 0);
  EXPECT_EQ(FrameIndexFromImageName(ImageNameForFrame(1234567)), 1234567);
  EXPECT_EQ(FrameIndexFromImageName("frame_12.jpg"), -1);
  EXPECT_EQ(FrameIndexFromImageName("image_000012.png"), -1);
}

TEST(Options, DefaultsAreValid) {
  EXPECT_NO_THROW(MapperOptions().Check());
  EXPECT_NO_THROW(PriorBundleOptions().Check());
  MapperOptions m;
  m.min_model_size = 1;
  EXPECT_THROW(m.Check(), ConfigError);
  PriorBundleOptions p;
  p.prior_sigma_m = 0;
  EXPECT_THROW(p.Check(), ConfigError);
}

TEST(ColmapDatabase, PairId) {
  EXPECT_EQ(ColmapPairId(1, 2), 2147483647LL + 2);
  EXPECT_EQ(ColmapPairId(5, 3), 3 * 2147483647LL + 5);
}

TEST(ColmapCamera, ModelsParamsAndPixelCentres) {
  const Camera pinhole = Camera::Pinhole(640, 480, 500.0, 501.0, 319.5, 239.5);
  const ColmapCamera p = ToColmapCamera(pinhole);
  EXPECT_EQ(p.model_id, 1);
  EXPECT_EQ(p.model_name, "PINHOLE");
  EXPECT_EQ(p.params, (std::vector<double>{500.0, 501.0, 320.0, 240.0}));
  EXPECT_EQ(p.ParamsString(), "500,501,320,240");

  // One focal length and radial terms only: RADIAL (f cx cy k1 k2), so that
  // self-calibration refines one focal length.
  Camera radial = Camera::Pinhole(640, 480, 500.0, 500.0, 319.5, 239.5);
  radial.model = Camera::Model::kOpenCV;
  radial.k1 = -0.1;
  radial.k2 = 0.01;
  const ColmapCamera r = ToColmapCamera(radial);
  EXPECT_EQ(r.model_id, 3);
  EXPECT_EQ(r.model_name, "RADIAL");
  EXPECT_EQ(r.params, (std::vector<double>{500.0, 320.0, 240.0, -0.1, 0.01}));

  Camera opencv = pinhole;
  opencv.model = Camera::Model::kOpenCV;
  opencv.k1 = -0.1;
  opencv.k2 = 0.01;
  opencv.p1 = 1e-4;
  opencv.p2 = -2e-4;
  const ColmapCamera o = ToColmapCamera(opencv);
  EXPECT_EQ(o.model_id, 4);
  EXPECT_EQ(o.model_name, "OPENCV");
  ASSERT_EQ(o.params.size(), 8u);
  EXPECT_EQ(o.params[4], -0.1);
  EXPECT_EQ(o.params[7], -2e-4);

  // COLMAP's OPENCV has no k3: a camera with one needs FULL_OPENCV, or the
  // command line would silently drop it.
  opencv.k3 = 0.002;
  const ColmapCamera full = ToColmapCamera(opencv);
  EXPECT_EQ(full.model_id, 6);
  EXPECT_EQ(full.model_name, "FULL_OPENCV");
  ASSERT_EQ(full.params.size(), 12u);
  EXPECT_EQ(full.params[8], 0.002);
  // The rational terms go to FULL_OPENCV's k4 k5 k6, with or without k3.
  opencv.k3 = 0.0;
  opencv.k4 = 0.01;
  opencv.k5 = -0.002;
  opencv.k6 = 0.0003;
  const ColmapCamera rational = ToColmapCamera(opencv);
  EXPECT_EQ(rational.model_name, "FULL_OPENCV");
  ASSERT_EQ(rational.params.size(), 12u);
  EXPECT_EQ(rational.params[8], 0.0);
  EXPECT_EQ(rational.params[9], 0.01);
  EXPECT_EQ(rational.params[10], -0.002);
  EXPECT_EQ(rational.params[11], 0.0003);
  Camera fisheye = pinhole;
  fisheye.model = Camera::Model::kFisheye;
  fisheye.k1 = 0.05;
  fisheye.k4 = -0.001;
  const ColmapCamera f = ToColmapCamera(fisheye);
  EXPECT_EQ(f.model_id, 5);
  EXPECT_EQ(f.model_name, "OPENCV_FISHEYE");
  EXPECT_EQ(f.params, (std::vector<double>{500.0, 501.0, 320.0, 240.0, 0.05, 0,
                                           0, -0.001}));
  opencv.k3 = 0.002;
  opencv.k4 = opencv.k5 = opencv.k6 = 0.0;
  // Round-trip precision: parsing the string gives the same doubles.
  std::vector<double> parsed;
  std::stringstream in(full.ParamsString());
  for (std::string field; std::getline(in, field, ',');) {
    parsed.push_back(std::stod(field));
  }
  EXPECT_EQ(parsed, full.params);
}

// Reads one blob column of the row with key `id`.
std::vector<char> ReadBlob(sqlite3* db, const std::string& sql, long long id,
                           int* rows, int* cols) {
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK)
      << sql;
  sqlite3_bind_int64(stmt, 1, id);
  std::vector<char> blob;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    *rows = sqlite3_column_int(stmt, 0);
    *cols = sqlite3_column_int(stmt, 1);
    const char* data = static_cast<const char*>(sqlite3_column_blob(stmt, 2));
    blob.assign(data, data + sqlite3_column_bytes(stmt, 2));
  } else {
    ADD_FAILURE() << "no row " << id << " for " << sql;
  }
  sqlite3_finalize(stmt);
  return blob;
}

TEST(ColmapDatabase, RoundTrip) {
  const fs::path dir = TempDir("db");
  Camera camera = Camera::Pinhole(640, 480, 500, 510, 319.5, 239.5);
  std::vector<FrameFeatures> features(3);
  std::mt19937 rng(1);
  for (int i = 0; i < 3; ++i) {
    const int n = 10 + i;
    features[i].descriptors.resize(n, kDescriptorDim);
    for (int k = 0; k < n; ++k) {
      Keypoint kp;
      kp.xy = Eigen::Vector2f(10.0f * k, 5.0f * i);
      kp.scale = 4.0f;
      kp.angle = 90.0f;
      features[i].keypoints.push_back(kp);
      for (int d = 0; d < kDescriptorDim; ++d)
        features[i].descriptors(k, d) = uint8_t(rng());
    }
  }
  PairResult verified{0, 2, {{1, 2, 10.0f}, {3, 4, 20.0f}, {5, 6, 30.0f}}, {}};
  verified.geometry.verified = true;
  verified.geometry.inliers = {{1, 2, 10.0f}, {5, 6, 30.0f}};
  verified.geometry.E << 0, -1, 0, 1, 0, 0, 0, 0, 0;
  PairResult unverified{1, 2, {{7, 8, 1.0f}}, {}};
  const fs::path path = dir / "database.db";
  WriteColmapDatabase(path, camera, {4, 6, 10}, features,
                      {verified, unverified});
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir / "database.db.tmp"));

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  int rows = 0, cols = 0;
  {
    sqlite3_stmt* stmt = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(
                  db, "SELECT model, width, height, params FROM cameras", -1,
                  &stmt, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int(stmt, 0), 1);  // PINHOLE
    EXPECT_EQ(sqlite3_column_int(stmt, 1), 640);
    EXPECT_EQ(sqlite3_column_int(stmt, 2), 480);
    ASSERT_EQ(sqlite3_column_bytes(stmt, 3), 4 * 8);
    const double* p = static_cast<const double*>(sqlite3_column_blob(stmt, 3));
    EXPECT_EQ(p[0], 500);
    EXPECT_EQ(p[1], 510);
    EXPECT_EQ(p[2], 320);  // +0.5: COLMAP's pixel centres.
    EXPECT_EQ(p[3], 240);
    sqlite3_finalize(stmt);
  }
  {
    sqlite3_stmt* stmt = nullptr;
    ASSERT_EQ(
        sqlite3_prepare_v2(
            db,
            "SELECT image_id, name, camera_id FROM images ORDER BY image_id",
            -1, &stmt, nullptr),
        SQLITE_OK);
    const char* names[] = {"frame_000004.png", "frame_000006.png",
                           "frame_000010.png"};
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
      EXPECT_EQ(sqlite3_column_int(stmt, 0), i + 1);
      EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1)),
                   names[i]);
      EXPECT_EQ(sqlite3_column_int(stmt, 2), 1);
    }
    EXPECT_EQ(sqlite3_step(stmt), SQLITE_DONE);
    sqlite3_finalize(stmt);
  }
  for (int i = 0; i < 3; ++i) {
    std::vector<char> kp = ReadBlob(
        db, "SELECT rows, cols, data FROM keypoints WHERE image_id = ?", i + 1,
        &rows, &cols);
    ASSERT_EQ(rows, 10 + i);
    ASSERT_EQ(cols, 6);
    ASSERT_EQ(kp.size(), rows * cols * sizeof(float));
    const float* k = reinterpret_cast<const float*>(kp.data());
    EXPECT_FLOAT_EQ(k[6 * 3 + 0], 30.5f);
    EXPECT_FLOAT_EQ(k[6 * 3 + 1], 5.0f * i + 0.5f);
    // Affine shape of scale 2 rotated 90 degrees: [0 -2; 2 0].
    EXPECT_NEAR(k[2], 0.0f, 1e-5);
    EXPECT_NEAR(k[3], -2.0f, 1e-5);
    EXPECT_NEAR(k[4], 2.0f, 1e-5);
    std::vector<char> desc = ReadBlob(
        db, "SELECT rows, cols, data FROM descriptors WHERE image_id = ?",
        i + 1, &rows, &cols);
    ASSERT_EQ(rows, 10 + i);
    ASSERT_EQ(cols, 128);
    ASSERT_EQ(desc.size(), size_t(rows) * 128);
    EXPECT_EQ(
        std::memcmp(desc.data(), features[i].descriptors.data(), desc.size()),
        0);
  }
  {
    std::vector<char> m =
        ReadBlob(db, "SELECT rows, cols, data FROM matches WHERE pair_id = ?",
                 1 * 2147483647LL + 3, &rows, &cols);
    ASSERT_EQ(rows, 3);
    ASSERT_EQ(cols, 2);
    const uint32_t* ids = reinterpret_cast<const uint32_t*>(m.data());
    EXPECT_EQ(ids[0], 1u);
    EXPECT_EQ(ids[1], 2u);
    EXPECT_EQ(ids[4], 5u);
    EXPECT_EQ(ids[5], 6u);
    ReadBlob(db, "SELECT rows, cols, data FROM matches WHERE pair_id = ?",
             2 * 2147483647LL + 3, &rows, &cols);
    EXPECT_EQ(rows, 1);
  }
  {
    std::vector<char> g = ReadBlob(
        db,
        "SELECT rows, cols, data FROM two_view_geometries WHERE pair_id = ?",
        1 * 2147483647LL + 3, &rows, &cols);
    ASSERT_EQ(rows, 2);
    const uint32_t* ids = reinterpret_cast<const uint32_t*>(g.data());
    EXPECT_EQ(ids[2], 5u);
    EXPECT_EQ(ids[3], 6u);
    sqlite3_stmt* stmt = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db,
                                 "SELECT COUNT(*), MIN(config), MAX(config) "
                                 "FROM two_view_geometries",
                                 -1, &stmt, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int(stmt, 0), 1);  // The unverified pair has none.
    EXPECT_EQ(sqlite3_column_int(stmt, 1), 2);  // CALIBRATED.
    sqlite3_finalize(stmt);
  }
  sqlite3_close(db);
  EXPECT_THROW(WriteColmapDatabase(dir / "missing_dir" / "x.db", camera,
                                   {4, 6, 10}, features, {}),
               FileError);
  fs::remove_all(dir);
}

// A minimal writer of COLMAP's binary model, for the reader test.
template <typename T>
void Put(std::ofstream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

TEST(ColmapModel, ReadsBinaryModel) {
  const fs::path dir = TempDir("model");
  {
    std::ofstream out(dir / "cameras.bin", std::ios::binary);
    Put<uint64_t>(out, 1);
    Put<uint32_t>(out, 1);
    Put<int32_t>(out, 4);  // OPENCV
    Put<uint64_t>(out, 1226);
    Put<uint64_t>(out, 370);
    for (double v : {707.0, 708.0, 601.5, 183.5, 0.1, -0.01, 0.001, 0.002})
      Put(out, v);
  }
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3).normalized();
  {
    std::ofstream out(dir / "images.bin", std::ios::binary);
    Put<uint64_t>(out, 2);
    for (uint32_t id : {7u, 9u}) {
      Put<uint32_t>(out, id);
      for (double v : {q.w(), q.x(), q.y(), q.z()}) Put(out, v);
      for (double v : {1.0 * id, 2.0, 3.0}) Put(out, v);
      Put<uint32_t>(out, 1);
      const std::string name = ImageNameForFrame(id * 10);
      out.write(name.c_str(), name.size() + 1);
      Put<uint64_t>(out, 3);
      for (int k = 0; k < 3; ++k) {
        Put<double>(out, 10.5 + k + id);
        Put<double>(out, 20.5);
        Put<uint64_t>(out, k == 1 ? 0 : std::numeric_limits<uint64_t>::max());
      }
    }
  }
  {
    std::ofstream out(dir / "points3D.bin", std::ios::binary);
    Put<uint64_t>(out, 1);
    Put<uint64_t>(out, 0);
    for (double v : {1.0, -2.0, 30.0}) Put(out, v);
    for (int c = 0; c < 3; ++c) Put<uint8_t>(out, 100);
    Put<double>(out, 0.7);
    Put<uint64_t>(out, 2);
    Put<uint32_t>(out, 7);
    Put<uint32_t>(out, 1);
    Put<uint32_t>(out, 9);
    Put<uint32_t>(out, 1);
  }
  const Reconstruction rec = ReadColmapBinaryModel(dir);
  EXPECT_EQ(rec.camera.model, Camera::Model::kOpenCV);
  EXPECT_EQ(rec.camera.width, 1226);
  EXPECT_DOUBLE_EQ(rec.camera.fy, 708.0);
  EXPECT_DOUBLE_EQ(rec.camera.cx, 601.0);
  EXPECT_DOUBLE_EQ(rec.camera.cy, 183.0);
  EXPECT_DOUBLE_EQ(rec.camera.p2, 0.002);
  ASSERT_EQ(rec.images.size(), 2u);
  ASSERT_TRUE(rec.images.count(70));
  ASSERT_TRUE(rec.images.count(90));
  EXPECT_LT(RotationAngle(rec.images.at(90).cam_from_world.rotation, q), 1e-9);
  EXPECT_DOUBLE_EQ(rec.images.at(90).cam_from_world.translation.x(), 9.0);
  ASSERT_EQ(rec.points.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.points[0].xyz.z(), 30.0);
  EXPECT_DOUBLE_EQ(rec.points[0].error_px, 0.7);
  ASSERT_EQ(rec.points[0].track.size(), 2u);
  EXPECT_EQ(rec.points[0].track[1].frame_index, 90);
  EXPECT_EQ(rec.points[0].track[1].keypoint_index, 1);
  EXPECT_FLOAT_EQ(rec.points[0].track[1].xy.x(), 10.5f + 1 + 9 - 0.5f);
  EXPECT_FLOAT_EQ(rec.points[0].track[1].xy.y(), 20.0f);

  const ReconstructionStats stats = ComputeStats(rec);
  EXPECT_EQ(stats.registered_frames, 2);
  EXPECT_EQ(stats.points, 1);
  EXPECT_DOUBLE_EQ(stats.mean_track_length, 2.0);
  EXPECT_DOUBLE_EQ(stats.mean_reprojection_error_px, 0.7);

  // Truncated file: FileError naming it.
  fs::resize_file(dir / "points3D.bin", 30);
  try {
    ReadColmapBinaryModel(dir);
    ADD_FAILURE() << "no exception";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("points3D.bin"), std::string::npos);
  }
  fs::remove_all(dir);
}

// cameras.bin holding `camera` as COLMAP would, beside an empty images.bin
// and points3D.bin: a model for COLMAP's model_converter and the reader.
void WriteCameraOnlyModel(const fs::path& dir, const Camera& camera) {
  fs::create_directories(dir);
  const ColmapCamera colmap = ToColmapCamera(camera);
  std::ofstream out(dir / "cameras.bin", std::ios::binary);
  Put<uint64_t>(out, 1);
  Put<uint32_t>(out, 1);
  Put<int32_t>(out, colmap.model_id);
  Put<uint64_t>(out, camera.width);
  Put<uint64_t>(out, camera.height);
  for (double v : colmap.params) Put(out, v);
  std::ofstream images(dir / "images.bin", std::ios::binary);
  Put<uint64_t>(images, 0);
  std::ofstream points(dir / "points3D.bin", std::ios::binary);
  Put<uint64_t>(points, 0);
}

// camera.yaml -> COLMAP (cameras.txt, by COLMAP's own model_converter) ->
// back, for `camera`: every coefficient survives, under `colmap_model`.
void ExpectRoundTripThroughColmap(const Camera& camera,
                                  const std::string& colmap_model,
                                  const fs::path& dir) {
  fs::create_directories(dir);
  WriteCameraYaml(dir / "camera.yaml", camera);
  WriteCameraOnlyModel(dir / "bin", ReadCameraYaml(dir / "camera.yaml"));
  fs::create_directories(dir / "txt");
  ASSERT_TRUE(RunColmap("colmap",
                        ColmapModelToTextArgs(dir / "bin", dir / "txt"),
                        dir / "log.txt")
                  .ok);
  std::ifstream txt(dir / "txt" / "cameras.txt");
  std::string line;
  while (std::getline(txt, line) && (line.empty() || line[0] == '#')) {
  }
  std::istringstream fields(line);
  int id = 0, width = 0, height = 0;
  std::string model;
  fields >> id >> model >> width >> height;
  EXPECT_EQ(model, colmap_model);
  std::vector<double> params;
  for (double v; fields >> v;) params.push_back(v);
  const std::vector<double> want = camera.DistortionCoefficients();
  ASSERT_EQ(params.size(), 4 + (colmap_model == "FULL_OPENCV" ? 8u : 4u))
      << line;
  // And back to COLMAP's binary form, read as vl reads a mapper's output.
  fs::create_directories(dir / "back");
  std::vector<std::string> to_bin =
      ColmapModelToTextArgs(dir / "txt", dir / "back");
  to_bin.back() = "BIN";
  ASSERT_TRUE(RunColmap("colmap", to_bin, dir / "log.txt", true).ok);
  WriteCameraYaml(dir / "back.yaml",
                  ReadColmapBinaryModel(dir / "back").camera);
  const Camera read = ReadCameraYaml(dir / "back.yaml");
  EXPECT_EQ(read.model, camera.model);
  EXPECT_EQ(read.width, camera.width);
  const std::vector<double> got = read.DistortionCoefficients();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], 1e-12) << colmap_model << " " << i;
  }
  EXPECT_NEAR(read.fx, camera.fx, 1e-9);
  EXPECT_NEAR(read.cx, camera.cx, 1e-9);
}

TEST(ColmapModel, RationalAndFisheyeCamerasRoundTripThroughColmap) {
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not on PATH";
  const fs::path dir = TempDir("camera_round_trip");
  Camera rational = Camera::Pinhole(1280, 720, 1001.5, 999.25, 639.5, 359.5);
  rational.model = Camera::Model::kOpenCV;
  rational.k1 = -0.12;
  rational.k2 = 0.03;
  rational.p1 = 4e-4;
  rational.p2 = -3e-4;
  rational.k3 = -0.004;
  rational.k4 = 0.05;
  rational.k5 = -0.006;
  rational.k6 = 0.0007;
  ExpectRoundTripThroughColmap(rational, "FULL_OPENCV", dir / "rational");
  Camera fisheye = Camera::Pinhole(1280, 720, 450.5, 451.25, 639.5, 359.5);
  fisheye.model = Camera::Model::kFisheye;
  fisheye.k1 = 0.04;
  fisheye.k2 = -0.007;
  fisheye.k3 = 0.0015;
  fisheye.k4 = -0.0002;
  ExpectRoundTripThroughColmap(fisheye, "OPENCV_FISHEYE", dir / "fisheye");
  fs::remove_all(dir);
}

// Self-calibration: a survey whose database camera is 5% off in focal
// length comes back from the mapper with the true focal length when it may
// refine the intrinsics, and keeps the wrong one when it may not.
TEST(ColmapMapper, RefinesAWrongFocalLength) {
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not on PATH";
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(12, 3, 1.0, 3, 0.25);
  Camera nominal = scene.camera;
  nominal.fx = nominal.fy = scene.camera.fx * 1.05;
  ThreadPool pool(2);
  const MatchingResult matches =
      MatchFrames(PlacesAtFrameRate(scene.frame_indices, 30.0), scene.features,
                  nominal, MatchingOptions(), &pool);
  const fs::path dir = TempDir("refine");
  WriteColmapDatabase(dir / "database.db", nominal, scene.frame_indices,
                      scene.features, matches.pairs);
  MapperOptions options;
  options.refine_intrinsics = true;
  const MapperResult refined =
      RunColmapMapper(dir / "database.db", dir / "refined", options, &pool);
  ASSERT_TRUE(refined.success) << refined.failure_reason;
  const Camera& c = refined.reconstruction.camera;
  EXPECT_NEAR(c.fx / scene.camera.fx, 1.0, 0.005) << c.fx;
  EXPECT_NEAR(c.fy / scene.camera.fy, 1.0, 0.005) << c.fy;
  EXPECT_DOUBLE_EQ(c.cx, scene.camera.cx);  // The principal point is fixed.
  const MapperResult fixed = RunColmapMapper(dir / "database.db", dir / "fixed",
                                             MapperOptions(), &pool);
  ASSERT_TRUE(fixed.success) << fixed.failure_reason;
  EXPECT_DOUBLE_EQ(fixed.reconstruction.camera.fx, nominal.fx);
  fs::remove_all(dir);
}

TEST(ColmapMapper, ReconstructsSyntheticSurvey) {
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not on PATH";
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(12, 3, 1.0, 3);
  ThreadPool pool(2);
  MatchingOptions matching;
  const MatchingResult matches =
      MatchFrames(PlacesAtFrameRate(scene.frame_indices, 30.0), scene.features,
                  scene.camera, matching, &pool);
  const fs::path dir = TempDir("mapper");
  WriteColmapDatabase(dir / "database.db", scene.camera, scene.frame_indices,
                      scene.features, matches.pairs);
  const MapperResult r = RunColmapMapper(dir / "database.db", dir / "work",
                                         MapperOptions(), &pool);
  ASSERT_TRUE(r.success) << r.failure_reason;
  EXPECT_TRUE(fs::exists(r.log_path));
  EXPECT_EQ(r.stats.registered_frames, 12);
  EXPECT_GT(r.stats.points, 500);
  EXPECT_GT(r.stats.mean_track_length, 3.0);
  EXPECT_LT(r.stats.mean_reprojection_error_px, 1.0);
  ASSERT_GE(r.models.size(), 1u);
  EXPECT_EQ(r.models[0].registered_frames, 12);
  // The model equals the truth up to a similarity: relative rotations match
  // and centres keep their spacing ratios.
  const Rigid3d& a = r.reconstruction.images.at(0).cam_from_world;
  const Rigid3d& b = r.reconstruction.images.at(33).cam_from_world;
  const Eigen::Quaterniond relative = b.rotation * a.rotation.conjugate();
  const Eigen::Quaterniond truth = scene.world_from_cam[11].Inverse().rotation *
                                   scene.world_from_cam[0].rotation;
  EXPECT_LT(RotationAngle(relative, truth), 0.5 * M_PI / 180);
  const double d01 =
      (r.reconstruction.images.at(3).cam_from_world.Inverse().translation -
       a.Inverse().translation)
          .norm();
  const double d011 =
      (b.Inverse().translation - a.Inverse().translation).norm();
  EXPECT_NEAR(d011 / d01, 11.0, 0.2);
  // Tracks refer to the keypoints of the database.
  const ReconstructedPoint& p = r.reconstruction.points.front();
  for (const TrackElement& e : p.track) {
    const int image = e.frame_index / 3;
    EXPECT_LT(
        (scene.features[image].keypoints[e.keypoint_index].xy - e.xy).norm(),
        1e-3);
  }
  fs::remove_all(dir);
}

TEST(ColmapMapper, ArgumentsCarryTheOptions) {
  MapperOptions o;
  std::vector<std::string> args =
      ColmapMapperArguments("db.db", "images", "sparse", o, 3);
  auto value = [&](const std::string& flag) -> std::string {
    const auto it = std::find(args.begin(), args.end(), flag);
    return it == args.end() || it + 1 == args.end() ? "<absent>" : *(it + 1);
  };
  EXPECT_EQ(args[0], "colmap");
  EXPECT_EQ(args[1], "mapper");
  EXPECT_EQ(value("--database_path"), "db.db");
  EXPECT_EQ(value("--Mapper.num_threads"), "3");
  EXPECT_DOUBLE_EQ(std::stod(value("--Mapper.init_max_forward_motion")),
                   o.init_max_forward_motion);
  EXPECT_DOUBLE_EQ(std::stod(value("--Mapper.init_min_tri_angle")),
                   o.init_min_tri_angle);
  EXPECT_EQ(value("--Mapper.multiple_models"), "1");
  EXPECT_DOUBLE_EQ(std::stod(value("--Mapper.ba_global_images_ratio")), 1.1);
  EXPECT_DOUBLE_EQ(std::stod(value("--Mapper.ba_global_points_ratio")), 1.1);
  EXPECT_EQ(value("--Mapper.init_image_id1"), "<absent>");
  o.init_image_id1 = 4;
  o.init_image_id2 = 9;
  o.multiple_models = false;
  args = ColmapMapperArguments("db.db", "images", "sparse", o, 3);
  EXPECT_EQ(value("--Mapper.init_image_id1"), "4");
  EXPECT_EQ(value("--Mapper.init_image_id2"), "9");
  EXPECT_EQ(value("--Mapper.multiple_models"), "0");
}

TEST(Options, MapperInitChecks) {
  MapperOptions m;
  m.init_max_forward_motion = 1.5;
  EXPECT_THROW(m.Check(), ConfigError);
  m = MapperOptions();
  m.init_image_id1 = 3;  // Without its partner.
  EXPECT_THROW(m.Check(), ConfigError);
  m.init_image_id2 = 3;
  EXPECT_THROW(m.Check(), ConfigError);
  m.init_image_id2 = 5;
  EXPECT_NO_THROW(m.Check());
  m.ba_global_images_ratio = 1.0;  // A global BA after every image.
  EXPECT_THROW(m.Check(), ConfigError);
}

// A walk looking ahead: every baseline is along the optical axis and the
// parallax is low near the focus of expansion. The mapper must still register
// every frame in one model, with the centres evenly spaced.
TEST(ColmapMapper, ReconstructsForwardWalk) {
  if (!ColmapAvailable()) GTEST_SKIP() << "colmap not on PATH";
  const testing::SyntheticScene scene =
      testing::MakeForwardScene(12, 3, 1.0, 7);
  ThreadPool pool(2);
  const MatchingResult matches =
      MatchFrames(PlacesAtFrameRate(scene.frame_indices, 30.0), scene.features,
                  scene.camera, MatchingOptions(), &pool);
  const fs::path dir = TempDir("forward");
  WriteColmapDatabase(dir / "database.db", scene.camera, scene.frame_indices,
                      scene.features, matches.pairs);
  const MapperResult r = RunColmapMapper(dir / "database.db", dir / "work",
                                         MapperOptions(), &pool);
  ASSERT_TRUE(r.success) << r.failure_reason;
  EXPECT_EQ(r.stats.registered_frames, 12);
  EXPECT_EQ(r.models.size(), 1u);
  // Centre spacing is uniform along the walk (up to the model's scale).
  const auto centre = [&](int frame) {
    return r.reconstruction.images.at(frame)
        .cam_from_world.Inverse()
        .translation;
  };
  const double d1 = (centre(3) - centre(0)).norm();
  EXPECT_NEAR((centre(33) - centre(0)).norm() / d1, 11.0, 0.3);
  fs::remove_all(dir);
}

TEST(ColmapMapper, FailureIsAStatusWithReason) {
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(3, 1, 1.0, 4);
  const fs::path dir = TempDir("mapper_fail");
  WriteColmapDatabase(dir / "database.db", scene.camera, scene.frame_indices,
                      scene.features, {});
  MapperOptions missing;
  missing.colmap = "/nonexistent/colmap";
  const MapperResult r =
      RunColmapMapper(dir / "database.db", dir / "work", missing, nullptr);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure_reason.find("nonexistent"), std::string::npos)
      << r.failure_reason;
  if (ColmapAvailable()) {
    // No matches: COLMAP finds no initial pair and leaves no model.
    const MapperResult none = RunColmapMapper(dir / "database.db", dir / "work",
                                              MapperOptions(), nullptr);
    EXPECT_FALSE(none.success);
    EXPECT_FALSE(none.failure_reason.empty());
  }
  fs::remove_all(dir);
}

// A reconstruction of the synthetic scene with exact tracks whose camera path
// has drifted (a growing sideways offset and a scale error), in a model frame.
Reconstruction DriftedReconstruction(const testing::SyntheticScene& scene,
                                     const Sim3d& model_from_world) {
  Reconstruction rec;
  rec.camera = scene.camera;
  for (size_t f = 0; f < scene.frame_indices.size(); ++f) {
    Rigid3d world_from_cam = scene.world_from_cam[f];
    const double along = world_from_cam.translation.x();
    world_from_cam.translation +=
        Eigen::Vector3d(0.08 * along, 0.02 * along * along, 0.3);
    ReconstructedImage image;
    image.frame_index = scene.frame_indices[f];
    image.cam_from_world =
        model_from_world.TransformPose(world_from_cam).Inverse();
    rec.images[image.frame_index] = image;
  }
  std::map<int, ReconstructedPoint> points;
  for (size_t f = 0; f < scene.features.size(); ++f) {
    for (size_t k = 0; k < scene.point_ids[f].size(); ++k) {
      ReconstructedPoint& p = points[scene.point_ids[f][k]];
      p.track.push_back(
          {scene.frame_indices[f], int(k), scene.features[f].keypoints[k].xy});
    }
  }
  for (auto& [id, p] : points) {
    if (p.track.size() < 2) continue;
    p.xyz =
        model_from_world * (scene.points[id] + Eigen::Vector3d(0.1, 0.2, -0.1));
    rec.points.push_back(p);
  }
  return rec;
}

TEST(PriorBundleAdjustment, PullsDriftedPathTowardPriors) {
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(15, 2, 1.0, 5);
  // The model frame: scaled, rotated and shifted from the world.
  const Sim3d model_from_world(
      0.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(3, -1, 2));
  const Reconstruction drifted = DriftedReconstruction(scene, model_from_world);
  std::vector<PositionPrior> priors;
  std::mt19937 rng(9);
  std::normal_distribution<double> gps(0, 0.1);
  for (size_t f = 0; f < scene.frame_indices.size(); ++f) {
    priors.push_back({scene.frame_indices[f],
                      scene.world_from_cam[f].translation +
                          Eigen::Vector3d(gps(rng), gps(rng), gps(rng))});
  }
  PriorBundleOptions options;
  options.prior_sigma_m = 0.1;
  ThreadPool pool(2);
  const PriorBundleResult r = BundleAdjustWithPriors(
      drifted, priors, model_from_world.Inverse(), options, &pool);
  EXPECT_EQ(r.priors_used, 15);
  EXPECT_GT(r.prior_rms_before_m, 1.0);
  EXPECT_LT(r.prior_rms_after_m, 0.2 * r.prior_rms_before_m);
  EXPECT_LT(r.final_cost, r.initial_cost);
  // In the prior (world) frame, close to the true path.
  double worst = 0.0;
  for (size_t f = 0; f < scene.frame_indices.size(); ++f) {
    const Eigen::Vector3d centre =
        r.reconstruction.images.at(scene.frame_indices[f])
            .cam_from_world.Inverse()
            .translation;
    worst =
        std::max(worst, (centre - scene.world_from_cam[f].translation).norm());
  }
  EXPECT_LT(worst, 0.25);
  EXPECT_LT(ComputeStats(r.reconstruction).mean_reprojection_error_px, 1.0);
}

// Each prior's own sigma weighs it: one prior 2 m off the true path pulls its
// camera to it when it claims a millimetre, and is outweighed by the others
// (and the images) when it claims 10 m.
TEST(PriorBundleAdjustment, EachPriorsSigmaIsHonoured) {
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(15, 2, 1.0, 5);
  const Sim3d model_from_world(
      0.5, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(3, -1, 2));
  const Reconstruction drifted = DriftedReconstruction(scene, model_from_world);
  const std::size_t odd = 7;
  const Eigen::Vector3d offset(0.0, 2.0, 0.0);
  auto adjusted_offset = [&](double odd_sigma_m) {
    std::vector<PositionPrior> priors;
    for (size_t f = 0; f < scene.frame_indices.size(); ++f) {
      PositionPrior prior{scene.frame_indices[f],
                          scene.world_from_cam[f].translation, 0.0};
      if (f == odd) {
        prior.position += offset;
        prior.sigma_m = odd_sigma_m;
      }
      priors.push_back(prior);
    }
    PriorBundleOptions options;
    options.prior_sigma_m = 0.05;  // The priors without their own.
    ThreadPool pool(2);
    const PriorBundleResult r = BundleAdjustWithPriors(
        drifted, priors, model_from_world.Inverse(), options, &pool);
    EXPECT_EQ(r.priors_used, 15);
    const Eigen::Vector3d centre =
        r.reconstruction.images.at(scene.frame_indices[odd])
            .cam_from_world.Inverse()
            .translation;
    return (centre - scene.world_from_cam[odd].translation).norm();
  };
  const double loose = adjusted_offset(10.0);
  const double tight = adjusted_offset(0.001);
  EXPECT_LT(loose, 0.3);
  EXPECT_GT(tight, 1.5);
}

}  // namespace
}  // namespace vl
