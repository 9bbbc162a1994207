#include "localizer/model/catalogue.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/model/ply.h"
#include "tests/localizer/model/test_util.h"

namespace vl {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("vl_catalogue_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(CatalogueTest, FindsByNameAndLocation) {
  const auto dir = TempDir("find");
  {
    ModelCatalogue catalogue(dir);
    Model chicago = testing::MakeRandomModel(5, 1, 1);
    chicago.geo_origin = GeoPoint{41.8708, -87.6505, 181.0};
    Model paris = testing::MakeRandomModel(7, 1, 2);
    paris.geo_origin = GeoPoint{48.8584, 2.2945, 35.0};
    Model nowhere = testing::MakeRandomModel(3, 1, 3);
    nowhere.geo_origin.reset();
    catalogue.Add("chicago", chicago);
    catalogue.Add("paris", paris);
    catalogue.Add("nowhere", nowhere);
    EXPECT_THROW(catalogue.Add("../escape", paris), ConfigError);
  }
  const ModelCatalogue catalogue(dir);  // Re-read from catalogue.json.
  ASSERT_EQ(catalogue.entries().size(), 3u);
  const auto paris = catalogue.FindByName("paris");
  ASSERT_TRUE(paris.has_value());
  EXPECT_EQ(paris->points, 7);
  EXPECT_EQ(paris->file, dir / "paris.vlm");
  EXPECT_EQ(LoadModel(paris->file).points.size(), 7u);
  EXPECT_FALSE(catalogue.FindByName("london").has_value());

  // ~111 m north of the Chicago origin.
  double d = 0.0;
  const auto near =
      catalogue.FindNearest(GeoPoint{41.8718, -87.6505, 0.0}, 500.0, &d);
  ASSERT_TRUE(near.has_value());
  EXPECT_EQ(near->name, "chicago");
  EXPECT_NEAR(d, 111.0, 1.0);
  EXPECT_FALSE(catalogue.FindNearest(GeoPoint{41.8718, -87.6505, 0.0}, 50.0)
                   .has_value());
  const auto eiffel = catalogue.FindNearest(GeoPoint{48.85, 2.29, 0.0}, 5000.0);
  ASSERT_TRUE(eiffel.has_value());
  EXPECT_EQ(eiffel->name, "paris");
  std::filesystem::remove_all(dir);
}

TEST(CatalogueTest, ReAddReplacesEntry) {
  const auto dir = TempDir("readd");
  ModelCatalogue catalogue(dir);
  catalogue.Add("a", testing::MakeRandomModel(5, 1, 1));
  catalogue.Add("a", testing::MakeRandomModel(9, 1, 1));
  ASSERT_EQ(catalogue.entries().size(), 1u);
  EXPECT_EQ(catalogue.entries()[0].points, 9);
  std::filesystem::remove_all(dir);
}

TEST(CatalogueTest, MalformedIndexIsAFileError) {
  const auto dir = TempDir("malformed");
  WriteFileAtomic(dir / "catalogue.json", "{\"version\": 1}");
  EXPECT_THROW(ModelCatalogue{dir}, FileError);
  WriteFileAtomic(dir / "catalogue.json", "not json");
  EXPECT_THROW(ModelCatalogue{dir}, FileError);
  std::filesystem::remove_all(dir);
}

TEST(PlyTest, WritesHeaderAndWorldPoints) {
  const auto dir = TempDir("ply");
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
