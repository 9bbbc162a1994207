#include "localizer/sfm/colmap_database.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Geometry>

#include "localizer/base/error.h"
#include "localizer/sfm/reconstruction.h"

namespace vl {
namespace {

// COLMAP 3.8's schema, as `colmap database_creator` writes it.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS cameras (
  camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  model INTEGER NOT NULL,
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  params BLOB,
  prior_focal_length INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS images (
  image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL,
  name TEXT NOT NULL UNIQUE,
  camera_id INTEGER NOT NULL,
  prior_qw REAL, prior_qx REAL, prior_qy REAL, prior_qz REAL,
  prior_tx REAL, prior_ty REAL, prior_tz REAL,
  CONSTRAINT image_id_check CHECK(image_id >= 0 and image_id < 2147483647),
  FOREIGN KEY(camera_id) REFERENCES cameras(camera_id));
CREATE UNIQUE INDEX IF NOT EXISTS index_name ON images(name);
CREATE TABLE IF NOT EXISTS keypoints (
  image_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS descriptors (
  image_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS matches (
  pair_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB);
CREATE TABLE IF NOT EXISTS two_view_geometries (
  pair_id INTEGER PRIMARY KEY NOT NULL,
  rows INTEGER NOT NULL, cols INTEGER NOT NULL, data BLOB,
  config INTEGER NOT NULL,
  F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
)sql";

// COLMAP camera model ids (src/base/camera_models.h).
constexpr int kColmapPinhole = 1;
constexpr int kColmapRadial = 3;
constexpr int kColmapOpenCV = 4;
constexpr int kColmapOpenCVFisheye = 5;
constexpr int kColmapFullOpenCV = 6;
// TwoViewGeometry::CALIBRATED.
constexpr int kConfigCalibrated = 2;

class Database {
 public:
  explicit Database(const std::filesystem::path& path) : path_(path.string()) {
    if (sqlite3_open(path_.c_str(), &db_) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "cannot open";
      sqlite3_close(db_);
      throw FileError(path_, "cannot create SQLite database: " + why);
    }
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void Exec(const char* sql) {
    char* message = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string why = message ? message : "unknown";
      sqlite3_free(message);
      throw FileError(path_, "SQLite: " + why);
    }
  }
  sqlite3_stmt* Prepare(const char* sql) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &stmt, nullptr) != SQLITE_OK) Fail();
    return stmt;
  }
  void Step(sqlite3_stmt* stmt) {
    if (sqlite3_step(stmt) != SQLITE_DONE) Fail();
    sqlite3_reset(stmt);
    sqlite3_clear_bindings(stmt);
  }
  [[noreturn]] void Fail() {
    throw FileError(path_, std::string("SQLite: ") + sqlite3_errmsg(db_));
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

// Finalises a statement on scope exit.
struct Statement {
  sqlite3_stmt* stmt;
  ~Statement() { sqlite3_finalize(stmt); }
};

template <typename T>
void BindBlob(sqlite3_stmt* stmt, int column, const std::vector<T>& data) {
  sqlite3_bind_blob(stmt, column, data.data(),
                    static_cast<int>(data.size() * sizeof(T)),
                    SQLITE_TRANSIENT);
}

std::vector<uint32_t> MatchBlob(const std::vector<FeatureMatch>& matches) {
  std::vector<uint32_t> data;
  data.reserve(matches.size() * 2);
  for (const FeatureMatch& m : matches) {
    data.push_back(static_cast<uint32_t>(m.index1));
    data.push_back(static_cast<uint32_t>(m.index2));
  }
  return data;
}

void InsertCamera(Database& db, const Camera& camera) {
  const ColmapCamera colmap = ToColmapCamera(camera);
  Statement s{
      db.Prepare("INSERT INTO cameras(camera_id, model, width, height, params, "
                 "prior_focal_length) "
                 "VALUES(1, ?, ?, ?, ?, 1)")};
  sqlite3_bind_int(s.stmt, 1, colmap.model_id);
  sqlite3_bind_int(s.stmt, 2, camera.width);
  sqlite3_bind_int(s.stmt, 3, camera.height);
  BindBlob(s.stmt, 4, colmap.params);
  db.Step(s.stmt);
}

}  // namespace

ColmapCamera ToColmapCamera(const Camera& camera) {
  ColmapCamera c;
  c.model_id = kColmapPinhole;
  c.params = {camera.fx, camera.fy, camera.cx + 0.5, camera.cy + 0.5};
  if (camera.model == Camera::Model::kFisheye) {
    c.params.insert(c.params.end(),
                    {camera.k1, camera.k2, camera.k3, camera.k4});
    c.model_id = kColmapOpenCVFisheye;
    c.model_name = "OPENCV_FISHEYE";
  } else if (camera.model == Camera::Model::kOpenCV && camera.fx == camera.fy &&
             camera.p1 == 0.0 && camera.p2 == 0.0 && camera.k3 == 0.0 &&
             !camera.HasRationalTerms()) {
    // RADIAL: f cx cy k1 k2. With one focal length and no tangential terms
    // the mapper refines (--refine-intrinsics) one focal length and k1 k2, as
    // COLMAP does for a camera it knows nothing about; separate fx and fy
    // are poorly pinned down by a forward walk.
    c.params = {camera.fx, camera.cx + 0.5, camera.cy + 0.5, camera.k1,
                camera.k2};
    c.model_id = kColmapRadial;
    c.model_name = "RADIAL";
  } else if (camera.model == Camera::Model::kOpenCV) {
    c.params.insert(c.params.end(),
                    {camera.k1, camera.k2, camera.p1, camera.p2});
    c.model_id = kColmapOpenCV;
    c.model_name = "OPENCV";
    if (camera.k3 != 0.0 || camera.HasRationalTerms()) {
      // FULL_OPENCV: k1 k2 p1 p2 k3 k4 k5 k6.
      c.params.insert(c.params.end(),
                      {camera.k3, camera.k4, camera.k5, camera.k6});
      c.model_id = kColmapFullOpenCV;
      c.model_name = "FULL_OPENCV";
    }
  }
  return c;
}

std::string ColmapCamera::ParamsString() const {
  std::string out;
  char buffer[32];
  for (std::size_t i = 0; i < params.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), "%.17g", params[i]);
    if (i > 0) out += ',';
    out += buffer;
  }
  return out;
}

long long ColmapPairId(int image_id1, int image_id2) {
  if (image_id1 > image_id2) std::swap(image_id1, image_id2);
  return static_cast<long long>(image_id1) * kColmapMaxImageId + image_id2;
}

namespace {

// COLMAP's 6-column affine keypoints: x, y, a11, a12, a21, a22 with the shape
// scale * rotation(angle), in COLMAP's pixel convention (centre at 0.5).
std::vector<float> ColmapKeypoints(const FrameFeatures& f) {
  std::vector<float> kp;
  kp.reserve(f.keypoints.size() * 6);
  for (const Keypoint& k : f.keypoints) {
    const float angle = k.angle * static_cast<float>(M_PI / 180.0);
    const float s = k.scale * 0.5f;
    kp.insert(kp.end(),
              {k.xy.x() + 0.5f, k.xy.y() + 0.5f, s * std::cos(angle),
               -s * std::sin(angle), s * std::sin(angle), s * std::cos(angle)});
  }
  return kp;
}

// One image row per frame (image ids from 1, in order), with its keypoints
// and descriptors.
void InsertImages(Database& db, const std::vector<int>& frame_indices,
                  const std::vector<FrameFeatures>& features) {
  Statement image{db.Prepare(
      "INSERT INTO images(image_id, name, camera_id) VALUES(?, ?, 1)")};
  Statement keypoints{
      db.Prepare("INSERT INTO keypoints(image_id, rows, cols, data) "
                 "VALUES(?, ?, 6, ?)")};
  Statement descriptors{
      db.Prepare("INSERT INTO descriptors(image_id, rows, cols, data) "
                 "VALUES(?, ?, 128, ?)")};
  for (size_t i = 0; i < features.size(); ++i) {
    const int image_id = static_cast<int>(i) + 1;
    const std::string name = ImageNameForFrame(frame_indices[i]);
    sqlite3_bind_int(image.stmt, 1, image_id);
    sqlite3_bind_text(image.stmt, 2, name.c_str(), -1, SQLITE_TRANSIENT);
    db.Step(image.stmt);

    const FrameFeatures& f = features[i];
    sqlite3_bind_int(keypoints.stmt, 1, image_id);
    sqlite3_bind_int(keypoints.stmt, 2, static_cast<int>(f.keypoints.size()));
    BindBlob(keypoints.stmt, 3, ColmapKeypoints(f));
    db.Step(keypoints.stmt);

    sqlite3_bind_int(descriptors.stmt, 1, image_id);
    sqlite3_bind_int(descriptors.stmt, 2,
                     static_cast<int>(f.descriptors.rows()));
    sqlite3_bind_blob(descriptors.stmt, 3, f.descriptors.data(),
                      static_cast<int>(f.descriptors.size()), SQLITE_TRANSIENT);
    db.Step(descriptors.stmt);
  }
}

// A verified pair's two-view geometry row (calibrated: E and the relative
// pose; F and H zero).
void InsertGeometry(Database& db, Statement& geometry, long long pair_id,
                    const TwoViewGeometry& g) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> E = g.E;
  const std::vector<double> e(E.data(), E.data() + 9);
  const std::vector<double> zero(9, 0.0);
  const Eigen::Quaterniond& q = g.cam2_from_cam1.rotation;
  const std::vector<double> qvec = {q.w(), q.x(), q.y(), q.z()};
  const Eigen::Vector3d& t = g.cam2_from_cam1.translation;
  const std::vector<double> tvec = {t.x(), t.y(), t.z()};
  sqlite3_bind_int64(geometry.stmt, 1, pair_id);
  sqlite3_bind_int(geometry.stmt, 2, static_cast<int>(g.inliers.size()));
  BindBlob(geometry.stmt, 3, MatchBlob(g.inliers));
  sqlite3_bind_int(geometry.stmt, 4, kConfigCalibrated);
  BindBlob(geometry.stmt, 5, zero);
  BindBlob(geometry.stmt, 6, e);
  BindBlob(geometry.stmt, 7, zero);
  BindBlob(geometry.stmt, 8, qvec);
  BindBlob(geometry.stmt, 9, tvec);
  db.Step(geometry.stmt);
}

// The matches of every pair that has some, and the geometry of the verified.
void InsertPairs(Database& db, const std::vector<PairResult>& pairs,
                 int num_images) {
  Statement matches{db.Prepare(
      "INSERT INTO matches(pair_id, rows, cols, data) VALUES(?, ?, 2, ?)")};
  Statement geometry{
      db.Prepare("INSERT INTO two_view_geometries(pair_id, rows, cols, data, "
                 "config, F, E, H, qvec, "
                 "tvec) VALUES(?, ?, 2, ?, ?, ?, ?, ?, ?, ?)")};
  for (const PairResult& pair : pairs) {
    // COLMAP orders the ids in a pair; index1 belongs to image1 < image2.
    CheckOption(pair.image1 < pair.image2 && pair.image2 < num_images,
                "colmap database: pair with bad image positions");
    if (pair.matches.empty()) continue;
    const long long pair_id = ColmapPairId(pair.image1 + 1, pair.image2 + 1);
    sqlite3_bind_int64(matches.stmt, 1, pair_id);
    sqlite3_bind_int(matches.stmt, 2, static_cast<int>(pair.matches.size()));
    BindBlob(matches.stmt, 3, MatchBlob(pair.matches));
    db.Step(matches.stmt);
    if (pair.geometry.verified) {
      InsertGeometry(db, geometry, pair_id, pair.geometry);
    }
  }
}

}  // namespace

void WriteColmapDatabase(const std::filesystem::path& path,
                         const Camera& camera,
                         const std::vector<int>& frame_indices,
                         const std::vector<FrameFeatures>& features,
                         const std::vector<PairResult>& pairs) {
  CheckOption(frame_indices.size() == features.size(),
              "colmap database: one FrameFeatures per frame index is required");
  const std::filesystem::path temp = path.string() + ".tmp";
  std::error_code ec;
  std::filesystem::remove(temp, ec);
  try {
    Database db(temp);
    db.Exec(kSchema);
    db.Exec("BEGIN TRANSACTION");
    InsertCamera(db, camera);
    InsertImages(db, frame_indices, features);
    InsertPairs(db, pairs, static_cast<int>(features.size()));
    db.Exec("COMMIT");
  } catch (...) {
    std::filesystem::remove(temp, ec);
    throw;
  }
  std::filesystem::rename(temp, path, ec);
  if (ec)
    throw FileError(path.string(),
                    "cannot move database into place: " + ec.message());
}

}  // namespace vl
