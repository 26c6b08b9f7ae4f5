// scene::resolveInput on phantoms written to a scratch folder (a CT in HU, a T1 by name, an
// unnamed MRI, a fake `layerlens mri` folder with layers.json and seg.nii.gz, layers.nii.gz
// given directly) and on the real head CT.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "scene/input.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// 16^3, 2 mm voxels: `outside` everywhere, `inner` in a centred ball of radius 5, `shell` between
// radius 5 and 7.
template <class T>
Volume ball(VoxelType type, T outside, T shell, T inner) {
  Mat4 m = Mat4::identity();
  for (int i = 0; i < 3; ++i) m.m[i][i] = 2.0;
  Volume v(Dims{16, 16, 16}, type, m);
  T* p = v.dataAs<T>();
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) {
        const double r = std::sqrt((i - 7.5) * (i - 7.5) + (j - 7.5) * (j - 7.5) + (k - 7.5) * (k - 7.5));
        p[(k * 16 + j) * 16 + i] = r < 5 ? inner : (r < 7 ? shell : outside);
      }
  return v;
}

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream(p) << s;
}

// A `layerlens mri` folder: layers.nii.gz (CSF 1000 outside, GM 2500 shell, WM 3500 inside),
// seg.nii.gz (1, 2, 3), layers.json with a GM band moved to [2000, 3000].
fs::path fakeMriFolder(const fs::path& root) {
  fs::path d = root / "mri_out";
  fs::create_directories(d);
  io::writeVolume(ball<std::uint16_t>(VoxelType::UInt16, 1000, 2500, 3500), d / "layers.nii.gz");
  io::writeVolume(ball<std::uint8_t>(VoxelType::UInt8, 1, 2, 3), d / "seg.nii.gz");
  writeText(d / "layers.json", R"({"format": "layerlens-layers/1", "volume": "layers.nii.gz", "labels": "seg.nii.gz",
    "bits": 12, "range": [0, 4095], "background": 0, "tf_preset": "mri-layers",
    "bands": [{"name": "csf", "label": 1, "range": [1, 1892]}, {"name": "gm", "label": 2, "range": [2000, 3000]},
              {"name": "wm", "label": 3, "range": [3020, 4095]}]})");
  return d;
}

}  // namespace

TEST(SceneResolve, CtInHounsfieldUnitsGetsCtHead) {
  const fs::path dir = test::scratchDir();
  io::writeVolume(ball<std::int16_t>(VoxelType::Int16, -1000, 1500, 40), dir / "phantom_ct.nii.gz");
  scene::ResolvedInput in = scene::resolveInput(dir / "phantom_ct.nii.gz");
  EXPECT_EQ(in.kind, scene::InputKind::VolumeFile);
  EXPECT_EQ(in.modality, scene::Modality::Ct);
  EXPECT_EQ(in.tf.name, "ct-head");
  EXPECT_EQ(in.tfOrigin, "preset ct-head");
  EXPECT_NE(in.why.find("Hounsfield"), std::string::npos) << in.why;
  EXPECT_NE(in.why.find("-1000..1500"), std::string::npos) << in.why;
  EXPECT_FALSE(in.layered);
  EXPECT_FALSE(in.labelSampling);
  EXPECT_EQ(in.bandNames, (std::vector<std::string>{"skin", "muscle", "bone"}));
  EXPECT_EQ(in.initialLayer, 2);
  EXPECT_EQ(in.view.view, render::NamedView::Anterior);
  EXPECT_DOUBLE_EQ(in.view.zoom, scene::kDefaultZoom);
  EXPECT_EQ(in.frames, 1);
  EXPECT_TRUE(in.frameNote().empty());
  // --tf wins; "auto" is the histogram TF.
  EXPECT_EQ(scene::resolveInput(dir / "phantom_ct.nii.gz", {}, "mri-t1").tf.name, "mri-t1");
  scene::ResolvedInput a = scene::resolveInput(dir / "phantom_ct.nii.gz", {}, "auto");
  EXPECT_EQ(a.tfOrigin, "automatic");
  EXPECT_EQ(a.why, "--tf auto: the automatic TF from the histogram");
}

TEST(SceneResolve, T1ByNameGetsMriT1AndAnUnnamedMriTheAutomaticTf) {
  const fs::path dir = test::scratchDir();
  Volume v = ball<std::uint16_t>(VoxelType::UInt16, 0, 300, 900);
  io::writeVolume(v, dir / "sub-01_T1w.nii.gz");
  io::writeVolume(v, dir / "phantom.nii.gz");
  io::writeVolume(v, dir / "pt10_scan.nii.gz");  // "t1" inside a word is not a T1
  scene::ResolvedInput t1 = scene::resolveInput(dir / "sub-01_T1w.nii.gz");
  EXPECT_EQ(t1.modality, scene::Modality::MriT1);
  EXPECT_EQ(t1.tf.name, "mri-t1");
  EXPECT_EQ(t1.tf.units, TfUnits::Data);  // fractions resolved against [0, 900]
  ASSERT_EQ(t1.tf.bands.size(), 2u);
  EXPECT_NEAR(t1.tf.bands[1].shape.b0, 0.22 * 900, 1e-3);
  EXPECT_NE(t1.why.find("sub-01_T1w.nii.gz"), std::string::npos) << t1.why;
  for (const char* name : {"phantom.nii.gz", "pt10_scan.nii.gz"}) {
    scene::ResolvedInput u = scene::resolveInput(dir / name);
    EXPECT_EQ(u.modality, scene::Modality::Unknown) << name;
    EXPECT_EQ(u.tfOrigin, "automatic") << name;
    EXPECT_NE(u.why.find("automatic TF from the histogram"), std::string::npos) << u.why;
  }
}

TEST(SceneResolve, MriFolderGetsItsBandsLabelsAndLabelSampling) {
  const fs::path d = fakeMriFolder(test::scratchDir());
  scene::ResolvedInput in = scene::resolveInput(d);
  EXPECT_EQ(in.kind, scene::InputKind::LayersFolder);
  EXPECT_EQ(in.volumePath, d / "layers.nii.gz");
  EXPECT_EQ(in.labelsPath, d / "seg.nii.gz");
  EXPECT_TRUE(in.layered);
  EXPECT_TRUE(in.labelSampling);
  EXPECT_EQ(in.modality, scene::Modality::Layered);
  EXPECT_EQ(in.tf.name, "mri-layers");
  EXPECT_EQ(in.tfOrigin, "preset mri-layers (layers.json)");
  EXPECT_NE(in.why.find("csf, gm, wm"), std::string::npos) << in.why;
  EXPECT_EQ(in.bandNames, (std::vector<std::string>{"csf", "gm", "wm"}));
  EXPECT_EQ(in.initialLayer, 2);
  // The GM band follows layers.json ([2000, 3000]): the preset's trapezoid [1900, 1940, 2973,
  // 3013] mapped linearly onto it (ramps of 40 * 1000 / 1113).
  const int gm = in.tf.bandIndex("gm");
  ASSERT_GE(gm, 0);
  const Trapezoid& t = in.tf.bands[std::size_t(gm)].shape;
  EXPECT_FLOAT_EQ(t.b0, 2000.f);
  EXPECT_NEAR(t.b1, 2000.0 + 40.0 * 1000.0 / 1113.0, 1e-3);
  EXPECT_NEAR(t.b2, 3000.0 - 40.0 * 1000.0 / 1113.0, 1e-3);
  EXPECT_FLOAT_EQ(t.b3, 3000.f);
  EXPECT_FLOAT_EQ(in.tf.bands[0].shape.b3, 1892.f);  // CSF as in the preset
  auto labels = scene::readLabels(in);
  ASSERT_TRUE(labels);
  EXPECT_EQ(labels->dims().x, 16);
  EXPECT_EQ(labels->valueRange().max, 3.0);

  // layers.nii.gz given directly: layers.json beside it counts.
  scene::ResolvedInput f = scene::resolveInput(d / "layers.nii.gz");
  EXPECT_EQ(f.kind, scene::InputKind::LayersFile);
  EXPECT_TRUE(f.layered);
  EXPECT_EQ(f.tf.name, "mri-layers");
  EXPECT_FLOAT_EQ(f.tf.bands[std::size_t(f.tf.bandIndex("gm"))].shape.b0, 2000.f);

  // Elsewhere, without its sidecar, the same file is a plain volume.
  const fs::path lone = d.parent_path() / "alone";
  fs::create_directories(lone);
  fs::copy_file(d / "layers.nii.gz", lone / "layers_copy.nii.gz");
  scene::ResolvedInput p = scene::resolveInput(lone / "layers_copy.nii.gz");
  EXPECT_FALSE(p.layered);
  EXPECT_EQ(p.kind, scene::InputKind::VolumeFile);
  EXPECT_EQ(p.tfOrigin, "automatic");
}

TEST(SceneResolve, MriFolderWithoutSidecarUsesTheDefaultPreset) {
  const fs::path d = test::scratchDir() / "old_mri";
  fs::create_directories(d);
  io::writeVolume(ball<std::uint16_t>(VoxelType::UInt16, 1000, 2500, 3500), d / "layers.nii.gz");
  scene::ResolvedInput in = scene::resolveInput(d);
  EXPECT_TRUE(in.layered);
  EXPECT_EQ(in.tf.name, "mri-layers");
  EXPECT_TRUE(in.labelsPath.empty());
  EXPECT_EQ(scene::readLabels(in), nullptr);
}

TEST(SceneResolve, BadInputsAreInputErrorsNamingFileAndField) {
  const fs::path root = test::scratchDir();
  const fs::path d = fakeMriFolder(root);
  const std::string head = R"({"format": "layerlens-layers/1", )";
  writeText(d / "layers.json", head + R"("volume": "layers.nii.gz", "bands": [{"name": "gm", "label": 2, "range": [3000, 2000]}]})");
  try {
    scene::resolveInput(d);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "bands");
    EXPECT_NE(e.file().find("layers.json"), std::string::npos);
  }
  writeText(d / "layers.json", "{not json");
  EXPECT_THROW(scene::resolveInput(d), InputError);
  writeText(d / "layers.json", R"({"format": "other/1"})");
  EXPECT_THROW(scene::resolveInput(d), InputError);
  writeText(d / "layers.json", head + R"("volume": "missing.nii.gz", "bands": [{"name": "gm", "label": 2, "range": [1900, 3013]}]})");
  try {
    scene::resolveInput(d);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "missing.nii.gz");
  }
  EXPECT_THROW(scene::resolveInput(root / "no_such.nii.gz"), InputError);
  EXPECT_THROW(scene::resolveInput(d / "layers.nii.gz", {}, "no-such-preset"), InputError);

  io::writeVolume(ball<std::int16_t>(VoxelType::Int16, -1000, 1500, 40), root / "ct.nii.gz");
  io::ReadOptions o;
  o.frame = 1;
  try {
    scene::resolveInput(root / "ct.nii.gz", o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame"), std::string::npos) << e.what();
  }
}

TEST(SceneResolve, RealHeadCtGetsCtHead) {
  const fs::path ct = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(ct);
  scene::ResolvedInput in = scene::resolveInput(ct);
  EXPECT_EQ(in.modality, scene::Modality::Ct);
  EXPECT_EQ(in.tf.name, "ct-head");
  EXPECT_NE(in.why.find("Hounsfield"), std::string::npos) << in.why;
  EXPECT_EQ(in.bandNames, (std::vector<std::string>{"skin", "muscle", "bone"}));
}

TEST(SceneResolve, RealT1GetsMriT1) {
  const fs::path t1 = test::dataPath("mri/chris_t1_head_with_skull.nii.gz");
  LL_REQUIRE_DATA(t1);
  scene::ResolvedInput in = scene::resolveInput(t1);
  EXPECT_EQ(in.modality, scene::Modality::MriT1);
  EXPECT_EQ(in.tf.name, "mri-t1");
}

TEST(LayeredTf, FollowsTheBandsOfTheVolume) {
  TransferFunction preset;
  preset.name = "p";
  preset.bands = {{"csf", Trapezoid{1, 41, 1852, 1892, 0, 0, 1, 0.1f}},
                  {"gm", Trapezoid{1900, 1940, 2973, 3013, 1, 0, 0, 0.3f}}};
  mri::BandSet same;
  const TransferFunction a = scene::fitTransferFunctionToBands(preset, same);
  EXPECT_EQ(a.bands[0].shape.b1, 41.f);
  EXPECT_EQ(a.bands[1].shape.b3, 3013.f);
  mri::BandSet other;
  other.bands = {{"csf", 1, 1, 1001}, {"wm", 3, 3000, 4000}};
  const TransferFunction b = scene::fitTransferFunctionToBands(preset, other);
  EXPECT_EQ(b.bands[0].shape.b0, 1.f);
  EXPECT_EQ(b.bands[0].shape.b3, 1001.f);
  EXPECT_NEAR(b.bands[0].shape.b1, 1 + 40 * (1000.0 / 1891.0), 1e-3);
  EXPECT_NEAR(b.bands[0].shape.b2, 1 + 1851 * (1000.0 / 1891.0), 1e-2);
  EXPECT_EQ(b.bands[1].shape.b0, 1900.f);  // gm: not in the BandSet, unchanged
  EXPECT_EQ(b.bands[0].shape.opacity, 0.1f);
}
