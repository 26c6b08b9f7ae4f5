// Automatic TF from the histogram: synthetic materials first, then the real CT and T1.
#include <gtest/gtest.h>

#include <random>

#include "io/volume_io.hpp"
#include "support/test_data.hpp"
#include "transfer/auto_tf.hpp"

namespace ll {
namespace {

// Band whose plateau [b1, b2] contains v, or nullptr.
const Band* plateauBand(const TransferFunction& tf, float v) {
  for (const auto& b : tf.bands)
    if (b.shape.b1 <= v && v <= b.shape.b2) return &b;
  return nullptr;
}

Volume twoMaterials(bool background) {
  Volume v(Dims{48, 48, 48}, VoxelType::UInt16);
  auto* p = v.dataAs<std::uint16_t>();
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 30);
  for (std::int64_t k = 0; k < 48; ++k)
    for (std::int64_t j = 0; j < 48; ++j)
      for (std::int64_t i = 0; i < 48; ++i) {
        double r2 = double((i - 24) * (i - 24) + (j - 24) * (j - 24) + (k - 24) * (k - 24));
        double val = r2 < 12 * 12 ? 2000 : (r2 < 20 * 20 || !background ? 1000 : 0);
        if (val > 0) val += n(rng);
        p[v.index(i, j, k)] = std::uint16_t(std::clamp(val, 0.0, 65535.0));
      }
  return v;
}

TEST(AutoTf, FindsBothMaterialsOfASyntheticVolume) {
  for (bool bg : {false, true}) {
    TransferFunction tf = autoTransferFunction(twoMaterials(bg));
    const Band* a = plateauBand(tf, 1000);
    const Band* b = plateauBand(tf, 2000);
    ASSERT_NE(a, nullptr) << tf.description;
    ASSERT_NE(b, nullptr) << tf.description;
    EXPECT_NE(a, b);
    EXPECT_LT(a->shape.opacity, b->shape.opacity);
    // The plateaus are about as wide as the material's spread (sigma 30), not the whole range.
    EXPECT_LT(a->shape.b2 - a->shape.b1, 200.f);
    EXPECT_LT(b->shape.b2 - b->shape.b1, 200.f);
    if (bg) {
      EXPECT_EQ(tf.evaluate(0).a, 0.f) << "background must stay transparent";
      EXPECT_EQ(tf.evaluate(300).a, 0.f);
    }
    validateTransferFunction(tf);
  }
}

TEST(AutoTf, OnePeakStillGivesABand) {
  Volume v(Dims{16, 16, 16}, VoxelType::Float32);
  auto* p = v.dataAs<float>();
  std::mt19937 rng(1);
  std::normal_distribution<float> n(5.f, 1.f);
  for (std::int64_t i = 0; i < v.voxelCount(); ++i) p[i] = n(rng);
  TransferFunction tf = autoTransferFunction(v);
  ASSERT_GE(tf.bands.size(), 1u);
  EXPECT_GT(tf.evaluate(5.f).a, 0.f);
}

TEST(AutoTf, RealHeadCtFindsSoftTissueAndBone) {
  auto path = test::dataPath("ct/invesalius_cranium0051_head_ct_hu.nii.gz");
  LL_REQUIRE_DATA(path);
  Volume v = io::readVolume(path);
  TransferFunction tf = autoTransferFunction(v);
  SCOPED_TRACE(tf.description);
  // Soft tissue: a band whose plateau holds ~20 HU and lies within -60..100 HU.
  const Band* soft = plateauBand(tf, 20);
  ASSERT_NE(soft, nullptr);
  EXPECT_GE(soft->shape.b1, -60.f);
  EXPECT_LE(soft->shape.b2, 100.f);
  // Soft tissue's ramp ends below bone; it does not reach into the bone plateau.
  EXPECT_LT(soft->shape.b3, 300.f);
  // Bone: the last band is a dense tail starting above soft tissue with its plateau from a few
  // hundred HU (CT-Bone's knee is at 641 HU) to well above 1000 HU.
  const Band& bone = tf.bands.back();
  EXPECT_EQ(bone.name, "dense");
  EXPECT_GT(bone.shape.b0, 80.f);
  EXPECT_LT(bone.shape.b0, 300.f);
  EXPECT_GT(bone.shape.b1, 300.f);
  EXPECT_LT(bone.shape.b1, 800.f);
  EXPECT_GT(bone.shape.b2, 1000.f);
  EXPECT_GT(tf.evaluate(1000).a, 0.5f);
  EXPECT_LT(tf.evaluate(60).a, 0.1f);
  EXPECT_GT(bone.shape.opacity, soft->shape.opacity);
  // Air is transparent.
  EXPECT_EQ(tf.evaluate(-1000).a, 0.f);
  EXPECT_EQ(tf.evaluate(-500).a, 0.f);
}

TEST(AutoTf, RealColin27T1FindsBrainAndLeavesNoiseTransparent) {
  auto path = test::dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
  LL_REQUIRE_DATA(path);
  Volume v = io::readVolume(path);
  TransferFunction tf = autoTransferFunction(v);
  SCOPED_TRACE(tf.description);
  // Grey matter (~84) and white matter (~112) lie on plateaus; the zero background and the
  // noise around the head (8..24) are transparent.
  EXPECT_NE(plateauBand(tf, 85), nullptr);
  EXPECT_NE(plateauBand(tf, 112), nullptr);
  for (float x : {0.f, 10.f, 16.f, 24.f}) EXPECT_EQ(tf.evaluate(x).a, 0.f) << x;
}

}  // namespace
}  // namespace ll
