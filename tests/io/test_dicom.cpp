// DICOM: the gantry-tilted GE series lands where dcm2niix put it; single slices; series choice.
#include <gtest/gtest.h>

#include <cstring>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;

TEST(Dicom, GantryTiltedSeriesIsResampledAndLandsOnDcm2niix) {
  const auto dir = test::dataPath("dicom/ct_head_ge_gantry_tilt");
  const auto ref = test::dataPath("ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz");
  LL_REQUIRE_DATA(dir);
  LL_REQUIRE_DATA(ref);
  Volume v = io::readVolume(dir);
  ASSERT_TRUE(v.meta().count("dicom_tilt")) << "tilt must be reported, never silently skewed";
  EXPECT_NE(v.meta().at("dicom_tilt").find("18.5"), std::string::npos) << v.meta().at("dicom_tilt");
  EXPECT_EQ(v.type(), VoxelType::Int16);
  EXPECT_EQ(v.meta().at("modality"), "CT");
  // Orthogonal grid.
  const Mat4& m = v.worldFromVoxel();
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) EXPECT_NEAR(dot(m.column(a), m.column(b)), 0.0, 1e-9);
  Volume r = io::readVolume(ref);
  std::int64_t na = 0, nb = 0;
  const Vec3 ca = test::centroidAbove(v, 300, &na), cb = test::centroidAbove(r, 300, &nb);
  EXPECT_LT(length(ca - cb), 1.0) << "ours " << ca.x << "," << ca.y << "," << ca.z << " dcm2niix " << cb.x << ","
                                  << cb.y << "," << cb.z;
  // Bone volume agrees too (mL), within 3 %.
  const double va = double(na) * v.spacing().x * v.spacing().y * v.spacing().z / 1000;
  const double vb = double(nb) * r.spacing().x * r.spacing().y * r.spacing().z / 1000;
  EXPECT_NEAR(va / vb, 1.0, 0.03) << va << " mL vs " << vb << " mL";
}

TEST(Dicom, TiltedSeriesCanBeRefused) {
  const auto dir = test::dataPath("dicom/ct_head_ge_gantry_tilt");
  LL_REQUIRE_DATA(dir);
  io::ReadOptions opt;
  opt.dicomRefuseResample = true;
  test::inputErrorOf([&] { io::readVolume(dir, opt); }, "GantryDetectorTilt");
}

TEST(Dicom, SingleSlicesReadInEveryTransferSyntax) {
  const auto dir = test::dataPath("dicom/pydicom_single_slices");
  LL_REQUIRE_DATA(dir);
  Volume ct = io::readVolume(dir / "CT_small.dcm");
  EXPECT_EQ(ct.dims(), (Dims{128, 128, 1}));
  EXPECT_EQ(ct.meta().at("modality"), "CT");
  Volume le = io::readVolume(dir / "MR_small.dcm");
  EXPECT_EQ(le.dims(), (Dims{64, 64, 1}));
  for (const char* f : {"MR_small_implicit.dcm", "MR_small_bigendian.dcm"}) {
    Volume o = io::readVolume(dir / f);
    ASSERT_EQ(o.dims(), le.dims()) << f;
    ASSERT_EQ(o.type(), le.type()) << f;
    EXPECT_EQ(std::memcmp(o.data(), le.data(), le.byteSize()), 0) << f << ": same pixels as explicit LE";
    EXPECT_LT(test::maxAffineDiff(o.worldFromVoxel(), le.worldFromVoxel()), 1e-6) << f;
  }
}

TEST(Dicom, TwoSeriesAreListedAndOneIsChosenByIndex) {
  const auto dir = test::twoSeriesFolder();
  if (dir.empty()) GTEST_SKIP() << "missing test data: the GE tilted series or pydicom's CT_small";
  const std::string w = test::inputErrorOf([&] { io::readVolume(dir); }, "DICOM series");
  EXPECT_NE(w.find("found 2"), std::string::npos) << w;
  EXPECT_NE(w.find("[0]"), std::string::npos) << w;
  EXPECT_NE(w.find("[1]"), std::string::npos) << w;
  EXPECT_EQ(w.find('\n'), std::string::npos);
  io::ReadOptions opt;
  std::int64_t zs[2];
  for (int i = 0; i < 2; ++i) {
    opt.dicomSeries = std::to_string(i);
    zs[i] = io::readVolume(dir, opt).dims().x;
  }
  EXPECT_EQ(std::min(zs[0], zs[1]), 128);  // CT_small
  EXPECT_GE(std::max(zs[0], zs[1]), 511);  // the GE slices (512 wide, resampled)
}
