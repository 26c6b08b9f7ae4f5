// InVesalius .inv3: synthetic archives (made with tar) and the installed Cranium sample.
#include <gtest/gtest.h>

#include <cstring>

#include <cstdlib>

#include "core/error.hpp"
#include "io/inv3.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;

namespace {

std::string mainPlist(const std::string& shape, const std::string& dtype = "int16") {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE plist PUBLIC "-//Apple Computer//DTD PLIST 1.0//EN" "http://www.apple.com/DTDs/PropertyList-1.0.dtd">
<plist version="1.0"><dict>
  <key>matrix</key><dict><key>dtype</key><string>)" + dtype + R"(</string>
    <key>filename</key><string>matrix.dat</string>
    <key>shape</key><array>)" + shape + R"(</array></dict>
  <key>modality</key><string>CT</string>
  <key>spacing</key><array><real>0.5</real><real>0.75</real><real>2.0</real></array>
</dict></plist>
)";
}

std::filesystem::path makeInv3(const std::filesystem::path& dir, const std::string& plist, const std::string& matrix) {
  const auto sub = dir / "tmpabc";
  std::filesystem::create_directories(sub);
  test::writeText(sub / "main.plist", plist);
  test::writeText(sub / "matrix.dat", matrix);
  const auto out = dir / "p.inv3";
  const std::string cmd = "tar -C '" + dir.string() + "' -czf '" + out.string() + "' tmpabc";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return out;
}

}  // namespace

TEST(Inv3, SyntheticProjectReadsWithCentredLasGeometry) {
  const auto dir = test::scratchDir();
  std::string m;
  for (int i = 0; i < 2 * 3 * 4; ++i) {
    const std::int16_t v = std::int16_t(i * 10 - 50);
    m.append(reinterpret_cast<const char*>(&v), 2);
  }
  const auto p = makeInv3(dir, mainPlist("<integer>2</integer><integer>3</integer><integer>4</integer>"), m);
  Volume v = io::readVolume(p);
  EXPECT_EQ(v.dims(), (Dims{4, 3, 2}));  // shape is (z, y, x)
  EXPECT_EQ(v.type(), VoxelType::Int16);
  EXPECT_EQ(v.orientationCode(), "LAS");
  EXPECT_NEAR(v.spacing().x, 0.5, 1e-12);
  EXPECT_NEAR(v.spacing().y, 0.75, 1e-12);
  EXPECT_NEAR(v.spacing().z, 2.0, 1e-12);
  const Vec3 c = v.worldFromVoxel().transformPoint({1.5, 1.0, 0.5});  // grid centre
  EXPECT_NEAR(length(c), 0.0, 1e-12);
  EXPECT_EQ(v.storedAt(0), -50);
  EXPECT_EQ(v.storedAt(23), 180);
  EXPECT_EQ(v.meta().at("modality"), "CT");
}

TEST(Inv3, TruncatedMatrixIsRefused) {
  const auto dir = test::scratchDir();
  const auto p = makeInv3(dir, mainPlist("<integer>2</integer><integer>3</integer><integer>4</integer>"), std::string(20, '\0'));
  const std::string w = test::inputErrorOf([&] { io::readVolume(p); }, "matrix.dat");
  EXPECT_NE(w.find("48 bytes"), std::string::npos) << w;
}

TEST(Inv3, BadPlistIsRefused) {
  const auto dir = test::scratchDir();
  const auto p = makeInv3(dir, mainPlist("<integer>2</integer><integer>3</integer>"), std::string(48, '\0'));
  test::inputErrorOf([&] { io::readVolume(p); }, "matrix.shape");
}

TEST(Inv3, InstalledCraniumEqualsItsNiftiTwin) {
  const std::filesystem::path p = "/usr/share/doc/invesalius-examples/examples/Cranium.inv3";
  const auto twin = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(p);
  LL_REQUIRE_DATA(twin);
  Volume a = io::readVolume(p), b = io::readVolume(twin);
  ASSERT_EQ(a.dims(), b.dims());
  ASSERT_EQ(a.type(), b.type());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0);
  EXPECT_LT(test::maxAffineDiff(a.worldFromVoxel(), b.worldFromVoxel()), 1e-4);
  EXPECT_EQ(a.orientationCode(), "LAS");
}
