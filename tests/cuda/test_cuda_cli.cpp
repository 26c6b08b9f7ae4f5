// `--backend cpu|cuda|auto` on the command line: a bad value is an input error (exit 2); without
// a GPU, cuda and auto say so and render on the CPU (exit 0, the same image as --backend cpu).
#include <gtest/gtest.h>

#include <filesystem>

#include "io/png.hpp"
#include "render/cuda/cuda_renderer.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;

namespace {
// A small volume keeps the CLI runs short (also under the sanitizers).
const char* kVol = "groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz";
}

TEST(CudaCli, RejectsAnUnknownBackend) {
  auto ct = test::dataPath(kVol);
  LL_REQUIRE_DATA(ct);
  auto dir = test::scratchDir();
  auto r = test::runCli("render " + ct.string() + " --tf mri-t1 --size 32x32 --backend opencl -o " +
                        (dir / "x.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--backend"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(CudaCli, FallsBackToTheCpuWithoutAGpu) {
  std::string why;
  if (render::cudaAvailable(&why)) GTEST_SKIP() << "a GPU is present: the fallback is not exercised";
  auto ct = test::dataPath(kVol);
  LL_REQUIRE_DATA(ct);
  auto dir = test::scratchDir();
  const std::string common = "render " + ct.string() + " --tf mri-t1 --size 64x64 --view left ";
  auto cpu = test::runCli(common + "--backend cpu -o " + (dir / "cpu.png").string());
  ASSERT_EQ(cpu.code, 0) << cpu.out;
  for (const char* b : {"cuda", "auto"}) {
    auto r = test::runCli(common + "--backend " + b + " -o " + (dir / (std::string(b) + ".png")).string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("using the CPU backend"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(why), std::string::npos) << r.out;  // the reason is printed
    Image a = io::readPng(dir / "cpu.png"), c = io::readPng(dir / (std::string(b) + ".png"));
    ASSERT_EQ(a.width(), c.width());
    for (std::size_t i = 0; i < a.pixelCount(); ++i) ASSERT_EQ(a.data()[i], c.data()[i]) << "pixel " << i;
  }
}

TEST(CudaCli, BenchReportsTheBackend) {
  auto ct = test::dataPath(kVol);
  LL_REQUIRE_DATA(ct);
  auto r = test::runCli("bench " + ct.string() + " --tf mri-t1 --size 48x48 --frames 2 --warmup 0 --backend auto --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const bool gpu = render::cudaAvailable();
  EXPECT_NE(r.out.find(gpu ? "\"backend\":\"cuda\"" : "\"backend\":\"cpu\""), std::string::npos) << r.out;
}
