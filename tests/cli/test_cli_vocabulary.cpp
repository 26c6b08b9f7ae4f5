// The command-line vocabulary end to end (issue 15): every command reads its input through the
// one resolver (no --tf needed for a `layerlens mri` folder or a head CT), --frame, -o as a file
// or a folder, one --size parser, bench taking the render option set, info naming the TF.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/volume.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "support/run_cli.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

const char* kCt = "ct/invesalius_cranium0051_head_ct_hu.nii.gz";

// A `layerlens mri` folder made in code: 64^3 at 3 mm, CSF 1000 in a shell, GM 2500 below it,
// WM 3500 in the core; layers.json with the paper's bands.
fs::path fakeMriFolder(const fs::path& root) {
  const fs::path d = root / "mri_out";
  fs::create_directories(d);
  Mat4 m = Mat4::identity();
  for (int i = 0; i < 3; ++i) m.m[i][i] = 3.0;
  Volume v(Dims{64, 64, 64}, VoxelType::UInt16, m);
  auto* p = v.dataAs<std::uint16_t>();
  for (int k = 0; k < 64; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const double r = std::sqrt((i - 31.5) * (i - 31.5) + (j - 31.5) * (j - 31.5) + (k - 31.5) * (k - 31.5));
        p[(k * 64 + j) * 64 + i] = r < 14 ? 3500 : r < 22 ? 2500 : r < 28 ? 1000 : 0;
      }
  io::writeVolume(v, d / "layers.nii.gz");
  std::ofstream(d / "layers.json") << R"({"format": "layerlens-layers/1", "volume": "layers.nii.gz", "tf_preset": "mri-layers",
    "bands": [{"name": "csf", "label": 1, "range": [1, 1892]}, {"name": "gm", "label": 2, "range": [1900, 3013]},
              {"name": "wm", "label": 3, "range": [3020, 4095]}]})";
  return d;
}

// A 4-D NIfTI-1 (.nii, int16, 8x8x8 x 3 frames, 2 mm, sform): frame t is 100 * (t + 1) in the
// central 4^3 cube, 0 elsewhere. Written byte by byte (the header layout of nifti1.h).
fs::path fourDNifti(const fs::path& dir) {
  std::vector<char> h(352, 0);
  auto put = [&](std::size_t off, auto v) { std::memcpy(h.data() + off, &v, sizeof v); };
  put(0, std::int32_t(348));
  const std::int16_t dim[8] = {4, 8, 8, 8, 3, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put(40 + 2 * i, dim[i]);
  put(70, std::int16_t(4));   // datatype int16
  put(72, std::int16_t(16));  // bitpix
  const float pixdim[8] = {1, 2, 2, 2, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put(76 + 4 * i, pixdim[i]);
  put(108, 352.f);  // vox_offset
  put(112, 1.f);    // scl_slope
  put(254, std::int16_t(1));  // sform_code
  const float srow[3][4] = {{2, 0, 0, -8}, {0, 2, 0, -8}, {0, 0, 2, -8}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) put(280 + 16 * r + 4 * c, srow[r][c]);
  std::memcpy(h.data() + 344, "n+1", 4);
  const fs::path p = dir / "four_d.nii";
  std::ofstream out(p, std::ios::binary);
  out.write(h.data(), std::streamsize(h.size()));
  for (int t = 0; t < 3; ++t)
    for (int k = 0; k < 8; ++k)
      for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
          const bool in = i >= 2 && i < 6 && j >= 2 && j < 6 && k >= 2 && k < 6;
          const std::int16_t v = in ? std::int16_t(100 * (t + 1)) : std::int16_t(0);
          out.write(reinterpret_cast<const char*>(&v), sizeof v);
        }
  return p;
}

Rgba8 at(const Image& img, int x, int y) { return img.data()[std::size_t(y) * img.width() + x]; }

}  // namespace

TEST(CliVocabulary, RenderMriFolderLayerGmWithoutTf) {
  const fs::path dir = test::scratchDir();
  const fs::path mri = fakeMriFolder(dir);
  auto r = test::runCli("-q render " + mri.string() + " --lens 256,256,120 --layer gm -o " + (dir / "gm.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  r = test::runCli("-q render " + mri.string() + " --lens 256,256,120 --layer wm -o " + (dir / "wm.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  Image gm = io::readPng(dir / "gm.png"), wm = io::readPng(dir / "wm.png");
  ASSERT_EQ(gm.width(), 512);
  ASSERT_EQ(gm.height(), 512);
  // Inside the lens: the GM shell (mri-layers colour 0.80 0.52 0.48: red over blue) vs WM (near white).
  const Rgba8 g = at(gm, 256, 256), w = at(wm, 256, 256);
  EXPECT_GT(int(g.r), 40) << int(g.r);
  EXPECT_GT(int(g.r) - int(g.b), 15) << int(g.r) << " " << int(g.b);
  EXPECT_LT(std::abs(int(w.r) - int(w.b)), int(g.r) - int(g.b)) << int(w.r) << " " << int(w.b);
  // layers.nii.gz given directly reads its layers.json too.
  r = test::runCli("-q render " + (mri / "layers.nii.gz").string() + " --size 64 --layer gm -o " + (dir / "f.png").string());
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(CliVocabulary, RenderCtLayerBoneWithoutTf) {
  const fs::path ct = test::dataPath(kCt);
  LL_REQUIRE_DATA(ct);
  const fs::path dir = test::scratchDir();
  auto r = test::runCli("-q render " + ct.string() + " --lens 256,200,120 --layer bone -o " + (dir / "bone.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  Image img = io::readPng(dir / "bone.png");
  ASSERT_EQ(img.width(), 512);
  // Bone (ct-head: 1.0 0.98 0.94) inside the lens: bright and near grey.
  const Rgba8 c = at(img, 256, 200);
  EXPECT_GT(int(c.r), 60) << int(c.r);
  EXPECT_LT(std::abs(int(c.r) - int(c.b)), 40) << int(c.r) << " " << int(c.b);
  // info says which TF and why.
  r = test::runCli("info " + ct.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tf           preset ct-head: a CT: the values"), std::string::npos) << r.out;
  r = test::runCli("info --json " + ct.string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tf"]["name"], "ct-head");
  EXPECT_EQ(j["modality"], "ct");
  EXPECT_EQ(j["frames"], 1);
  EXPECT_EQ(j["default_view"]["zoom"], 1.25);
}

TEST(CliVocabulary, FrameOutOfRangeExitsTwoOnEveryReadingCommand) {
  const fs::path ct = test::dataPath("mri/HeadMRVolume.mhd");
  LL_REQUIRE_DATA(ct);
  const fs::path dir = test::scratchDir();
  const std::string in = ct.string();
  for (const std::string& cmd :
       {"render " + in + " --size 32 -o " + (dir / "x.png").string(), "bench " + in + " --size 32 --frames 1",
        "info " + in, "convert " + in + " -o " + (dir / "x.nii.gz").string(), "tf show --volume " + in}) {
    auto r = test::runCli(cmd + " --frame 3");
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("--frame"), std::string::npos) << cmd << ": " << r.out;
    r = test::runCli(cmd + " --frame -1");
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_FALSE(fs::exists(dir / "x.nii.gz"));
  auto r = test::runCli("-q render " + in + " --size 32 --frame 0 -o " + (dir / "ok.png").string());
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(CliVocabulary, FourDNiftiShowsFrameNWithANote) {
  const fs::path dir = test::scratchDir();
  const fs::path nii = fourDNifti(dir);
  auto r = test::runCli("info --json --frame 2 " + nii.string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["frame"], 2);
  EXPECT_EQ(j["value_range"][1], 300.0);
  r = test::runCli("render " + nii.string() + " --size 16 --frame 1 -o " + (dir / "f1.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("holds 3 frames; showing frame 1"), std::string::npos) << r.out;
  r = test::runCli("convert " + nii.string() + " --frame 1 -o " + (dir / "f1.nii.gz").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(io::readVolume(dir / "f1.nii.gz").valueRange().max, 200.0);
  r = test::runCli("render " + nii.string() + " --size 16 --frame 3 -o " + (dir / "f3.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--frame"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "f3.png"));
}

TEST(CliVocabulary, BenchTakesTheRenderOptionSet) {
  const fs::path ct = test::dataPath("mri/HeadMRVolume.mhd");
  LL_REQUIRE_DATA(ct);
  auto r = test::runCli("bench " + ct.string() +
                        " --size 32 --frames 2 --warmup 0 --json --lens 16,16,8,2 --lens 8,8,4 --layer 0 --lens-mode xray"
                        " --sampling trilinear --preintegrated --coarse --zoom 1.5 --view left");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["lenses"], 2);
  EXPECT_EQ(j["frames"], 2);
  r = test::runCli("bench " + ct.string() + " --size 32 --frames 1 --lens 16,16");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--lens: expected X,Y,R[,SOFT] in pixels"), std::string::npos) << r.out;
}

TEST(CliVocabulary, OneSizeParserEverywhere) {
  const fs::path ct = test::dataPath("mri/HeadMRVolume.mhd");
  LL_REQUIRE_DATA(ct);
  const fs::path dir = test::scratchDir();
  auto r = test::runCli("-q render " + ct.string() + " --size 40 -o " + (dir / "a.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(io::readPng(dir / "a.png").height(), 40);
  r = test::runCli("tf show mri-t1 --volume " + ct.string() + " --plot " + (dir / "p.png").string() + " --size 300x200");
  ASSERT_EQ(r.code, 0) << r.out;
  Image p = io::readPng(dir / "p.png");
  EXPECT_EQ(p.width(), 300);
  EXPECT_EQ(p.height(), 200);
  for (const std::string& cmd : {"render " + ct.string() + " -o " + (dir / "b.png").string(),
                                 "bench " + ct.string() + " --frames 1",
                                 "tf show mri-t1 --plot " + (dir / "q.png").string(), "view " + ct.string()}) {
    r = test::runCli(cmd + " --size 12y12");
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("--size: expected WxH (or N for NxN)"), std::string::npos) << cmd << ": " << r.out;
  }
}

TEST(CliVocabulary, OutputIsAFileForOneImageAndAFolderForSeveral) {
  const fs::path ct = test::dataPath("mri/HeadMRVolume.mhd");
  LL_REQUIRE_DATA(ct);
  const fs::path dir = test::scratchDir();
  auto r = test::runCli("-q render " + ct.string() + " --size 24 --frames 3 -o " + (dir / "turn").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"frame_0000.png", "frame_0001.png", "frame_0002.png"}) EXPECT_TRUE(fs::exists(dir / "turn" / f)) << f;
  r = test::runCli("-q render " + ct.string() + " --size 24 --frames 3 -o " + (dir / "t.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected a folder for several frames"), std::string::npos) << r.out;
  r = test::runCli("-q render " + ct.string() + " --size 24 -o " + (dir / "one").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(dir / "one"));
}

TEST(CliVocabulary, ViewerOptionsParsedByTheCli) {
  auto r = test::runCli("view --help");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* k : {"--frame", "--leap-url", "--lens", "--raw-dims", "--size"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k << " in " << r.out;
  r = test::runCli("view x.nii.gz --lens 0.5,0.5");
  EXPECT_EQ(r.code, 2) << r.out;
  r = test::runCli("gesture record --url ws://x -o " + (test::scratchDir() / "r.jsonl").string());
  EXPECT_EQ(r.code, 2) << r.out;  // the URL option is --leap-url everywhere
}
