#include "localizer/model/catalogue.h"

#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geo/geodesy.h"
#include "localizer/model/ply.h"
#include "tests/localizer/base/temp_dir.h"
#include "tests/localizer/model/test_util.h"

namespace vl {
namespace {

// A model whose survey camera centres are `enu` (metres, local ENU about
// `origin`).
Model LocatedModel(const GeoPoint& origin,
                   const std::vector<Eigen::Vector3d>& enu, unsigned seed) {
  Model m = testing::MakeRandomModel(5, 1, seed);
  m.geo_origin = origin;
  m.frames.clear();
  for (std::size_t i = 0; i < enu.size(); ++i) {
    const Eigen::Vector3d model_centre = m.world_from_model.Inverse() * enu[i];
    m.frames.push_back(
        ModelFrame{static_cast<int>(10 * i), 0.1 * i,
                   Rigid3d(Eigen::Quaterniond::Identity(), -model_centre)});
  }
  return m;
}

// A straight survey `length_m` long heading east from `origin`.
Model StreetModel(const GeoPoint& origin, double length_m, unsigned seed) {
  std::vector<Eigen::Vector3d> enu;
  for (double x = 0.0; x <= length_m; x += 1.0) enu.emplace_back(x, 0.0, 1.5);
  return LocatedModel(origin, enu, seed);
}

const GeoPoint kChicago{41.8708, -87.6505, 181.0};
const GeoPoint kParis{48.8584, 2.2945, 35.0};

// `enu` metres from `origin`, as WGS84.
GeoPoint Offset(const GeoPoint& origin, double east, double north) {
  return EnuFrame(origin).ToGeo(Eigen::Vector3d(east, north, 0.0));
}

TEST(CoverageTest, OutlineOfAStreetIsItsCameraLine) {
  const std::optional<CoverageArea> area =
      ModelCoverage(StreetModel(kChicago, 60.0, 1));
  ASSERT_TRUE(area.has_value());
  ASSERT_EQ(area->outline.size(), 2u);  // Collinear centres.
  EXPECT_NEAR(area->radius_m, 30.0, 0.01);
  EXPECT_NEAR(DistanceToArea(*area, Offset(kChicago, 30.0, 0.0)), 0.0, 0.01);
  EXPECT_NEAR(DistanceToArea(*area, Offset(kChicago, 30.0, 12.0)), 12.0, 0.01);
  EXPECT_NEAR(DistanceToArea(*area, Offset(kChicago, -5.0, 0.0)), 5.0, 0.01);
  EXPECT_NEAR(DistanceToArea(*area, Offset(kChicago, 63.0, -4.0)), 5.0, 0.01);
}

TEST(CoverageTest, InsideALoopIsDistanceZero) {
  std::vector<Eigen::Vector3d> loop;
  for (int i = 0; i < 400; ++i) {
    const double a = 2.0 * M_PI * i / 400.0;
    loop.emplace_back(20.0 * std::cos(a), 10.0 * std::sin(a), 0.0);
  }
  const std::optional<CoverageArea> area =
      ModelCoverage(LocatedModel(kParis, loop, 2));
  ASSERT_TRUE(area.has_value());
  EXPECT_LE(area->outline.size(), 16u);  // Simplified.
  EXPECT_GT(area->outline.size(), 8u);
  EXPECT_EQ(DistanceToArea(*area, Offset(kParis, 5.0, 3.0)), 0.0);
  // Simplified to 16 vertices, the outline cuts the ellipse by < 0.5 m.
  EXPECT_NEAR(DistanceToArea(*area, Offset(kParis, 0.0, 25.0)), 15.0, 0.5);
}

TEST(CoverageTest, NoGeoOriginNoCoverage) {
  Model m = StreetModel(kChicago, 10.0, 3);
  m.geo_origin.reset();
  EXPECT_FALSE(ModelCoverage(m).has_value());
}

TEST(CatalogueTest, FindsByNameAndLocation) {
  const auto dir = testing_util::TempDir("vl_catalogue_find");
  {
    ModelCatalogue catalogue(dir);
    catalogue.Add("chicago", StreetModel(kChicago, 60.0, 1));
    catalogue.Add("paris", StreetModel(kParis, 20.0, 2));
    Model nowhere = testing::MakeRandomModel(3, 1, 3);
    nowhere.geo_origin.reset();
    catalogue.Add("nowhere", nowhere);
    EXPECT_THROW(catalogue.Add("../escape", nowhere), ConfigError);
    EXPECT_THROW(catalogue.Add(".hidden", nowhere), ConfigError);
  }
  const ModelCatalogue catalogue(dir);  // Re-read from catalogue.csv.
  ASSERT_EQ(catalogue.entries().size(), 3u);
  const auto paris = catalogue.FindByName("paris");
  ASSERT_TRUE(paris.has_value());
  EXPECT_EQ(paris->points, 5);
  EXPECT_EQ(paris->frames, 21);
  EXPECT_EQ(paris->file, dir / "paris.vlm");
  const std::string bytes = ReadFile(paris->file);
  EXPECT_EQ(paris->bytes, static_cast<long>(bytes.size()));
  EXPECT_EQ(paris->crc32, Crc32(bytes.data(), bytes.size()));
  EXPECT_EQ(LoadModel(paris->file).points.size(), 5u);
  EXPECT_FALSE(catalogue.FindByName("london").has_value());
  EXPECT_FALSE(catalogue.FindByName("nowhere")->coverage.has_value());

  // 40 m along the Chicago street, 111 m north of it.
  const GeoPoint north = Offset(kChicago, 40.0, 111.0);
  const std::vector<CatalogueMatch> near = catalogue.FindNear(north, 500.0);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].entry.name, "chicago");
  EXPECT_NEAR(near[0].distance_m, 111.0, 0.05);
  EXPECT_TRUE(catalogue.FindNear(north, 50.0).empty());
  const std::vector<CatalogueMatch> all =
      catalogue.FindNear(north, std::numeric_limits<double>::infinity());
  ASSERT_EQ(all.size(), 2u);  // Nearest first; "nowhere" has no area.
  EXPECT_EQ(all[1].entry.name, "paris");
  EXPECT_GT(all[1].distance_m, 6.0e6);
  std::filesystem::remove_all(dir);
}

TEST(CatalogueTest, ChoosesTheCoveringModelOrNamesTheNearest) {
  const auto dir = testing_util::TempDir("vl_catalogue_choose");
  ModelCatalogue catalogue(dir);
  catalogue.Add("west", StreetModel(kChicago, 60.0, 1));
  catalogue.Add("east", StreetModel(Offset(kChicago, 200.0, 0.0), 60.0, 2));
  EXPECT_EQ(ChooseModel(catalogue, Offset(kChicago, 230.0, 8.0)).entry.name,
            "east");
  EXPECT_EQ(ChooseModel(catalogue, Offset(kChicago, 10.0, -3.0)).entry.name,
            "west");
  try {
    ChooseModel(catalogue, Offset(kChicago, 135.0, 0.0));
    FAIL() << "a query between the streets is in neither";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'east', is 65 m away"), std::string::npos)
        << message;
  }
  ModelChoiceOptions wide;
  wide.max_distance_m = 100.0;
  EXPECT_EQ(
      ChooseModel(catalogue, Offset(kChicago, 135.0, 0.0), wide).entry.name,
      "east");
  ModelCatalogue empty(testing_util::TempDir("vl_catalogue_choose_empty"));
  EXPECT_THROW(ChooseModel(empty, kChicago), ConfigError);
  std::filesystem::remove_all(dir);
}

TEST(CatalogueTest, ReAddReplacesEntryAndRemoveDropsFile) {
  const auto dir = testing_util::TempDir("vl_catalogue_readd");
  ModelCatalogue catalogue(dir);
  catalogue.Add("a", testing::MakeRandomModel(5, 1, 1));
  catalogue.Add("a", testing::MakeRandomModel(9, 1, 1));
  ASSERT_EQ(catalogue.entries().size(), 1u);
  EXPECT_EQ(catalogue.entries()[0].points, 9);
  const std::filesystem::path outside = dir / "elsewhere" / "b model.vlm";
  std::filesystem::create_directories(outside.parent_path());
  SaveModel(outside, testing::MakeRandomModel(4, 2, 2));
  EXPECT_EQ(catalogue.AddFile(outside, "b").descriptors, 8);
  EXPECT_TRUE(std::filesystem::exists(dir / "b.vlm"));
  EXPECT_TRUE(catalogue.Remove("a"));
  EXPECT_FALSE(catalogue.Remove("a"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.vlm"));
  EXPECT_TRUE(std::filesystem::exists(outside));  // A copy was indexed.
  ASSERT_EQ(ModelCatalogue(dir).entries().size(), 1u);
  EXPECT_EQ(ModelCatalogue(dir).entries()[0].name, "b");
  std::filesystem::remove_all(dir);
}

TEST(CatalogueTest, BadModelFileIsRefused) {
  const auto dir = testing_util::TempDir("vl_catalogue_badmodel");
  WriteFileAtomic(dir / "junk.vlm", "VLMODEL but not really");
  ModelCatalogue catalogue(dir / "cat");
  EXPECT_THROW(catalogue.AddFile(dir / "junk.vlm", "junk"), FileError);
  EXPECT_THROW(catalogue.AddFile(dir / "missing.vlm", "missing"), FileError);
  EXPECT_TRUE(catalogue.entries().empty());
  EXPECT_FALSE(std::filesystem::exists(dir / "cat" / "catalogue.csv"));
  std::filesystem::remove_all(dir);
}

// `text` with its first `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from,
                     const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(CatalogueTest, CorruptIndexIsAFileErrorAndStaysUntouched) {
  const auto dir = testing_util::TempDir("vl_catalogue_corrupt");
  const std::filesystem::path index = dir / "catalogue.csv";
  const std::filesystem::path model = dir / "elsewhere.vlm";
  SaveModel(model, testing::MakeRandomModel(4, 1, 4));
  ModelCatalogue(dir).Add("m", StreetModel(kChicago, 20.0, 4));
  const std::string good = ReadFile(index);
  const std::string row = good.substr(good.find("\nm,") + 1);
  ASSERT_NO_THROW(ModelCatalogue{dir});
  for (const std::string& text :
       {std::string("not an index"), Replaced(good, "version 2", "version 1"),
        Replaced(good, "name,file", "name,path"), good + row,
        good.substr(0, good.size() - 30) + "\n",
        Replaced(good, "m,m.vlm,", "m,m.vlm,many,"),
        Replaced(good, "m,m.vlm,", "../m,m.vlm,"),
        Replaced(good, "m,m.vlm,", "\"m,m.vlm,"), good + "x,x.vlm,1,2\n"}) {
    WriteFileAtomic(index, text);
    try {
      ModelCatalogue{dir};
      ADD_FAILURE() << "accepted: " << text;
    } catch (const FileError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(index.string() + ": ", 0), 0u) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  // A writer that read the catalogue before it was corrupted re-reads the
  // index under its lock, fails, and writes nothing.
  WriteFileAtomic(index, good);
  ModelCatalogue writer(dir);
  const std::string corrupt = good.substr(0, good.size() - 10);
  WriteFileAtomic(index, corrupt);
  EXPECT_THROW(writer.AddFile(model, "added"), FileError);
  EXPECT_THROW(writer.Add("added", testing::MakeRandomModel(4, 1, 4)),
               FileError);
  EXPECT_THROW(writer.Remove("m"), FileError);
  EXPECT_EQ(ReadFile(index), corrupt);
  EXPECT_FALSE(std::filesystem::exists(dir / "added.vlm"));
  EXPECT_TRUE(std::filesystem::exists(dir / "m.vlm"));
  std::filesystem::remove_all(dir);
}

// Two processes adding at once: every model of both is indexed (without the
// lock, read-modify-write of the index loses updates).
TEST(CatalogueTest, TwoConcurrentWritersLoseNothing) {
  const auto dir = testing_util::TempDir("vl_catalogue_concurrent");
  SaveModel(dir / "source.vlm", testing::MakeRandomModel(50, 1, 7));
  const std::filesystem::path catalogue_dir = dir / "cat";
  constexpr int kPerWriter = 25;
  std::vector<pid_t> children;
  for (int writer = 0; writer < 2; ++writer) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int status = 0;
      try {
        for (int i = 0; i < kPerWriter; ++i) {
          ModelCatalogue(catalogue_dir)
              .AddFile(dir / "source.vlm",
                       "w" + std::to_string(writer) + "_" + std::to_string(i));
        }
      } catch (...) {
        status = 1;
      }
      ::_exit(status);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const ModelCatalogue catalogue(catalogue_dir);
  EXPECT_EQ(catalogue.entries().size(), 2u * kPerWriter);
  for (int writer = 0; writer < 2; ++writer) {
    for (int i = 0; i < kPerWriter; ++i) {
      EXPECT_TRUE(catalogue
                      .FindByName("w" + std::to_string(writer) + "_" +
                                  std::to_string(i))
                      .has_value());
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(PlyTest, WritesHeaderAndWorldPoints) {
  const auto dir = testing_util::TempDir("vl_catalogue_ply");
  const Model m = testing::MakeRandomModel(4, 1, 5);
  WritePly(dir / "m.ply", m, true);
  const std::string bytes = ReadFile(dir / "m.ply");
  const std::size_t end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex 4"), std::string::npos);
  EXPECT_NE(header.find("element camera 1"), std::string::npos);
  const std::size_t body = end + 11;
  ASSERT_EQ(bytes.size() - body, 4u * 28 + 1u * 28);
  double xyz[3];
  std::memcpy(xyz, bytes.data() + body, 24);
  const Eigen::Vector3d p = m.WorldPoint(0);
  EXPECT_DOUBLE_EQ(xyz[0], p.x());
  EXPECT_DOUBLE_EQ(xyz[2], p.z());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vl
