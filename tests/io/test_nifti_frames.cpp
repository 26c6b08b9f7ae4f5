// NIfTI phantoms made in code (no Python): 4-D frames, .hdr/.img pairs, 5-D and bad frames
// refused, NaN kept, truncation reported with byte counts, nibabel's pixdim fallback.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

template <class T>
void put(std::string& bytes, std::size_t off, T value) {
  std::memcpy(bytes.data() + off, &value, sizeof(T));
}

Mat4 someAffine() {
  Mat4 m = Mat4::scale({-0.5, 0.75, 2.0});
  m.m[0][3] = 10;
  m.m[1][3] = -20;
  m.m[2][3] = 30;
  return m;
}

// A 4-D int16 .nii of `frames` frames of 5x4x3: voxel i of frame t holds 1000 t + i.
fs::path fourD(const fs::path& dir, int frames, const std::string& name = "f.nii") {
  Volume v(Dims{5, 4, 3}, VoxelType::Int16, someAffine());
  io::writeVolume(v, dir / "tmp3d.nii");
  std::string bytes = test::readAll(dir / "tmp3d.nii").substr(0, 352);
  put<std::int16_t>(bytes, 40, 4);
  put<std::int16_t>(bytes, 48, std::int16_t(frames));
  for (int t = 0; t < frames; ++t)
    for (int i = 0; i < 60; ++i) {
      const auto x = std::int16_t(1000 * t + i);
      bytes.append(reinterpret_cast<const char*>(&x), 2);
    }
  test::writeText(dir / name, bytes);
  return dir / name;
}

void gzipTo(const std::string& bytes, const fs::path& out) {
  gzFile g = gzopen(out.string().c_str(), "wb");
  gzwrite(g, bytes.data(), unsigned(bytes.size()));
  gzclose(g);
}

}  // namespace

TEST(NiftiFrames, EachFrameReadsOnItsOwnAndMetaCountsThem) {
  const auto p = fourD(test::scratchDir(), 3);
  for (int t = 0; t < 3; ++t) {
    io::ReadOptions opt;
    opt.frame = t;
    Volume v = io::readVolume(p, opt);
    EXPECT_EQ(v.dims(), (Dims{5, 4, 3}));
    EXPECT_EQ(v.meta().at("frames"), "3");
    EXPECT_EQ(v.meta().at("frame"), std::to_string(t));
    EXPECT_LT(test::maxAffineDiff(v.worldFromVoxel(), someAffine()), 1e-6);
    for (int i = 0; i < 60; ++i) ASSERT_EQ(v.storedAt(i), 1000 * t + i) << "frame " << t << " voxel " << i;
  }
}

TEST(NiftiFrames, GzipFrameAndDefaultFrameZero) {
  const auto dir = test::scratchDir();
  const auto p = fourD(dir, 4);
  gzipTo(test::readAll(p), dir / "f.nii.gz");
  io::ReadOptions opt;
  opt.frame = 3;
  Volume v = io::readVolume(dir / "f.nii.gz", opt);
  EXPECT_EQ(v.storedAt(59), 3059);
  Volume v0 = io::readVolume(dir / "f.nii.gz");
  EXPECT_EQ(v0.storedAt(7), 7);
  EXPECT_EQ(v0.meta().at("frames"), "4");
}

TEST(NiftiFrames, FramePastTheCountNamesFrameCountAndRange) {
  const auto dir = test::scratchDir();
  const auto p = fourD(dir, 3);
  io::ReadOptions opt;
  opt.frame = 3;
  const std::string msg = test::inputErrorOf([&] { io::readVolume(p, opt); }, "--frame");
  EXPECT_NE(msg.find("0..2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 3-D volumes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got 3"), std::string::npos) << msg;
  opt.frame = -1;
  test::inputErrorOf([&] { io::readVolume(p, opt); }, "--frame");
  // A 3-D NIfTI holds frame 0 only; so does any other 3-D input (RAW here).
  Volume v(Dims{2, 2, 2}, VoxelType::UInt8);
  io::writeVolume(v, dir / "three.nii.gz");
  io::writeVolume(v, dir / "three.raw");
  opt.frame = 1;
  const std::string m3 = test::inputErrorOf([&] { io::readVolume(dir / "three.nii.gz", opt); }, "--frame");
  EXPECT_NE(m3.find("0..0"), std::string::npos) << m3;
  test::inputErrorOf([&] { io::readVolume(dir / "three.raw", opt); }, "--frame");
  EXPECT_EQ(io::readVolume(dir / "three.nii.gz").meta().count("frames"), 0u);
}

TEST(NiftiFrames, FiveDimensionsAreRefused) {
  const auto dir = test::scratchDir();
  const auto p = fourD(dir, 2);
  std::string bytes = test::readAll(p);
  put<std::int16_t>(bytes, 40, 5);
  put<std::int16_t>(bytes, 48, 1);
  put<std::int16_t>(bytes, 50, 2);  // dim[5] = 2: a vector image
  test::writeText(dir / "five.nii", bytes);
  const std::string msg = test::inputErrorOf([&] { io::readVolume(dir / "five.nii"); }, "dim[5..7]");
  EXPECT_NE(msg.find("[5, 5, 4, 3, 1, 2, 1, 1]"), std::string::npos) << msg;
}

TEST(NiftiFrames, TruncatedFourDNamesExpectedAndActualBytes) {
  const auto dir = test::scratchDir();
  const auto p = fourD(dir, 3);
  fs::resize_file(p, 352 + 2 * 120 + 10);  // the last frame is 110 bytes short
  const std::string msg = test::inputErrorOf([&] { io::readVolume(p); }, "data size");
  EXPECT_NE(msg.find("expected 712 bytes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("holds 602"), std::string::npos) << msg;
}

TEST(NiftiFrames, HdrImgPairsPlainAndGzipReadByEitherName) {
  const auto dir = test::scratchDir();
  const auto p = fourD(dir, 2);
  const std::string all = test::readAll(p);
  std::string hdr = all.substr(0, 348);
  std::memcpy(hdr.data() + 344, "ni1\0", 4);
  put<float>(hdr, 108, 0.0f);  // vox_offset 0 in the .img
  const std::string img = all.substr(352);
  test::writeText(dir / "pair.hdr", hdr);
  test::writeText(dir / "pair.img", img);
  gzipTo(hdr, dir / "gzpair.hdr.gz");
  gzipTo(img, dir / "gzpair.img.gz");
  for (const char* name : {"pair.hdr", "pair.img", "gzpair.hdr.gz", "gzpair.img.gz"}) {
    EXPECT_EQ(io::detectFormat(dir / name), "nifti") << name;
    io::ReadOptions opt;
    opt.frame = 1;
    Volume v = io::readVolume(dir / name, opt);
    EXPECT_EQ(v.meta().at("format"), "nifti1") << name;
    EXPECT_EQ(v.storedAt(0), 1000) << name;
    EXPECT_EQ(v.storedAt(59), 1059) << name;
    EXPECT_LT(test::maxAffineDiff(v.worldFromVoxel(), someAffine()), 1e-6) << name;
  }
  // A .img without a header beside it stays a headerless RAW.
  test::writeText(dir / "alone.img", img);
  EXPECT_EQ(io::detectFormat(dir / "alone.img"), "raw");
}

TEST(NiftiFrames, FloatNanAndInfinityAreKept) {
  const auto dir = test::scratchDir();
  Volume v(Dims{4, 1, 1}, VoxelType::Float32);
  const float vals[4] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                         -2.5f, 7.0f};
  std::memcpy(v.data(), vals, sizeof vals);
  io::writeVolume(v, dir / "nan.nii");
  Volume r = io::readVolume(dir / "nan.nii");
  EXPECT_TRUE(std::isnan(r.storedAt(0)));  // nifti_clib's own reader would give 0 here
  EXPECT_EQ(r.storedAt(1), std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.storedAt(2), -2.5);
  EXPECT_EQ(r.nanCount(), 1u);
}

TEST(NiftiFrames, ShearedAffineRoundTripsThroughTheSform) {
  const auto dir = test::scratchDir();
  Mat4 a = someAffine();
  a.m[0][1] = 0.3;  // shear
  Volume v(Dims{3, 3, 3}, VoxelType::UInt8, a);
  io::writeVolume(v, dir / "shear.nii.gz");
  Volume r = io::readVolume(dir / "shear.nii.gz");
  EXPECT_EQ(r.meta().at("geometry_source"), "sform");
  EXPECT_EQ(r.meta().at("nifti_qform_code"), "0");
  EXPECT_LT(test::maxAffineDiff(r.worldFromVoxel(), a), 1e-6);
}

TEST(NiftiFrames, ScaleSlopeZeroMeansNoScalingAndNanInterceptIsRefused) {
  const auto dir = test::scratchDir();
  Volume v(Dims{2, 2, 1}, VoxelType::Int16);
  for (int i = 0; i < 4; ++i) v.dataAs<std::int16_t>()[i] = std::int16_t(10 * i);
  io::writeVolume(v, dir / "s.nii");
  std::string bytes = test::readAll(dir / "s.nii");
  put<float>(bytes, 112, 0.0f);
  put<float>(bytes, 116, 99.0f);  // ignored with slope 0, as nibabel does
  test::writeText(dir / "s0.nii", bytes);
  Volume r = io::readVolume(dir / "s0.nii");
  EXPECT_EQ(r.slope(), 1.0);
  EXPECT_EQ(r.intercept(), 0.0);
  EXPECT_EQ(r.valueAt(3), 30.0);
  put<float>(bytes, 112, 2.0f);
  put<float>(bytes, 116, std::nanf(""));
  test::writeText(dir / "snan.nii", bytes);
  test::inputErrorOf([&] { io::readVolume(dir / "snan.nii"); }, "scl_inter");
}

// 4-D MetaImage and NRRD through ITK: the frame is copied out of the whole image.
TEST(ItkFrames, FourDMetaImageAndNrrdReadOneFrame) {
  const auto dir = test::scratchDir();
  std::string raw;
  for (int t = 0; t < 3; ++t)
    for (int i = 0; i < 24; ++i) {
      const auto x = std::int16_t(100 * t + i);
      raw.append(reinterpret_cast<const char*>(&x), 2);
    }
  test::writeText(dir / "f.raw", raw);
  test::writeText(
      dir / "f.mhd",
      "ObjectType = Image\nNDims = 4\nDimSize = 4 3 2 3\nElementSpacing = 1 1 2 1\nElementType = MET_SHORT\n"
      "ElementDataFile = f.raw\n");
  test::writeText(dir / "f.nhdr",
                  "NRRD0004\ntype: short\ndimension: 4\nsizes: 4 3 2 3\nkinds: domain domain domain domain\n"
                  "endian: little\nencoding: raw\ndata file: f.raw\n");
  for (const char* name : {"f.mhd", "f.nhdr"}) {
    io::ReadOptions opt;
    opt.frame = 2;
    Volume v = io::readVolume(dir / name, opt);
    EXPECT_EQ(v.dims(), (Dims{4, 3, 2})) << name;
    EXPECT_EQ(v.meta().at("frames"), "3") << name;
    EXPECT_EQ(v.storedAt(0), 200) << name;
    EXPECT_EQ(v.storedAt(23), 223) << name;
    opt.frame = 3;
    test::inputErrorOf([&] { io::readVolume(dir / name, opt); }, "--frame");
  }
}
