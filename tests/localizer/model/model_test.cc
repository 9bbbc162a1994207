#include "localizer/model/model.h"

#include <cstring>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "tests/localizer/base/temp_dir.h"
#include "tests/localizer/model/test_util.h"

namespace vl {
namespace {

std::string ErrorOf(const std::string& bytes) {
  try {
    ParseModel(bytes, "m.vlm");
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

TEST(Crc32Test, MatchesKnownValue) {
  // The standard check value of CRC-32/IEEE.
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
}

TEST(ModelTest, RoundTripsEveryField) {
  const Model m = testing::MakeRandomModel(50, 3, 1);
  const auto dir = testing_util::TempDir("vl_model_roundtrip");
  SaveModel(dir / "m.vlm", m);
  const Model r = LoadModel(dir / "m.vlm");
  EXPECT_EQ(r.camera.model, Camera::Model::kOpenCV);
  EXPECT_EQ(r.camera.width, 640);
  EXPECT_DOUBLE_EQ(r.camera.k1, -0.1);
  EXPECT_DOUBLE_EQ(r.camera.k4, 0.02);
  EXPECT_EQ(r.camera.source, "self-calibration");
  EXPECT_DOUBLE_EQ(r.camera.rms_px, 0.4);
  ASSERT_EQ(r.points.size(), m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    EXPECT_EQ(r.points[i], m.points[i]);
    EXPECT_EQ(r.observations[i], m.observations[i]);
  }
  EXPECT_EQ(r.descriptors, m.descriptors);
  EXPECT_EQ(r.descriptor_point, m.descriptor_point);
  EXPECT_DOUBLE_EQ(r.world_from_model.scale, 2.5);
  EXPECT_TRUE(
      r.world_from_model.rotation.isApprox(m.world_from_model.rotation));
  EXPECT_EQ(r.world_from_model.translation, m.world_from_model.translation);
  ASSERT_TRUE(r.geo_origin.has_value());
  EXPECT_DOUBLE_EQ(r.geo_origin->lat, 41.8708);
  ASSERT_EQ(r.locations.size(), 1u);
  EXPECT_EQ(r.locations[0].name, "entrance");
  EXPECT_EQ(r.locations[0].id, 7);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].frame_index, 10);
  EXPECT_EQ(r.frames[0].cam_from_model.translation, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(r.provenance.settings_json, m.provenance.settings_json);
  EXPECT_EQ(r.provenance.tool_version, "vl-build test");
  std::filesystem::remove_all(dir);
}

TEST(ModelTest, FileSizeMatchesStorageArithmetic) {
  const Model a = testing::MakeRandomModel(10, 2, 2);
  const Model b = testing::MakeRandomModel(30, 4, 2);
  const std::size_t size_a = SerializeModel(a).size();
  const std::size_t size_b = SerializeModel(b).size();
  EXPECT_EQ(size_b - size_a,
            20 * kModelBytesPerPoint + 100 * kModelBytesPerDescriptor);
}

TEST(ModelTest, RejectsWrongMagic) {
  std::string bytes = SerializeModel(testing::MakeRandomModel(5, 1, 3));
  bytes[0] = 'X';
  EXPECT_NE(ErrorOf(bytes).find("wrong magic"), std::string::npos)
      << ErrorOf(bytes);
  EXPECT_NE(ErrorOf("").find("wrong magic"), std::string::npos);
}

TEST(ModelTest, RejectsWrongVersion) {
  std::string bytes = SerializeModel(testing::MakeRandomModel(5, 1, 3));
  bytes[8] = 4;
  EXPECT_NE(ErrorOf(bytes).find("unsupported model version 4"),
            std::string::npos)
      << ErrorOf(bytes);
}

// An older version's file, as vl-build wrote it then: the current bytes
// without the camera fields that version lacks (version 1: the rational
// terms, source, RMS and rolling shutter; version 2: the rolling shutter).
std::string AsVersion(const Model& m, uint32_t version) {
  const std::string now = SerializeModel(m);
  const std::size_t camera_start = kModelHeaderBytes + 12;  // model, w, h.
  const std::size_t v1_params = 9 * 8,
                    v2_fields = 3 * 8 + 8 + m.camera.source.size() + 8,
                    v3_fields = 8 + 4;
  const std::size_t kept = version == 1 ? v1_params : v1_params + v2_fields;
  const std::size_t dropped = version == 1 ? v2_fields + v3_fields : v3_fields;
  std::string payload = now.substr(kModelHeaderBytes, 12 + kept) +
                        now.substr(camera_start + kept + dropped);
  std::string bytes = now.substr(0, kModelHeaderBytes);
  const uint64_t size = payload.size();
  const uint32_t crc = Crc32(payload.data(), payload.size());
  std::memcpy(bytes.data() + 8, &version, 4);
  std::memcpy(bytes.data() + 16, &size, 8);
  std::memcpy(bytes.data() + 24, &crc, 4);
  return bytes + payload;
}

TEST(ModelTest, ReadsVersion1Files) {
  Model m = testing::MakeRandomModel(20, 2, 4);
  m.camera.k2 = 0.01;
  m.camera.k3 = 0.003;
  m.camera.readout_s = 0.02;
  const Model r = ParseModel(AsVersion(m, 1), "old.vlm");
  EXPECT_EQ(r.camera.model, Camera::Model::kOpenCV);
  EXPECT_DOUBLE_EQ(r.camera.fx, 500.0);
  EXPECT_DOUBLE_EQ(r.camera.k1, -0.1);
  EXPECT_DOUBLE_EQ(r.camera.k3, 0.003);
  // Fields version 1 does not have come back at their defaults.
  EXPECT_EQ(r.camera.k4, 0.0);
  EXPECT_EQ(r.camera.source, "");
  EXPECT_EQ(r.camera.rms_px, 0.0);
  EXPECT_EQ(r.camera.readout_s, 0.0);
  EXPECT_EQ(r.points, m.points);
  EXPECT_EQ(r.descriptors, m.descriptors);
  EXPECT_EQ(r.provenance.settings_json, m.provenance.settings_json);
}

// Version 3 keeps the camera's rolling shutter; version 2 files read as a
// global shutter.
TEST(ModelTest, KeepsTheRollingShutterAndReadsVersion2Files) {
  Model m = testing::MakeRandomModel(20, 2, 5);
  m.camera.readout_s = 0.025;
  m.camera.readout = Camera::Readout::kLeftToRight;
  const Model r = ParseModel(SerializeModel(m), "now.vlm");
  EXPECT_DOUBLE_EQ(r.camera.readout_s, 0.025);
  EXPECT_EQ(r.camera.readout, Camera::Readout::kLeftToRight);
  const Model old = ParseModel(AsVersion(m, 2), "v2.vlm");
  EXPECT_EQ(old.camera.readout_s, 0.0);
  EXPECT_EQ(old.camera.readout, Camera::Readout::kTopToBottom);
  EXPECT_EQ(old.camera.source, m.camera.source);
  EXPECT_DOUBLE_EQ(old.camera.rms_px, m.camera.rms_px);
  EXPECT_EQ(old.points, m.points);
  EXPECT_EQ(old.frames.size(), m.frames.size());
}

TEST(ModelTest, KeepsAFisheyeCamera) {
  Model m = testing::MakeRandomModel(5, 1, 7);
  m.camera.model = Camera::Model::kFisheye;
  m.camera.k1 = 0.05;
  m.camera.k2 = -0.01;
  m.camera.k3 = 0.002;
  m.camera.k4 = -0.0004;
  const Model r = ParseModel(SerializeModel(m), "fisheye.vlm");
  EXPECT_EQ(r.camera.model, Camera::Model::kFisheye);
  EXPECT_EQ(r.camera.DistortionCoefficients(),
            m.camera.DistortionCoefficients());
}

TEST(ModelTest, RejectsTruncated) {
  const std::string bytes = SerializeModel(testing::MakeRandomModel(5, 1, 3));
  for (std::size_t len :
       {std::size_t{10}, std::size_t{27}, bytes.size() - 1, bytes.size() / 2}) {
    const std::string error = ErrorOf(bytes.substr(0, len));
    EXPECT_NE(error.find("truncated"), std::string::npos)
        << len << ": " << error;
    EXPECT_NE(error.find("m.vlm"), std::string::npos);
  }
}

TEST(ModelTest, RejectsBitFlipsWithChecksum) {
  const std::string bytes = SerializeModel(testing::MakeRandomModel(5, 1, 3));
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    std::string flipped = bytes;
    const std::size_t pos =
        kModelHeaderBytes + std::uniform_int_distribution<std::size_t>(
                                0, bytes.size() - kModelHeaderBytes - 1)(rng);
    flipped[pos] ^= static_cast<char>(1 << (trial % 8));
    EXPECT_NE(ErrorOf(flipped).find("checksum"), std::string::npos) << pos;
  }
}

TEST(ModelTest, RejectsMissingFileNamingIt) {
  try {
    LoadModel("/nonexistent/dir/x.vlm");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.vlm"),
              std::string::npos);
  }
}

TEST(ModelTest, RejectsInconsistentModelOnSave) {
  Model m = testing::MakeRandomModel(5, 1, 3);
  m.descriptor_point[0] = 99;
  EXPECT_THROW(SerializeModel(m), ConfigError);
  m = testing::MakeRandomModel(5, 1, 3);
  m.observations.pop_back();
  EXPECT_THROW(SerializeModel(m), ConfigError);
}

TEST(ModelTest, FailedSaveLeavesNoFile) {
  Model m = testing::MakeRandomModel(5, 1, 3);
  m.descriptor_point[0] = 99;
  const auto dir = testing_util::TempDir("vl_model_failed");
  EXPECT_THROW(SaveModel(dir / "m.vlm", m), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(dir / "m.vlm"));
  EXPECT_THROW(
      SaveModel("/proc/no/such/dir/m.vlm", testing::MakeRandomModel(5, 1, 3)),
      FileError);
  std::filesystem::remove_all(dir);
}

// The checks the fuzzer exercises, in every build: random, truncated and
// bit-flipped buffers, including ones with a valid checksum, must throw
// FileError (never crash, never another exception).
TEST(ModelFuzzTest, GarbageIsRejectedCleanly) {
  const std::string good = SerializeModel(testing::MakeRandomModel(20, 2, 5));
  std::mt19937 rng(6);
  auto reseal = [](std::string bytes) {
    // Rewrite the header's size and checksum so that the payload parser runs.
    if (bytes.size() < kModelHeaderBytes) return bytes;
    const uint64_t size = bytes.size() - kModelHeaderBytes;
    std::memcpy(bytes.data() + 16, &size, 8);
    const uint32_t crc = Crc32(bytes.data() + kModelHeaderBytes, size);
    std::memcpy(bytes.data() + 24, &crc, 4);
    return bytes;
  };
  int rejected = 0, accepted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bytes = good;
    const int mode = trial % 4;
    if (mode == 0) {
      bytes.resize(
          std::uniform_int_distribution<std::size_t>(0, good.size())(rng));
    } else if (mode == 1) {
      for (int k = 0; k < 4; ++k) {
        bytes[std::uniform_int_distribution<std::size_t>(
            0, bytes.size() - 1)(rng)] ^=
            static_cast<char>(std::uniform_int_distribution<int>(1, 255)(rng));
      }
    } else if (mode == 2) {
      bytes.resize(std::uniform_int_distribution<std::size_t>(
          kModelHeaderBytes, good.size())(rng));
      for (int k = 0; k < 2; ++k) {
        bytes[std::uniform_int_distribution<std::size_t>(
            kModelHeaderBytes, bytes.size() - 1)(rng)] ^=
            static_cast<char>(std::uniform_int_distribution<int>(1, 255)(rng));
      }
      bytes = reseal(bytes);
    } else {
      bytes.assign(std::uniform_int_distribution<std::size_t>(0, 600)(rng),
                   '\0');
      for (char& c : bytes) c = static_cast<char>(rng());
      if (bytes.size() >= 12) {
        std::memcpy(bytes.data(), "VLMODEL\0", 8);
        const uint32_t v = kModelVersion;
        std::memcpy(bytes.data() + 8, &v, 4);
      }
      bytes = reseal(bytes);
    }
    try {
      const Model m = ParseModel(bytes, "fuzz.vlm");
      EXPECT_NO_THROW(m.CheckConsistent());
      ++accepted;
    } catch (const FileError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 1500);
}

}  // namespace
}  // namespace vl
