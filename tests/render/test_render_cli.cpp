// `layerlens render` / `layerlens bench` through the binary: sizes, turntables, --json, and bad
// options refused with exit 2 before anything is written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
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

// --isa and LAYERLENS_ISA reach the renderer, bench --json says which ISA ran and where, and an
// unknown or unsupported ISA is one line and exit 2 before anything is read or written.
TEST(RenderCli, IsaOverrideAndBenchReport) {
  const fs::path ct = test::dataPath(kCt);
  LL_REQUIRE_DATA(ct);
  const std::string exe = test::layerlensExe().string();
  auto bench = [&](const std::string& env, const std::string& args) {
    auto r = test::runShell(env + " " + exe + " -q bench " + ct.string() + " --size 32 --frames 2 --json " + args);
    EXPECT_EQ(r.code, 0) << r.out;
    return nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  };
  nlohmann::json j = bench("LAYERLENS_ISA=scalar", "");
  EXPECT_EQ(j["isa"], "scalar");
  EXPECT_FALSE(j["cpu"].get<std::string>().empty());
  // samples_per_s is the samples of the timed frames over their time.
  const double perFrame = j["samples_per_frame"].get<double>(), meanMs = j["mean_ms"].get<double>();
  EXPECT_GT(perFrame, 0.0);
  EXPECT_NEAR(j["samples_per_s"].get<double>(), perFrame / (meanMs * 1e-3), 1e-6 * perFrame / (meanMs * 1e-3));
  // The volume (48x62x42 uint8: 1 byte a voxel) and the gradient grid a shaded frame builds
  // (4 int16 a voxel), plus bricks and tables (under a few MB).
  const double voxels = 48.0 * 62.0 * 42.0;
  EXPECT_GE(j["renderer_bytes"].get<double>(), voxels * 9.0);
  EXPECT_LT(j["renderer_bytes"].get<double>(), voxels * 9.0 + 4e6);
  EXPECT_EQ(bench("", "--isa scalar")["isa"], "scalar");
  EXPECT_EQ(bench("", "--simd scalar")["isa"], "scalar");             // the older name
  EXPECT_EQ(bench("LAYERLENS_ISA=scalar", "--isa auto")["isa"], "scalar");  // auto defers to the environment
  const std::string best = bench("LAYERLENS_ISA=", "")["isa"];
  EXPECT_TRUE(best == "scalar" || best == "avx2" || best == "avx512") << best;
  if (best != "scalar") {
    EXPECT_EQ(bench("LAYERLENS_ISA=scalar", "--isa " + best)["isa"], best);  // the option wins
  }
  // "packets" says what the timed frames ran: the scalar ISA takes the scalar march; on-the-fly
  // gradients (`--gradients onthefly`) take the packets too.
  EXPECT_FALSE(j["packets"].get<bool>());
  EXPECT_EQ(j["packet_ray_share"].get<double>(), 0.0);
  if (best != "scalar") {
    nlohmann::json p = bench("LAYERLENS_ISA=", "");
    EXPECT_TRUE(p["packets"].get<bool>());
    EXPECT_EQ(p["packet_ray_share"].get<double>(), 1.0);
    nlohmann::json f = bench("LAYERLENS_ISA=", "--gradients onthefly");
    EXPECT_TRUE(f["packets"].get<bool>()) << f.dump();
    EXPECT_EQ(f["packet_ray_share"].get<double>(), 1.0) << f.dump();
  }

  const fs::path out = test::scratchDir();
  auto r = test::runShell("LAYERLENS_ISA=sse2 " + exe + " render " + ct.string() + " -o " + (out / "a.png").string() + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("LAYERLENS_ISA"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(out / "a.png"));
  if (best != "avx512") {  // this CPU or build lacks AVX-512: the real refusal
    r = test::runCli("bench " + ct.string() + " --frames 1 --isa avx512");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("no avx512"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("it runs scalar"), std::string::npos) << r.out;
  }
}

// --clip: planes through the volume's centre (shifted along the normal) cut the picture, bench
// times them (in ray packets where the CPU has them), and a bad plane is one line and exit 2
// before anything is read or written.
TEST(RenderCli, ClipPlanes) {
  const fs::path ct = test::dataPath(kCt);
  LL_REQUIRE_DATA(ct);
  const fs::path out = test::scratchDir();
  auto render = [&](const std::string& args, const fs::path& png) {
    auto r = test::runCli("-q render " + ct.string() + " --size 48 " + args + " -o " + png.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return io::readPng(png);
  };
  const Image whole = render("", out / "whole.png");
  const Image half = render("--clip 0,-1,0", out / "half.png");
  const Image two = render("--clip 0,-1,0 --clip 1,0,0.5,-5", out / "two.png");
  auto lit = [](const Image& img) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < img.pixelCount(); ++i) n += img.data()[i].r > 20 ? 1 : 0;
    return n;
  };
  EXPECT_LT(lit(half), lit(whole)) << "half the head is cut away";
  EXPECT_LT(lit(two), lit(half) + lit(half) / 20) << "a second plane cuts more (or as much)";
  auto j = nlohmann::json::parse(
      test::runCli("-q bench " + ct.string() + " --size 32 --frames 2 --json --clip 0,-1,0").out);
  if (j["isa"] != "scalar") {
    EXPECT_TRUE(j["packets"].get<bool>()) << j.dump();
  }
  for (const char* bad : {"--clip 0,0,0", "--clip 1,2", "--clip 1,0,0,nan", "--clip 1,0,0 --clip 0,1,0 --clip 0,0,1 --clip 1,1,0"}) {
    auto r = test::runShell(test::layerlensExe().string() + " render " + ct.string() + " " + bad + " -o " +
                            (out / "bad.png").string() + " 2>&1");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find("--clip"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out / "bad.png"));
  }
}
