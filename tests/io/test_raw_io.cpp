// RAW: sidecar parsing, command-line geometry, headsq, per-slice folder.
#include <gtest/gtest.h>

#include <cstring>

#include "core/error.hpp"
#include "io/raw_sidecar.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;

TEST(RawSidecar, ParsesEveryField) {
  const auto sc = io::parseRawSidecar(R"({"dims": [4, 3, 2], "type": "uint16", "endianness": "big",
      "spacing": [0.5, 0.5, 2], "header_bytes": 16, "rescale": {"slope": 2, "intercept": -3},
      "affine": [[-0.5, 0, 0, 10], [0, 0.5, 0, 20], [0, 0, 2, 30], [0, 0, 0, 1]]})", "s.json");
  EXPECT_EQ(sc.geometry.dims, (Dims{4, 3, 2}));
  EXPECT_EQ(sc.geometry.type, VoxelType::UInt16);
  EXPECT_TRUE(sc.geometry.bigEndian);
  EXPECT_EQ(sc.geometry.headerBytes, 16u);
  ASSERT_TRUE(sc.geometry.worldFromVoxel.has_value());
  EXPECT_EQ(sc.geometry.worldFromVoxel->m[0][0], -0.5);
  EXPECT_EQ(sc.geometry.worldFromVoxel->m[2][3], 30.0);
  EXPECT_EQ(sc.slope, 2.0);
  EXPECT_EQ(sc.intercept, -3.0);
}

TEST(RawSidecar, RejectsBadFieldsNamingThem) {
  struct Case { const char* json; const char* field; };
  for (const Case& c : {Case{R"({"type": "int16"})", "dims"},
                        Case{R"({"dims": [1, 2], "type": "int16"})", "dims"},
                        Case{R"({"dims": [1, 2, 0], "type": "int16"})", "dims"},
                        Case{R"({"dims": [1, 2, 3], "type": "complex"})", "type"},
                        Case{R"({"dims": [1, 2, 3], "type": "int16", "spacing": [1, 0, 1]})", "spacing"},
                        Case{R"({"dims": [1, 2, 3], "type": "int16", "spacing": [1, -1, 1]})", "spacing"},
                        Case{R"({"dims": [1, 2, 3], "type": "int16", "endianness": "middle"})", "endianness"},
                        Case{R"({"dims": [1, 2, 3], "type": "int16", "affine": [[0,0,0,0],[0,0,0,0],[0,0,0,0]]})", "affine"},
                        Case{R"({"dims": [1, 2, 3], "type": "int16", "spacing": [2, 2, 2], "affine": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]})", "spacing"},
                        Case{R"([1, 2, 3])", "json"}, Case{R"({"dims": )", "json"}}) {
    try {
      io::parseRawSidecar(c.json, "bad.json");
      ADD_FAILURE() << "accepted " << c.json;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << c.json << " -> " << e.what();
      EXPECT_EQ(e.file(), "bad.json");
    }
  }
}

TEST(RawIo, BigEndianWithHeaderAndSidecar) {
  const auto dir = test::scratchDir();
  std::string bytes(10, 'H');
  for (int i = 0; i < 8; ++i) {
    const std::uint16_t v = std::uint16_t(1000 + i);
    bytes.push_back(char(v >> 8));
    bytes.push_back(char(v & 0xff));
  }
  test::writeText(dir / "b.raw", bytes);
  test::writeText(dir / "b.raw.json",
                  R"({"dims": [2, 2, 2], "type": "uint16", "endianness": "big", "spacing": [1, 2, 3], "header_bytes": 10})");
  Volume v = io::readVolume(dir / "b.raw");
  EXPECT_EQ(v.type(), VoxelType::UInt16);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(v.storedAt(i), 1000 + i);
  EXPECT_EQ(v.spacing().z, 3.0);
  EXPECT_EQ(v.orientationCode(), "RAS");
}

TEST(RawIo, HeadsqFromCommandLineGeometry) {
  const auto p = test::dataPath("ct/vtk_headsq_64x64x93_int16le.raw");
  LL_REQUIRE_DATA(p);
  io::ReadOptions opt;
  opt.raw = io::parseRawGeometry("64,64,93", "int16", "3.2,3.2,1.5", false, 0);
  Volume v = io::readVolume(p, opt);
  EXPECT_EQ(v.dims(), (Dims{64, 64, 93}));
  EXPECT_EQ(v.type(), VoxelType::Int16);
  EXPECT_NEAR(v.spacing().x, 3.2, 1e-12);
  EXPECT_NEAR(v.spacing().z, 1.5, 1e-12);
  const ValueRange r = v.valueRange();
  EXPECT_EQ(r.min, 0);
  EXPECT_EQ(r.max, 3926);  // SOURCES.md: range 0 ... 3926
  // The per-slice folder is the same volume.
  const auto folder = test::dataPath("ct/vtk_headsq_quarter_slices");
  LL_REQUIRE_DATA(folder);
  Volume s = io::readVolume(folder, opt);
  ASSERT_EQ(s.dims(), v.dims());
  EXPECT_EQ(std::memcmp(s.data(), v.data(), v.byteSize()), 0);
  EXPECT_EQ(s.meta().at("format"), "raw-slices");
}

TEST(RawIo, CommandLineGeometryRejectsBadText) {
  EXPECT_THROW(io::parseRawGeometry("64,64", "int16", "1,1,1", false, 0), InputError);
  EXPECT_THROW(io::parseRawGeometry("64,64,x", "int16", "1,1,1", false, 0), InputError);
  EXPECT_THROW(io::parseRawGeometry("64,64,93", "int12", "1,1,1", false, 0), InputError);
  EXPECT_THROW(io::parseRawGeometry("64,64,93", "int16", "1,nan,1", false, 0), InputError);
  EXPECT_THROW(io::parseRawGeometry("64,64,93", "int16", "1,0,1", false, 0), InputError);
  EXPECT_THROW(io::parseRawGeometry("64,64,0", "int16", "1,1,1", false, 0), InputError);
}
