// DICOM multi-frame objects (enhanced MR/CT phantoms written by pydicom, pydicom's RT Dose) and
// truncated pixel data (an InputError with both byte counts, never a padded image).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "dicom_test_util.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

Vec3 rasFromLps(const Vec3& p) { return {-p.x, -p.y, p.z}; }

// Writes dicom_reference.py's phantoms into a fresh scratch folder (empty path: skip, why set).
fs::path phantoms(std::string& why) {
  const fs::path dir = test::scratchDir() / "phantoms";
  const auto r = test::runDicomHelper("phantoms '" + dir.string() + "'");
  if (r.code != 0) {
    why = "cannot write the pydicom phantoms (" + r.out + ")";
    return {};
  }
  return dir;
}

#define LL_REQUIRE_PHANTOMS(dir)            \
  std::string dir##_why;                    \
  const fs::path dir = phantoms(dir##_why); \
  if (dir.empty()) GTEST_SKIP() << dir##_why

void expectEnhancedMr(const Volume& v, int t, const char* what) {
  ASSERT_EQ(v.dims(), (Dims{12, 8, 5})) << what;
  EXPECT_EQ(v.meta().at("frames"), "2") << what;
  EXPECT_EQ(v.meta().at("dicom_frames"), "10") << what;
  EXPECT_EQ(v.meta().at("frame"), std::to_string(t)) << what;
  EXPECT_EQ(v.meta().count("dicom_tilt"), 0u) << what << ": evenly spaced frames need no resampling";
  EXPECT_NE(v.meta().at("geometry_source").find("functional groups"), std::string::npos) << what;
  EXPECT_NE(v.meta().at("rescale_source").find("PixelValueTransformation"), std::string::npos) << what;
  EXPECT_EQ(v.meta().at("modality"), "MR");
  // Geometry: rows along (cos 30, sin 30, 0) LPS, 0.8 mm columns, 0.9 mm rows, 2.5 mm slices.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const Mat4& m = v.worldFromVoxel();
  const Vec3 e1 = rasFromLps(Vec3{c, s, 0} * 0.8), e2 = rasFromLps(Vec3{-s, c, 0} * 0.9),
             e3 = Vec3{0, 0, 2.5};
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(m.m[r][0], e1[r], 1e-6) << what;
    EXPECT_NEAR(m.m[r][1], e2[r], 1e-6) << what;
    EXPECT_NEAR(m.m[r][2], e3[r], 1e-6) << what;
  }
  const Vec3 o = rasFromLps(Vec3{-40, 12.5, 30});
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(m.m[r][3], o[r], 1e-6) << what;
  // Every voxel: 1000 t + 100 k + 10 j + i, although frames are stored shuffled with a per-frame
  // RescaleSlope (1, 0.5, 0.25) and RescaleIntercept (0, -50, -100, -150).
  std::int64_t bad = 0;
  for (std::int64_t k = 0; k < 5; ++k)
    for (std::int64_t j = 0; j < 8; ++j)
      for (std::int64_t i = 0; i < 12; ++i)
        if (v.valueAt(i, j, k) != double(1000 * t + 100 * k + 10 * j + i)) ++bad;
  EXPECT_EQ(bad, 0) << what << ": first voxel " << v.valueAt(0, 0, 0);
}

}  // namespace

TEST(DicomMultiFrame, EnhancedMrReadsEachStackWithPerFrameGeometryAndRescale) {
  LL_REQUIRE_PHANTOMS(dir);
  const fs::path file = dir / "enhanced_mr_4d.dcm";
  io::ReadOptions opt;
  expectEnhancedMr(io::readVolume(file, opt), 0, "file, frame 0");
  opt.frame = 1;
  expectEnhancedMr(io::readVolume(file, opt), 1, "file, frame 1");
  // A folder holding the one multi-frame file reads the same.
  const fs::path folder = dir / "folder";
  fs::create_directories(folder);
  fs::copy_file(file, folder / "IM0001");
  expectEnhancedMr(io::readVolume(folder, opt), 1, "folder, frame 1");
  opt.frame = 2;
  const std::string w = test::inputErrorOf([&] { io::readVolume(file, opt); }, "--frame");
  EXPECT_NE(w.find("0..1"), std::string::npos) << w;
}

TEST(DicomMultiFrame, UnevenEnhancedCtIsResampledOrRefused) {
  LL_REQUIRE_PHANTOMS(dir);
  const fs::path file = dir / "enhanced_ct_uneven.dcm";
  Volume v = io::readVolume(file);
  ASSERT_TRUE(v.meta().count("dicom_tilt"));
  EXPECT_NE(v.meta().at("dicom_tilt").find("uneven slice spacing 2..3"), std::string::npos)
      << v.meta().at("dicom_tilt");
  EXPECT_EQ(v.meta().at("frames"), "1");
  EXPECT_EQ(v.type(), VoxelType::Int16);
  // Frames at z = 0, 2, 4, 7, 9, 11 mm onto 2 mm slices at z = 0..10; HU = 10 z + i is linear, so
  // the resampled values are exact: 20 k + i (the shared rescale takes off 1024).
  ASSERT_EQ(v.dims(), (Dims{6, 4, 6}));
  EXPECT_NEAR(v.spacing().x, 0.5, 1e-9);
  EXPECT_NEAR(v.spacing().z, 2.0, 1e-9);
  EXPECT_NEAR(v.worldFromVoxel().m[2][3], 0.0, 1e-9);
  std::int64_t bad = 0;
  for (std::int64_t k = 0; k < 6; ++k)
    for (std::int64_t j = 0; j < 4; ++j)
      for (std::int64_t i = 0; i < 6; ++i)
        if (v.valueAt(i, j, k) != double(20 * k + i)) ++bad;
  EXPECT_EQ(bad, 0) << "voxel (1,0,3): " << v.valueAt(1, 0, 3);
  io::ReadOptions refuse;
  refuse.dicomRefuseResample = true;
  test::inputErrorOf([&] { io::readVolume(file, refuse); }, "ImagePositionPatient");
}

TEST(DicomMultiFrame, FrameWithoutPlanePositionIsAnInputError) {
  LL_REQUIRE_PHANTOMS(dir);
  const std::string w = test::inputErrorOf([&] { io::readVolume(dir / "enhanced_ct_no_position.dcm"); },
                                           "PlanePositionSequence");
  EXPECT_NE(w.find("frame 2"), std::string::npos) << w;
}

// GDCM 3.0's own geometry code asserts (aborts the process) on an empty functional-group macro;
// we check the groups first.
TEST(DicomMultiFrame, EmptyFunctionalGroupMacroIsAnInputErrorNotAnAbort) {
  LL_REQUIRE_PHANTOMS(dir);
  const std::string w = test::inputErrorOf([&] { io::readVolume(dir / "enhanced_ct_empty_orientation.dcm"); },
                                           "PlaneOrientationSequence");
  EXPECT_NE(w.find("empty sequence (shared)"), std::string::npos) << w;
}

TEST(DicomMultiFrame, RtDoseIsAVolumeOnItsGridFrameOffsets) {
  LL_REQUIRE_PYDICOM(files);
  for (const char* name : {"rtdose.dcm", "rtdose_expb.dcm", "rtdose_rle.dcm"}) {
    Volume v = io::readVolume(files / name);
    ASSERT_EQ(v.dims(), (Dims{10, 10, 15})) << name;
    EXPECT_EQ(v.meta().at("dicom_frames"), "15") << name;
    EXPECT_EQ(v.meta().at("modality"), "RTDOSE") << name;
    EXPECT_NE(v.meta().at("geometry_source").find("GridFrameOffsetVector"), std::string::npos) << name;
    EXPECT_EQ(v.meta().at("rescale_source"), "DoseGridScaling") << name;
    EXPECT_NEAR(v.spacing().x, 10, 1e-9) << name;
    EXPECT_NEAR(v.spacing().z, 5, 1e-9) << name;
    // IPP (189.43125, 199.43125, -761.87) LPS; offsets 0..70 mm along +z.
    EXPECT_NEAR(v.worldFromVoxel().m[0][3], -189.43125, 1e-6) << name;
    EXPECT_NEAR(v.worldFromVoxel().m[2][3], -761.87, 1e-6) << name;
    EXPECT_EQ(v.type(), VoxelType::Float32) << name << ": dose in Gy (stored x 1e-6)";
  }
}

TEST(DicomTruncated, PydicomTruncatedFileIsAnInputErrorWithBothByteCounts) {
  LL_REQUIRE_PYDICOM(files);
  const std::string w = test::inputErrorOf([&] { io::readVolume(files / "MR_truncated.dcm"); }, "PixelData");
  EXPECT_NE(w.find("expected 8192 bytes"), std::string::npos) << w;
  EXPECT_NE(w.find("got 8130"), std::string::npos) << w;
  // The CLI says it in one line and exits 2.
  const auto r = test::runCli("info " + (files / "MR_truncated.dcm").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("8130"), std::string::npos) << r.out;
  EXPECT_LE(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

// A shortened PixelData value (its length field says less than rows x columns x 2) in an explicit
// little-endian file made here from the shared MR_small.dcm.
TEST(DicomTruncated, ShortPixelDataLengthIsRefused) {
  const auto src = test::dataPath("dicom/pydicom_single_slices/MR_small.dcm");
  LL_REQUIRE_DATA(src);
  std::string bytes = test::readAll(src);
  const std::string tag("\xE0\x7F\x10\x00OW\0\0", 8);
  const std::size_t at = bytes.rfind(tag);
  ASSERT_NE(at, std::string::npos);
  std::uint32_t vl = 0;
  std::memcpy(&vl, bytes.data() + at + 8, 4);
  ASSERT_EQ(vl, 8192u);
  const std::uint32_t shortVl = 8000;
  std::memcpy(bytes.data() + at + 8, &shortVl, 4);
  bytes.resize(at + 12 + shortVl);
  const fs::path dst = test::scratchDir() / "short.dcm";
  test::writeBytes(dst, bytes.data(), bytes.size());
  const std::string w = test::inputErrorOf([&] { io::readVolume(dst); }, "PixelData");
  EXPECT_NE(w.find("expected 8192 bytes (Rows 64 x Columns 64 x NumberOfFrames 1 x SamplesPerPixel 1 x "
                   "BitsAllocated 16 / 8), got 8000"),
            std::string::npos)
      << w;
  // Cut mid-value, with the length field intact: GDCM would pad it; we measure the file.
  bytes = test::readAll(src);
  bytes.resize(at + 12 + 4096);
  test::writeBytes(dst, bytes.data(), bytes.size());
  const std::string w2 = test::inputErrorOf([&] { io::readVolume(dst); }, "PixelData");
  EXPECT_NE(w2.find("got 4096"), std::string::npos) << w2;
}

// Compressed syntaxes: a decoder failure is an InputError too, never a half-filled image.
TEST(DicomTruncated, UndecodableCompressedPixelDataIsAnInputError) {
  LL_REQUIRE_PYDICOM(files);
  const std::string w = test::inputErrorOf(
      [&] { io::readVolume(files / "JPEG2000-embedded-sequence-delimiter.dcm"); }, "PixelData");
  EXPECT_NE(w.find("1.2.840.10008.1.2.4.91"), std::string::npos) << w;
  // A multi-frame RLE dose grid cut in its last frames.
  std::string bytes = test::readAll(files / "rtdose_rle.dcm");
  bytes.resize(bytes.size() - 200);
  const fs::path dst = test::scratchDir() / "rle_cut.dcm";
  test::writeBytes(dst, bytes.data(), bytes.size());
  try {
    io::readVolume(dst);
    ADD_FAILURE() << "a cut RLE file must not read";
  } catch (const InputError& e) {
    SUCCEED() << e.what();
  }
}
