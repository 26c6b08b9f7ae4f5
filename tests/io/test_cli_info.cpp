// `layerlens info --json` and `layerlens convert`.
#include <gtest/gtest.h>

#include <cstring>

#include <nlohmann/json.hpp>
#include <sstream>

#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;

TEST(CliInfo, JsonOneObjectPerInputWithDocumentedKeys) {
  const auto a = test::dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
  const auto b = test::dataPath("ct/vtk_headsq_64x64x93_int16le.raw");
  LL_REQUIRE_DATA(a);
  LL_REQUIRE_DATA(b);
  const auto r = test::runCli("info --json " + a.string() + " " + test::dataPath("mri/HeadMRVolume.mhd").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<nlohmann::json> objs;
  while (std::getline(lines, line)) objs.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(objs.size(), 2u);
  const auto& j = objs[0];
  for (const char* k : {"path", "format", "dims", "type", "stored_as", "spacing", "orientation", "world_from_voxel",
                        "world_bounds", "value_range", "rescale", "meta"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["format"], "nifti1");
  EXPECT_EQ(j["dims"], nlohmann::json({181, 217, 181}));
  EXPECT_EQ(j["type"], "uint8");
  EXPECT_EQ(j["orientation"], "RAS");
  EXPECT_EQ(j["spacing"], nlohmann::json({1.0, 1.0, 1.0}));
  EXPECT_EQ(j["value_range"][1], 254.0);
  EXPECT_DOUBLE_EQ(j["world_bounds"]["min"][0].get<double>(), -90.5);
  EXPECT_EQ(objs[1]["format"], "metaimage");
  const auto raw = test::runCli("info --json " + b.string() + " --raw-dims 64,64,93 --raw-type int16 --raw-spacing 3.2,3.2,1.5");
  ASSERT_EQ(raw.code, 0) << raw.out;
  const auto jr = nlohmann::json::parse(raw.out);
  EXPECT_EQ(jr["dims"], nlohmann::json({64, 64, 93}));
  EXPECT_EQ(jr["spacing"], nlohmann::json({3.2, 3.2, 1.5}));
}

TEST(CliInfo, TextOutputNamesEveryFact) {
  const auto a = test::dataPath("groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz");
  LL_REQUIRE_DATA(a);
  const auto r = test::runCli("info " + a.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* s : {"format       nifti1", "91 x 109 x 91", "int16", "2 x 2 x 2 mm", "LAS", "0 .. 9968"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(CliConvert, KeepsGeometryAndValues) {
  const auto src = test::dataPath("mri/stroke_flair_brain_gzip_oblique.nrrd");
  LL_REQUIRE_DATA(src);
  const auto dir = test::scratchDir();
  for (const char* out : {"flair.nii.gz", "flair.raw"}) {
    const auto r = test::runCli("convert " + src.string() + " " + (dir / out).string());
    ASSERT_EQ(r.code, 0) << r.out;
    Volume a = io::readVolume(src), b = io::readVolume(dir / out);
    ASSERT_EQ(a.dims(), b.dims()) << out;
    EXPECT_EQ(a.type(), b.type()) << out;
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0) << out;
    EXPECT_LT(test::maxAffineDiff(a.worldFromVoxel(), b.worldFromVoxel()), 1e-4) << out;
  }
}

TEST(CliConvert, RefusesUnknownOutputAndLeavesNothing) {
  const auto src = test::dataPath("mri/HeadMRVolume.mhd");
  LL_REQUIRE_DATA(src);
  const auto dir = test::scratchDir();
  const auto r = test::runCli("convert " + src.string() + " " + (dir / "x.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}
