// `layerlens figures`: the paper's Fig. 6 / Fig. 7 pages on real scans, end to end through the
// binary (small images; the MRI is band-remapped by FAST's own labels, so no segmentation runs).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "mri/bands.hpp"
#include "support/run_cli.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// Share of pixels that differ between two images of the same size (any channel, > 8/255).
double changedShare(const Image& a, const Image& b) {
  std::int64_t n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      Rgba8 p = a.at(x, y), q = b.at(x, y);
      n += std::abs(p.r - q.r) > 8 || std::abs(p.g - q.g) > 8 || std::abs(p.b - q.b) > 8;
    }
  return double(n) / double(a.width() * a.height());
}

}  // namespace

TEST(FiguresCli, WritesEveryFigureOnRealScans) {
  const fs::path ct = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  const fs::path t1 = test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz");
  const fs::path seg = test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz");
  LL_REQUIRE_DATA(ct);
  LL_REQUIRE_DATA(t1);
  LL_REQUIRE_DATA(seg);
  const fs::path out = test::scratchDir();
  auto r = test::runCli("--threads 2 figures --ct " + ct.string() + " --mri " + t1.string() + " --labels " +
                        seg.string() + " --size 96 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"fig6_a_bone.png", "fig6_b_muscle.png", "fig6_c_skin.png", "fig6_d_full.png", "fig7_a_csf.png",
                        "fig7_b_gm.png", "fig7_c_wm.png", "fig7_d_all.png", "sampling_trilinear_gm.png",
                        "sampling_labels_gm.png", "figures.png", "index.html"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // Each lens picture shows another layer inside the lens than the full picture does.
  const Image full6 = io::readPng(out / "fig6_d_full.png"), full7 = io::readPng(out / "fig7_d_all.png");
  for (const char* f : {"fig6_a_bone.png", "fig6_b_muscle.png", "fig6_c_skin.png"})
    EXPECT_GT(changedShare(io::readPng(out / f), full6), 0.02) << f;
  for (const char* f : {"fig7_a_csf.png", "fig7_b_gm.png", "fig7_c_wm.png"})
    EXPECT_GT(changedShare(io::readPng(out / f), full7), 0.02) << f;
  // Label-aware sampling removes the false GM shell, so the two cuts differ.
  EXPECT_GT(changedShare(io::readPng(out / "sampling_trilinear_gm.png"), io::readPng(out / "sampling_labels_gm.png")),
            0.005);
  std::ifstream page(out / "index.html");
  std::stringstream ss;
  ss << page.rdbuf();
  EXPECT_NE(ss.str().find("fig7_b_gm.png"), std::string::npos);
  EXPECT_NE(ss.str().find("band-remapped by the labels"), std::string::npos);
}

TEST(FiguresCli, BadInputExitsTwo) {
  const fs::path ct = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  const fs::path out = test::scratchDir();
  auto r = test::runCli("figures --ct " + ct.string() + " --mri /nonexistent/t1.nii.gz -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  r = test::runCli("figures --ct " + ct.string() + " --mri " + ct.string() + " --lens-at 0.5,0.5,2 -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--lens-at"), std::string::npos) << r.out;
}

// A `layerlens mri`-style folder whose bands are not the defaults: layers.json says which they
// are. The values alone would not pass for layered (GM reaches into the default CSF|GM gap), so
// the figures must take the bands from layers.json, not guess (and not run the pipeline).
TEST(FiguresCli, LayeredFolderHonoursLayersJson) {
  const fs::path ct = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  const fs::path t1 = test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz");
  const fs::path seg = test::dataPath("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz");
  LL_REQUIRE_DATA(ct);
  LL_REQUIRE_DATA(t1);
  LL_REQUIRE_DATA(seg);
  const fs::path dir = test::scratchDir(), layers = dir / "mri_out";
  fs::create_directories(layers);
  mri::BandSet bands;
  bands.bands = {{"csf", 1, 1, 1000}, {"gm", 2, 1100, 2000}, {"wm", 3, 2100, 4095}};
  const Volume lv = mri::layerByLabels(io::readVolume(t1), io::readVolume(seg), bands);
  ASSERT_FALSE(mri::looksLayered(lv, mri::BandSet{}));
  io::writeVolume(lv, layers / "layers.nii.gz");
  std::ofstream(layers / "layers.json") << R"({"format": "layerlens-layers/1", "volume": "layers.nii.gz", "labels": "seg.nii.gz",
    "tf_preset": "mri-layers", "bands": [{"name": "csf", "label": 1, "range": [1, 1000]},
    {"name": "gm", "label": 2, "range": [1100, 2000]}, {"name": "wm", "label": 3, "range": [2100, 4095]}]})";
  const fs::path out = dir / "figs";
  auto r = test::runCli("--threads 2 figures --ct " + ct.string() + " --mri " + layers.string() + " --size 64 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("running the MRI pipeline"), std::string::npos) << r.out;
  std::ifstream page(out / "index.html");
  std::stringstream ss;
  ss << page.rdbuf();
  EXPECT_NE(ss.str().find("layered volume layers.nii.gz (bands from layers.json)"), std::string::npos) << ss.str();
  const Image full7 = io::readPng(out / "fig7_d_all.png");
  for (const char* f : {"fig7_a_csf.png", "fig7_b_gm.png", "fig7_c_wm.png"})
    EXPECT_GT(changedShare(io::readPng(out / f), full7), 0.02) << f;
  // The same layers file given directly finds its layers.json beside it.
  r = test::runCli("--threads 2 figures --ct " + ct.string() + " --mri " + (layers / "layers.nii.gz").string() +
                   " --size 64 -o " + (dir / "figs2").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("bands from layers.json"), std::string::npos) << r.out;
}
