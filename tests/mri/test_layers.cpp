// Layered volumes: labels resampled across grids (labelsOnGrid), the band remap by an existing
// label map (layerByLabels), the value-only guess (looksLayered) and layers.json read back
// (parseLayersJson / findLayersJson). Phantoms made here; no data files.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "mri/bands.hpp"
#include "mri/grid.hpp"
#include "mri/outputs.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// 4x3x2 labels with value = 1 + (i + 2j + k) % 3 on a 2 mm grid at (10, 20, 30).
Volume labelVolume() {
  Volume v({4, 3, 2}, VoxelType::UInt8, Mat4::translation({10, 20, 30}) * Mat4::scale({2, 2, 2}));
  for (std::int64_t k = 0; k < 2; ++k)
    for (std::int64_t j = 0; j < 3; ++j)
      for (std::int64_t i = 0; i < 4; ++i)
        v.dataAs<std::uint8_t>()[v.index(i, j, k)] = std::uint8_t(1 + (i + 2 * j + k) % 3);
  return v;
}

std::string layersJsonText(const std::string& volume, const std::string& bands) {
  return R"({"format": "layerlens-layers/1", "volume": ")" + volume +
         R"(", "labels": "seg.nii.gz", "tf_preset": "mri-layers", "bands": )" + bands + "}";
}

const char* kDefaultBands =
    R"([{"name": "csf", "label": 1, "range": [1, 1892]}, {"name": "gm", "label": 2, "range": [1900, 3013]}, {"name": "wm", "label": 3, "range": [3020, 4095]}])";

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream f(p);
  f << s;
}

}  // namespace

TEST(LabelsOnGrid, SameWorldPositionAcrossAxisOrders) {
  const Volume labels = labelVolume();
  // The same voxels stored with i and j swapped (a different axis order, same world geometry).
  Mat4 swap = Mat4::identity();
  swap.m[0][0] = swap.m[1][1] = 0;
  swap.m[0][1] = swap.m[1][0] = 1;
  Volume like({3, 4, 2}, VoxelType::Float32, labels.worldFromVoxel() * swap);
  const mri::MaskGrid g = mri::labelsOnGrid(labels, like);
  ASSERT_EQ(g.dims, like.dims());
  for (std::int64_t k = 0; k < 2; ++k)
    for (std::int64_t j = 0; j < 4; ++j)
      for (std::int64_t i = 0; i < 3; ++i)
        EXPECT_EQ(int(g(i, j, k)), 1 + (j + 2 * i + k) % 3) << i << "," << j << "," << k;
}

TEST(LabelsOnGrid, OutsideAndOutOfRangeLabelsAreZero) {
  Volume labels = labelVolume();
  labels.dataAs<std::uint8_t>()[0] = 7;  // not a tissue label
  // A grid shifted by one label voxel (2 mm) along x: its last column lies outside the labels.
  Volume like({4, 3, 2}, VoxelType::Float32, Mat4::translation({12, 20, 30}) * Mat4::scale({2, 2, 2}));
  const mri::MaskGrid g = mri::labelsOnGrid(labels, like);
  EXPECT_EQ(int(g(3, 0, 0)), 0);
  EXPECT_EQ(int(g(0, 0, 0)), 1 + (1 + 0 + 0) % 3);  // label voxel (1, 0, 0)
  const mri::MaskGrid same = mri::labelsOnGrid(labels, labels);
  EXPECT_EQ(int(same(0, 0, 0)), 0);  // 7 > maxLabel 3
  EXPECT_EQ(int(mri::labelsOnGrid(labels, labels, 7)(0, 0, 0)), 7);
}

TEST(LayerByLabels, EachTissueInItsBand) {
  const Volume labels = labelVolume();
  Volume t1({4, 3, 2}, VoxelType::Float32, labels.worldFromVoxel());
  for (std::int64_t n = 0; n < t1.voxelCount(); ++n) t1.dataAs<float>()[n] = float(10 * n + 5);
  const mri::BandSet bands;
  const Volume layered = mri::layerByLabels(t1, labels, bands);
  ASSERT_EQ(layered.type(), VoxelType::UInt16);
  ASSERT_EQ(layered.dims(), t1.dims());
  for (std::int64_t n = 0; n < layered.voxelCount(); ++n) {
    const int lab = labels.dataAs<std::uint8_t>()[n];
    const double v = layered.valueAt(n);
    EXPECT_GE(v, bands.bands[std::size_t(lab - 1)].lo) << n;
    EXPECT_LE(v, bands.bands[std::size_t(lab - 1)].hi) << n;
  }
  EXPECT_TRUE(mri::looksLayered(layered, bands));
}

TEST(LooksLayered, GuessesFromValues) {
  const mri::BandSet bands;
  Volume v({4, 1, 1}, VoxelType::UInt16);
  auto* p = v.dataAs<std::uint16_t>();
  p[0] = 0, p[1] = 100, p[2] = 2000, p[3] = 3500;  // CSF, GM, WM
  EXPECT_TRUE(mri::looksLayered(v, bands));
  p[2] = 1895;  // in the gap between CSF and GM
  EXPECT_FALSE(mri::looksLayered(v, bands));
  p[1] = 100, p[2] = 200, p[3] = 300;  // one band only: a plain image with small values
  EXPECT_FALSE(mri::looksLayered(v, bands));
  Volume f({2, 1, 1}, VoxelType::Float32);
  f.dataAs<float>()[0] = 100, f.dataAs<float>()[1] = 2000;
  EXPECT_FALSE(mri::looksLayered(f, bands));  // float: not what `layerlens mri` writes
}

TEST(LayersJson, ParsesBandsAndPaths) {
  const auto info = mri::parseLayersJson(
      layersJsonText(
          "layers.nii.gz",
          R"([{"name": "csf", "label": 1, "range": [1, 999]}, {"name": "gm", "label": 2, "range": [1000, 2999]}])"),
      "/x/out/layers.json");
  EXPECT_EQ(info.volume, fs::path("/x/out/layers.nii.gz"));
  EXPECT_EQ(info.labels, fs::path("/x/out/seg.nii.gz"));
  EXPECT_EQ(info.tfPreset, "mri-layers");
  ASSERT_EQ(info.bands.bands.size(), 2u);
  EXPECT_EQ(info.bands.bands[0].name, "csf");
  EXPECT_EQ(info.bands.bands[0].hi, 999);
  EXPECT_EQ(info.bands.bands[1].label, 2);
  EXPECT_EQ(info.bands.bands[1].lo, 1000);
}

TEST(LayersJson, MalformedIsAnInputErrorNamingTheField) {
  auto fieldOf = [](const std::string& text) {
    try {
      mri::parseLayersJson(text, "l.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "l.json");
      return e.field();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(fieldOf("{"), "");
  EXPECT_EQ(fieldOf(R"({"format": "other", "volume": "a", "bands": []})"), "format");
  EXPECT_EQ(fieldOf(layersJsonText("a", "[]")), "bands");
  EXPECT_EQ(fieldOf(layersJsonText("a", R"([{"name": "csf", "label": 1, "range": [1]}])")), "bands[0].range");
  EXPECT_EQ(fieldOf(layersJsonText("a", R"([{"name": "csf", "label": "one", "range": [1, 2]}])")),
            "bands[0].label");
  EXPECT_EQ(
      fieldOf(layersJsonText(
          "a",
          R"([{"name": "a", "label": 1, "range": [1, 500]}, {"name": "b", "label": 2, "range": [400, 900]}])")),
      "bands");  // overlapping bands
}

TEST(LayersJson, FoundInAFolderAndBesideTheFileItNames) {
  const fs::path dir = test::scratchDir();
  EXPECT_FALSE(mri::findLayersJson(dir).has_value());
  writeText(dir / "layers.nii.gz", "not read here");
  writeText(dir / "other.nii.gz", "not read here");
  EXPECT_FALSE(mri::findLayersJson(dir / "layers.nii.gz").has_value());
  writeText(dir / "layers.json", layersJsonText("layers.nii.gz", kDefaultBands));
  auto folder = mri::findLayersJson(dir);
  ASSERT_TRUE(folder.has_value());
  EXPECT_EQ(folder->volume, dir / "layers.nii.gz");
  EXPECT_EQ(folder->json, dir / "layers.json");
  EXPECT_TRUE(mri::findLayersJson(dir / "layers.nii.gz").has_value());
  EXPECT_FALSE(mri::findLayersJson(dir / "other.nii.gz").has_value());  // the json describes another file
  writeText(dir / "layers.json", "{broken");
  EXPECT_THROW(mri::findLayersJson(dir), InputError);
}
