// Every volume in shared/data reads with the dims, type, spacing and orientation SOURCES.md gives.
#include <gtest/gtest.h>

#include <cstring>

#include <regex>

#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;

namespace {

struct Expect {
  const char* path;
  Dims dims;
  const char* type;      // Volume type after reading
  const char* storedAs;  // the file's type
  Vec3 spacing;
  const char* orientation;
  double tolSpacing = 1e-4;
};

const Expect kTable[] = {
    {"ct/invesalius_cranium0051_head_ct_hu.nii.gz", {256, 256, 108}, "int16", "int16", {0.9570312, 0.9570312, 1.5}, "LAS"},
    {"ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz", {512, 611, 56}, "int16", "int16", {0.4883, 0.4883, 2.6198}, "LAS", 1e-3},
    {"mri/chris_t1_head_with_skull.nii.gz", {188, 256, 190}, "uint8", "uint8", {0.88, 0.88, 0.88}, "RAS"},
    {"mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz", {181, 217, 181}, "uint8", "uint8", {1, 1, 1}, "RAS"},
    {"mri/stroke_flair_brain_gzip_oblique.nrrd", {124, 160, 140}, "uint8", "uint8", {1, 1, 1}, "RAS", 2e-2},
    {"mri/HeadMRVolume.mhd", {48, 62, 42}, "uint8", "uint8", {4, 4, 4}, "LPS"},
    {"groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz", {91, 109, 91}, "int16", "int16", {2, 2, 2}, "LAS"},
    {"groundtruth/skullstrip/mni152_t1_2mm_brain_mask.nii.gz", {91, 109, 91}, "float32", "float64", {2, 2, 2}, "LAS"},
    {"groundtruth/skullstrip/colin27_ch2bet_brain.nii.gz", {181, 217, 181}, "uint8", "uint8", {1, 1, 1}, "RAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz", {91, 109, 91}, "float32", "float32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_Mask.nii.gz", {91, 109, 91}, "float32", "float32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz", {91, 109, 91}, "int32", "int32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_pveseg.nii.gz", {91, 109, 91}, "int32", "int32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_pve_0.nii.gz", {91, 109, 91}, "float32", "float32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_pve_1.nii.gz", {91, 109, 91}, "float32", "float32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_pve_2.nii.gz", {91, 109, 91}, "float32", "float32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_mixeltype.nii.gz", {91, 109, 91}, "int32", "int32", {2, 2, 2}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_FAST_seg.nii.gz", {182, 218, 182}, "int32", "int32", {1, 1, 1}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_FAST_pveseg.nii.gz", {182, 218, 182}, "int32", "int32", {1, 1, 1}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_FAST_pve_0.nii.gz", {182, 218, 182}, "float32", "float32", {1, 1, 1}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_FAST_pve_1.nii.gz", {182, 218, 182}, "float32", "float32", {1, 1, 1}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_FAST_pve_2.nii.gz", {182, 218, 182}, "float32", "float32", {1, 1, 1}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_Mask.nii.gz", {182, 218, 182}, "float32", "float32", {1, 1, 1}, "LAS"},
    {"groundtruth/tissue/mni152_1mm_fast/fsl_MNI152_T1_1mm_brain.nii.gz", {182, 218, 182}, "int16", "int16", {1, 1, 1}, "LPS"},
    {"groundtruth/tissue/icbm2009a_sym_priors/mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz", {197, 233, 189}, "uint8", "uint8", {1, 1, 1}, "RAS"},
    {"groundtruth/tissue/icbm2009a_sym_priors/mni_icbm152_gm_tal_nlin_sym_09a_converted.nii.gz", {197, 233, 189}, "uint8", "uint8", {1, 1, 1}, "RAS"},
    {"groundtruth/tissue/icbm2009a_sym_priors/mni_icbm152_wm_tal_nlin_sym_09a_converted.nii.gz", {197, 233, 189}, "uint8", "uint8", {1, 1, 1}, "RAS"},
};

class RealData : public ::testing::TestWithParam<Expect> {};

}  // namespace

TEST_P(RealData, ReadsWithTheStatedGeometry) {
  const Expect& e = GetParam();
  const auto p = test::dataPath(e.path);
  LL_REQUIRE_DATA(p);
  Volume v = io::readVolume(p);
  EXPECT_EQ(v.dims(), e.dims);
  EXPECT_EQ(voxelTypeName(v.type()), e.type);
  EXPECT_EQ(v.meta().at("stored_as"), e.storedAs);
  const Vec3 s = v.spacing();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i], e.spacing[i], e.tolSpacing) << "axis " << i;
  EXPECT_EQ(v.orientationCode(), e.orientation);
  EXPECT_EQ(v.meta().count("geometry_note"), 0u) << v.meta()["geometry_note"];
  if (std::string(e.path).find("tiltcorrected") != std::string::npos) {
    EXPECT_EQ(v.meta().at("geometry_source"), "qform (sform is sheared)");
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealData, ::testing::ValuesIn(kTable), [](const auto& info) {
  std::string n = std::filesystem::path(info.param.path).filename().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

TEST(RealDataGeometry, ValueRangesFromSources) {
  struct R { const char* path; double lo, hi; };
  for (const R& r : {R{"ct/invesalius_cranium0051_head_ct_hu.nii.gz", -1024, 2986},
                     R{"groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz", 0, 9968},
                     R{"groundtruth/skullstrip/mni152_t1_2mm_brain_mask.nii.gz", 0, 1},
                     R{"groundtruth/skullstrip/colin27_ch2bet_brain.nii.gz", 0, 133}}) {
    const auto p = test::dataPath(r.path);
    if (!std::filesystem::exists(p)) continue;
    const ValueRange vr = io::readVolume(p).valueRange();
    EXPECT_EQ(vr.min, r.lo) << r.path;
    EXPECT_EQ(vr.max, r.hi) << r.path;
  }
}

// The LPS qform-only FSL brain lies on the same world grid as the LAS sform FAST labels.
TEST(RealDataGeometry, LpsQformAndLasSformFilesShareTheWorldGrid) {
  const auto a = test::dataPath("groundtruth/tissue/mni152_1mm_fast/fsl_MNI152_T1_1mm_brain.nii.gz");
  const auto b = test::dataPath("groundtruth/tissue/mni152_1mm_fast/MNI152_T1_1mm_Brain_Mask.nii.gz");
  LL_REQUIRE_DATA(a);
  LL_REQUIRE_DATA(b);
  Volume lps = io::readVolume(a), las = io::readVolume(b);
  EXPECT_EQ(lps.meta().at("geometry_source"), "qform");
  EXPECT_EQ(las.meta().at("geometry_source"), "sform");
  const Box ba = lps.worldBounds(), bb = las.worldBounds();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ba.lo[i], bb.lo[i], 1e-3) << i;
    EXPECT_NEAR(ba.hi[i], bb.hi[i], 1e-3) << i;
  }
  // And the brain lies inside FSL's brain mask where both say "brain" (99.7 % per SOURCES).
  const Mat4 maskFromWorld = las.voxelFromWorld();
  std::int64_t inside = 0, total = 0;
  for (std::int64_t k = 0; k < lps.dims().z; k += 3)
    for (std::int64_t j = 0; j < lps.dims().y; j += 3)
      for (std::int64_t i = 0; i < lps.dims().x; i += 3) {
        if (lps.valueAt(i, j, k) <= 0) continue;
        const Vec3 w = lps.worldFromVoxel().transformPoint({double(i), double(j), double(k)});
        const Vec3 m = maskFromWorld.transformPoint(w);
        const auto mi = std::int64_t(std::lround(m.x)), mj = std::int64_t(std::lround(m.y)), mk = std::int64_t(std::lround(m.z));
        ++total;
        if (mi >= 0 && mj >= 0 && mk >= 0 && mi < las.dims().x && mj < las.dims().y && mk < las.dims().z &&
            las.valueAt(mi, mj, mk) > 0.5)
          ++inside;
      }
  ASSERT_GT(total, 1000);
  EXPECT_GT(double(inside) / double(total), 0.99);
}

TEST(RealDataGeometry, SformOnlyColin27HasMniOrigin) {
  const auto p = test::dataPath("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
  LL_REQUIRE_DATA(p);
  Volume v = io::readVolume(p);
  EXPECT_EQ(v.meta().at("geometry_source"), "sform");
  const Vec3 o = v.worldFromVoxel().transformPoint({0, 0, 0});
  EXPECT_NEAR(o.x, -90, 1e-4);
  EXPECT_NEAR(o.y, -125, 1e-4);
  EXPECT_NEAR(o.z, -71, 1e-4);
}

TEST(RealDataGeometry, ObliqueNrrdMatchesItsHeaderInRas) {
  const auto p = test::dataPath("mri/stroke_flair_brain_gzip_oblique.nrrd");
  LL_REQUIRE_DATA(p);
  // Parse the header's own numbers (LPS) and convert to RAS by negating x and y.
  const std::string text = test::readAll(p).substr(0, 2000);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(space directions: \(([^)]*)\) \(([^)]*)\) \(([^)]*)\))")));
  Mat4 expect = Mat4::identity();
  for (int c = 0; c < 3; ++c) {
    std::stringstream ss(m[c + 1].str());
    std::string tok;
    for (int r = 0; r < 3 && std::getline(ss, tok, ','); ++r) expect.m[r][c] = (r < 2 ? -1 : 1) * std::stod(tok);
  }
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(space origin: \(([^)]*)\))")));
  {
    std::stringstream ss(m[1].str());
    std::string tok;
    for (int r = 0; r < 3 && std::getline(ss, tok, ','); ++r) expect.m[r][3] = (r < 2 ? -1 : 1) * std::stod(tok);
  }
  Volume v = io::readVolume(p);
  EXPECT_LT(test::maxAffineDiff(v.worldFromVoxel(), expect), 1e-9);
  EXPECT_EQ(v.meta().at("format"), "nrrd");
  // Voxels: the gzip payload decodes in full (FLAIR brain: non-zero inside, 0 outside).
  const ValueRange r = v.valueRange();
  EXPECT_EQ(r.min, 0);
  EXPECT_GT(r.max, 100);
  EXPECT_EQ(v.storedAt(0), 0);
}

TEST(RealDataGeometry, MetaImageDetachedHeader) {
  const auto p = test::dataPath("mri/HeadMRVolume.mhd");
  LL_REQUIRE_DATA(p);
  Volume v = io::readVolume(p);
  // No orientation in the header: ITK's identity direction is LPS; origin 0.
  EXPECT_EQ(v.worldFromVoxel().m[0][0], -4.0);
  EXPECT_EQ(v.worldFromVoxel().m[1][1], -4.0);
  EXPECT_EQ(v.worldFromVoxel().m[2][2], 4.0);
  // The raw bytes equal the voxels.
  const std::string raw = test::readAll(test::dataPath("mri/HeadMRVolume.raw"));
  ASSERT_EQ(raw.size(), std::size_t(v.voxelCount()));
  EXPECT_EQ(std::memcmp(raw.data(), v.data(), raw.size()), 0);
}

TEST(InstalledPackages, Colin27FromMricronData) {
  const std::filesystem::path p = "/usr/share/mricron/templates/ch2.nii.gz";
  LL_REQUIRE_DATA(p);
  Volume v = io::readVolume(p);
  EXPECT_EQ(v.dims(), (Dims{181, 217, 181}));
  EXPECT_EQ(v.type(), VoxelType::UInt8);
  EXPECT_EQ(v.orientationCode(), "RAS");
  EXPECT_EQ(v.valueRange().max, 254);
}
