// `layerlens mri` through the executable: bad inputs exit 2 with a clear message; a phantom
// head produces every output on the input's grid.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "mri/grid.hpp"
#include "mri/input_check.hpp"
#include "mri/outputs.hpp"
#include "phantom.hpp"
#include "support/run_cli.hpp"

using namespace ll;

namespace {
std::filesystem::path writeFloat(const std::filesystem::path& dir, const std::string& name, Dims d,
                                 const std::function<float(std::int64_t)>& f) {
  Volume v(d, VoxelType::Float32, Mat4::scale({2, 2, 2}));
  for (std::int64_t n = 0; n < v.voxelCount(); ++n) v.dataAs<float>()[n] = f(n);
  auto p = dir / name;
  io::writeVolume(v, p);
  return p;
}
}  // namespace

TEST(MriCli, BadInputsExit2) {
  const auto dir = test::scratchDir();
  struct Case { std::string name; Dims d; std::function<float(std::int64_t)> f; std::string expect; };
  const std::vector<Case> cases{
      {"flat.nii.gz", {64, 64, 1}, [](std::int64_t n) { return float(n % 7); }, "3-D"},
      {"tiny.nii.gz", {10, 10, 10}, [](std::int64_t n) { return float(n % 7); }, "16 voxels"},
      {"zeros.nii.gz", {20, 20, 20}, [](std::int64_t) { return 0.f; }, "all zeros"},
      {"constant.nii.gz", {20, 20, 20}, [](std::int64_t) { return 5.f; }, "constant"},
  };
  for (const auto& c : cases) {
    auto p = writeFloat(dir, c.name, c.d, c.f);
    auto r = test::runCli("mri " + p.string() + " -o " + (dir / ("out_" + c.name)).string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.name << ": " << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / ("out_" + c.name) / "layers.nii.gz")) << c.name;
  }
  auto missing = test::runCli("mri " + (dir / "nope.nii.gz").string() + " -o " + (dir / "o").string());
  EXPECT_EQ(missing.code, 2) << missing.out;
  auto badF = test::runCli("mri " + (dir / "tiny.nii.gz").string() + " -f 1.5 -o " + (dir / "o").string());
  EXPECT_EQ(badF.code, 2) << badF.out;
}

// NaN through a NIfTI file did not survive the io write/read round trip here, so the check
// is exercised directly on a Volume.
TEST(MriCli, NanInputIsRejected) {
  Volume v(Dims{20, 20, 20}, VoxelType::Float32, Mat4::identity());
  for (std::int64_t n = 0; n < v.voxelCount(); ++n) v.dataAs<float>()[n] = float(n % 9);
  v.dataAs<float>()[77] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(mri::checkMriInput(v, "nan.nii.gz", {}), InputError);
}

TEST(MriCli, CtRangeWarns) {
  Volume ct(Dims{20, 20, 20}, VoxelType::Int16, Mat4::identity());
  for (std::int64_t n = 0; n < ct.voxelCount(); ++n) ct.dataAs<std::int16_t>()[n] = std::int16_t(n % 2 ? -1024 : 1200);
  std::string warned;
  Sinks s;
  s.log = [&](LogLevel l, std::string_view m) { if (l == LogLevel::Warn) warned += m; };
  mri::checkMriInput(ct, "ct.nii.gz", s);
  EXPECT_NE(warned.find("Hounsfield"), std::string::npos);
}

TEST(MriCli, PhantomWritesEveryOutput) {
  const auto dir = test::scratchDir();
  test::Phantom ph = test::makePhantom({});
  Volume in(ph.image.dims, VoxelType::Int16, Mat4::scale(ph.image.spacing) * Mat4::translation({-36, -40, -36}));
  for (std::int64_t n = 0; n < in.voxelCount(); ++n) in.dataAs<std::int16_t>()[n] = std::int16_t(std::lround(ph.image[n]));
  io::writeVolume(in, dir / "t1.nii.gz");
  auto r = test::runCli("mri " + (dir / "t1.nii.gz").string() + " -o " + (dir / "out").string() + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("brain extraction"), std::string::npos);  // progress per stage
  for (const char* f : {"brain_mask.nii.gz", "brain.nii.gz", "seg.nii.gz", "pve_csf.nii.gz", "pve_gm.nii.gz",
                        "pve_wm.nii.gz", "biascorr.nii.gz", "layers.nii.gz", "layers.json", "qc.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  Volume layers = io::readVolume(dir / "out" / "layers.nii.gz");
  EXPECT_EQ(layers.dims(), in.dims());
  EXPECT_EQ(layers.type(), VoxelType::UInt16);
  EXPECT_NEAR(layers.worldFromVoxel().m[0][3], in.worldFromVoxel().m[0][3], 1e-3);
  EXPECT_LE(layers.valueRange().max, 4095.0);
  std::ifstream js(dir / "out" / "layers.json");
  auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["bands"].size(), 3u);
  EXPECT_EQ(j["bands"][0]["name"], "csf");
  EXPECT_EQ(j["bands"][1]["range"][0], 1900);
  EXPECT_EQ(j["bands"][2]["range"][1], 4095);
  EXPECT_EQ(j["tf_preset"], "mri-layers");
  // What mri::layersJson writes, mri::findLayersJson reads back (the folder and the file).
  const auto info = mri::findLayersJson(dir / "out");
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->volume, dir / "out" / "layers.nii.gz");
  EXPECT_EQ(info->labels, dir / "out" / "seg.nii.gz");
  ASSERT_EQ(info->bands.bands.size(), 3u);
  EXPECT_EQ(info->bands.bands[1].lo, 1900);
  EXPECT_EQ(info->bands.bands[2].hi, 4095);
  EXPECT_TRUE(mri::findLayersJson(dir / "out" / "layers.nii.gz").has_value());
}
