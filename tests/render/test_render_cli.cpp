// `layerlens render` / `layerlens bench` through the binary: sizes, turntables, --json, and bad
// options refused with exit 2 before anything is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "io/png.hpp"
#include "support/run_cli.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {
const char* kCt = "mri/HeadMRVolume.mhd";  // small (48x62x42)
}

TEST(RenderCli, SquareSizeTurntableAndBenchJson) {
  const fs::path ct = test::dataPath(kCt);
  LL_REQUIRE_DATA(ct);
  const fs::path out = test::scratchDir();
  auto r = test::runCli("-q render " + ct.string() + " --size 48 -o " + (out / "one.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  Image one = io::readPng(out / "one.png");
  EXPECT_EQ(one.width(), 48);
  EXPECT_EQ(one.height(), 48);
  r = test::runCli("-q render " + ct.string() + " --size 40x32 --frames 3 --preintegrated -o " + (out / "t").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"frame_0000.png", "frame_0001.png", "frame_0002.png"}) {
    ASSERT_TRUE(fs::exists(out / "t" / f)) << f;
    Image i = io::readPng(out / "t" / f);
    EXPECT_EQ(i.width(), 40);
    EXPECT_EQ(i.height(), 32);
  }
  r = test::runCli("-q bench " + ct.string() + " --size 32 --frames 2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* k : {"\"median_ms\"", "\"min_ms\"", "\"max_ms\"", "\"fps\""})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << " in " << r.out;
}

TEST(RenderCli, BadOptionsExitTwoAndWriteNothing) {
  const fs::path ct = test::dataPath(kCt);
  LL_REQUIRE_DATA(ct);
  const fs::path out = test::scratchDir();
  const fs::path png = out / "never.png";
  for (auto [opts, field] : {std::pair{"--size 0x3", "--size"}, std::pair{"--size 12y12", "--size"},
                             std::pair{"--view front-left", "--view"}, std::pair{"--tf no-such-preset", "no-such-preset"},
                             std::pair{"--step -1", "--step"}}) {
    auto r = test::runCli("render " + ct.string() + " " + opts + " -o " + png.string());
    EXPECT_EQ(r.code, 2) << opts << ": " << r.out;
    EXPECT_NE(r.out.find(field), std::string::npos) << opts << ": " << r.out;
    EXPECT_FALSE(fs::exists(png)) << opts;
  }
  auto r = test::runCli("render /nonexistent/head.nii.gz -o " + png.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(png));
}
