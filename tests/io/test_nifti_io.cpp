// NIfTI: write/read round trips with analytic geometry, sform/qform choice, scl_* handling.
// (nibabel-written files: test_nifti_battery.cpp; 4-D, pairs and refusals: test_nifti_frames.cpp.)
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>

#include "io/nifti_header.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;

namespace {

Mat4 obliqueAffine() {
  // 20 deg about z, 10 deg about x, spacing 0.8 x 1.2 x 2.5, LAS-ish sign on x.
  const double a = 20 * M_PI / 180, b = 10 * M_PI / 180;
  Mat4 rz = Mat4::identity(), rx = Mat4::identity();
  rz.m[0][0] = std::cos(a); rz.m[0][1] = -std::sin(a); rz.m[1][0] = std::sin(a); rz.m[1][1] = std::cos(a);
  rx.m[1][1] = std::cos(b); rx.m[1][2] = -std::sin(b); rx.m[2][1] = std::sin(b); rx.m[2][2] = std::cos(b);
  Mat4 m = rz * rx * Mat4::scale({-0.8, 1.2, 2.5});
  m.m[0][3] = 12.5; m.m[1][3] = -40.25; m.m[2][3] = 7.0;
  return m;
}

Volume ramp(VoxelType t, Dims d) {
  Volume v(d, t, obliqueAffine());
  dispatchVoxelType(t, [&](auto tag) {
    using T = decltype(tag);
    T* p = v.dataAs<T>();
    for (std::int64_t i = 0; i < d.count(); ++i) p[i] = T((i * 7) % 200);
  });
  return v;
}

// Patches a header field of an uncompressed .nii in place.
template <class T>
void patch(const std::filesystem::path& p, std::size_t off, T value) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(std::streamoff(off));
  f.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

TEST(NiftiIo, RoundTripKeepsValuesAndObliqueGeometry) {
  const auto dir = test::scratchDir();
  for (VoxelType t : {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Int32, VoxelType::Float32}) {
    Volume v = ramp(t, {7, 5, 3});
    const auto p = dir / ("rt_" + std::string(voxelTypeName(t)) + ".nii.gz");
    io::writeVolume(v, p);
    Volume r = io::readVolume(p);
    EXPECT_EQ(r.type(), t);
    EXPECT_EQ(r.dims(), v.dims());
    EXPECT_LT(test::maxAffineDiff(r.worldFromVoxel(), v.worldFromVoxel()), 1e-5);
    EXPECT_EQ(r.meta().at("geometry_source"), "sform");
    EXPECT_EQ(r.meta().at("nifti_qform_code"), "1");  // not sheared: the qform is written too
    for (std::int64_t i = 0; i < v.voxelCount(); ++i) ASSERT_EQ(r.storedAt(i), v.storedAt(i)) << i;
  }
}

TEST(NiftiIo, QformIsWrittenAsTheRigidPartOfTheAffine) {
  const auto p = test::scratchDir() / "q.nii";
  Volume v = ramp(VoxelType::Int16, {4, 4, 4});
  io::writeVolume(v, p);
  const auto h = io::detail::readNiftiHeader(p);
  EXPECT_EQ(h.qformCode, 1);
  EXPECT_EQ(h.sformCode, 1);
  EXPECT_LT(test::maxAffineDiff(io::detail::niftiQform(h), v.worldFromVoxel()), 1e-5);
  EXPECT_DOUBLE_EQ(h.pixdim[0], -1.0);  // the x flip makes the determinant negative: qfac = -1
}

TEST(NiftiIo, SformWinsWhenItsCodeIsPositiveElseQform) {
  const auto dir = test::scratchDir();
  const auto p = dir / "choice.nii";
  Volume v = ramp(VoxelType::UInt8, {4, 4, 4});
  io::writeVolume(v, p);
  // Move the sform 10 mm along x: the standard says the sform is used (sform_code 1 > 0).
  float sx = 0;
  { std::ifstream f(p, std::ios::binary); f.seekg(280 + 12); f.read(reinterpret_cast<char*>(&sx), 4); }
  patch<float>(p, 280 + 12, sx + 10.0f);
  Volume a = io::readVolume(p);
  EXPECT_NEAR(a.worldFromVoxel().m[0][3], v.worldFromVoxel().m[0][3] + 10.0, 1e-4);
  EXPECT_EQ(a.meta().at("geometry_source"), "sform");
  // sform_code 0: the qform is used.
  patch<std::int16_t>(p, 254, 0);
  Volume b = io::readVolume(p);
  EXPECT_NEAR(b.worldFromVoxel().m[0][3], v.worldFromVoxel().m[0][3], 1e-4);
  EXPECT_EQ(b.meta().at("geometry_source"), "qform");
  // both 0: nibabel's pixdim affine, x flipped, the grid's centre (1.5, 1.5, 1.5) at the origin.
  patch<std::int16_t>(p, 252, 0);
  Volume c = io::readVolume(p);
  EXPECT_EQ(c.meta().at("geometry_source"), "pixdim");
  EXPECT_NEAR(c.worldFromVoxel().m[0][0], -0.8, 1e-6);
  EXPECT_NEAR(c.worldFromVoxel().m[1][1], 1.2, 1e-6);
  EXPECT_NEAR(c.worldFromVoxel().m[2][2], 2.5, 1e-6);
  EXPECT_NEAR(c.worldFromVoxel().m[0][3], 1.2, 1e-6);
  EXPECT_NEAR(c.worldFromVoxel().m[1][3], -1.8, 1e-6);
  EXPECT_NEAR(c.worldFromVoxel().m[2][3], -3.75, 1e-6);
  const Vec3 centre = c.worldFromVoxel().transformPoint({1.5, 1.5, 1.5});
  EXPECT_NEAR(length(centre), 0.0, 1e-9);
}

TEST(NiftiIo, SlopeAndInterceptGiveRealValues) {
  const auto dir = test::scratchDir();
  // int16 with slope 0.5, intercept -100: stays int16, rescale carried on the Volume.
  Volume v(Dims{3, 2, 2}, VoxelType::Int16, Mat4::scale({1, 1, 1}));
  for (int i = 0; i < 12; ++i) v.dataAs<std::int16_t>()[i] = std::int16_t(i * 100 - 300);
  v.setRescale(0.5, -100);
  io::writeVolume(v, dir / "s.nii.gz");
  Volume r = io::readVolume(dir / "s.nii.gz");
  EXPECT_EQ(r.type(), VoxelType::Int16);
  EXPECT_DOUBLE_EQ(r.slope(), 0.5);
  EXPECT_DOUBLE_EQ(r.intercept(), -100);
  for (int i = 0; i < 12; ++i) EXPECT_DOUBLE_EQ(r.valueAt(i), 0.5 * (i * 100 - 300) - 100) << i;
}

TEST(NiftiIo, IntegerInterceptIsBakedIntoIntegerVoxels) {
  const auto dir = test::scratchDir();
  // uint16 CT with intercept -1024 (a common DICOM-to-NIfTI result): comes back int16 HU.
  Volume v(Dims{4, 1, 1}, VoxelType::UInt16);
  const std::uint16_t raw[4] = {0, 1024, 2048, 4095};
  std::memcpy(v.data(), raw, sizeof(raw));
  v.setRescale(1.0, -1024);
  io::writeVolume(v, dir / "hu.nii.gz");
  Volume r = io::readVolume(dir / "hu.nii.gz");
  EXPECT_EQ(r.type(), VoxelType::Int16);
  EXPECT_EQ(r.slope(), 1.0);
  EXPECT_EQ(r.intercept(), 0.0);
  EXPECT_EQ(r.storedAt(0), -1024);
  EXPECT_EQ(r.storedAt(1), 0);
  EXPECT_EQ(r.storedAt(3), 3071);
  EXPECT_TRUE(r.meta().count("rescale_baked"));
}

TEST(NiftiIo, IntegerInterceptWidensNarrowVoxels) {
  // uint8 + intercept -100 spans -100..155: no longer uint8, so a wider int16 copy (the
  // uint16 -> int16 case above converts in place).
  const auto dir = test::scratchDir();
  Volume v(Dims{3, 1, 1}, VoxelType::UInt8);
  const std::uint8_t raw[3] = {0, 100, 255};
  std::memcpy(v.data(), raw, sizeof(raw));
  v.setRescale(1.0, -100);
  io::writeVolume(v, dir / "u8.nii.gz");
  Volume r = io::readVolume(dir / "u8.nii.gz");
  EXPECT_EQ(r.type(), VoxelType::Int16);
  EXPECT_EQ(r.intercept(), 0.0);
  EXPECT_EQ(r.storedAt(0), -100);
  EXPECT_EQ(r.storedAt(1), 0);
  EXPECT_EQ(r.storedAt(2), 155);
  EXPECT_EQ(r.meta().at("format"), "nifti1");  // the meta data come along
}

TEST(NiftiIo, Float64AndInt8AreConvertedAndRecorded) {
  const auto dir = test::scratchDir();
  Volume v(Dims{2, 2, 2}, VoxelType::Int16);
  io::writeVolume(v, dir / "t.nii");
  // Rewrite as float64 by hand: datatype 64, bitpix 64, 8 doubles.
  std::string bytes = test::readAll(dir / "t.nii").substr(0, 352);
  std::int16_t dt = 64, bp = 64;
  std::memcpy(bytes.data() + 70, &dt, 2);
  std::memcpy(bytes.data() + 72, &bp, 2);
  for (int i = 0; i < 8; ++i) {
    double d = i * 0.25 - 1;
    bytes.append(reinterpret_cast<const char*>(&d), 8);
  }
  test::writeText(dir / "f64.nii", bytes);
  Volume r = io::readVolume(dir / "f64.nii");
  EXPECT_EQ(r.type(), VoxelType::Float32);
  EXPECT_EQ(r.meta().at("stored_as"), "float64");
  EXPECT_FLOAT_EQ(float(r.storedAt(5)), 0.25f);
  // int8 -> int16.
  std::string b8 = bytes.substr(0, 352);
  dt = 256; bp = 8;
  std::memcpy(b8.data() + 70, &dt, 2);
  std::memcpy(b8.data() + 72, &bp, 2);
  for (int i = 0; i < 8; ++i) b8.push_back(char(-100 + i));
  test::writeText(dir / "i8.nii", b8);
  Volume r8 = io::readVolume(dir / "i8.nii");
  EXPECT_EQ(r8.type(), VoxelType::Int16);
  EXPECT_EQ(r8.meta().at("stored_as"), "int8");
  EXPECT_EQ(r8.storedAt(0), -100);
  EXPECT_EQ(r8.storedAt(7), -93);
}

TEST(NiftiIo, ConvertToRawAndBackKeepsEverything) {
  const auto dir = test::scratchDir();
  Volume v = ramp(VoxelType::Int16, {6, 5, 4});
  io::writeVolume(v, dir / "x.raw");
  ASSERT_TRUE(std::filesystem::exists(dir / "x.raw.json"));
  Volume r = io::readVolume(dir / "x.raw");
  EXPECT_EQ(r.type(), VoxelType::Int16);
  EXPECT_LT(test::maxAffineDiff(r.worldFromVoxel(), v.worldFromVoxel()), 1e-12);
  for (std::int64_t i = 0; i < v.voxelCount(); ++i) ASSERT_EQ(r.storedAt(i), v.storedAt(i));
}

TEST(NiftiIo, NrrdAndMhaRoundTripThroughItk) {
  const auto dir = test::scratchDir();
  Volume v = ramp(VoxelType::Float32, {5, 4, 3});
  for (const char* ext : {".nrrd", ".mha"}) {
    const auto p = dir / (std::string("x") + ext);
    io::writeVolume(v, p);
    Volume r = io::readVolume(p);
    EXPECT_EQ(r.type(), VoxelType::Float32) << ext;
    EXPECT_LT(test::maxAffineDiff(r.worldFromVoxel(), v.worldFromVoxel()), 1e-6) << ext;
    for (std::int64_t i = 0; i < v.voxelCount(); ++i) ASSERT_EQ(r.storedAt(i), v.storedAt(i)) << ext;
  }
}
