// Bad input: each case exits 2 with one line naming the file, the field and the expectation.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>

#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/run_cli.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// Runs `layerlens info ARGS` and checks: exit 2, exactly one line, naming `file` and `field`.
void expectRefused(const std::string& args, const std::string& file, const std::string& field) {
  const test::CliResult r = test::runCli("info " + args);
  EXPECT_EQ(r.code, 2) << r.out;
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "not one line: " << r.out;
  EXPECT_NE(r.out.find(file), std::string::npos) << "file not named: " << r.out;
  EXPECT_NE(r.out.find(field), std::string::npos) << "field '" << field << "' not named: " << r.out;
  EXPECT_NE(r.out.find("expected"), std::string::npos) << "no expectation: " << r.out;
}

// A small valid NIfTI-1 (.nii, uncompressed) to corrupt.
fs::path smallNifti(const fs::path& dir, const std::string& name = "ok.nii") {
  Volume v(Dims{8, 8, 8}, VoxelType::Int16, Mat4::scale({1, 1, 1}));
  io::writeVolume(v, dir / name);
  return dir / name;
}

template <class T>
void patch(const fs::path& p, std::size_t off, T value) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(std::streamoff(off));
  f.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

void gzipTo(const std::string& bytes, const fs::path& out) {
  gzFile g = gzopen(out.string().c_str(), "wb");
  gzwrite(g, bytes.data(), unsigned(bytes.size()));
  gzclose(g);
}

}  // namespace

TEST(BadInput, TruncatedNiftiGz) {
  const auto src = test::dataPath("groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz");
  LL_REQUIRE_DATA(src);
  const auto p = test::scratchDir() / "trunc.nii.gz";
  const std::string all = test::readAll(src);
  test::writeText(p, all.substr(0, all.size() / 2));
  expectRefused(p.string(), p.string(), "data size");
}

TEST(BadInput, TruncatedNiftiUncompressed) {
  const auto p = smallNifti(test::scratchDir());
  fs::resize_file(p, 352 + 100);
  expectRefused(p.string(), p.string(), "data size");
}

TEST(BadInput, TruncatedHeader) {
  const auto p = test::scratchDir() / "short.nii";
  test::writeText(p, std::string(100, '\0'));
  expectRefused(p.string(), p.string(), "header");
}

TEST(BadInput, DimsTimesTypeLargerThanRawFile) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "small.raw", std::string(1000, '\0'));
  test::writeText(dir / "small.raw.json", R"({"dims": [10, 10, 10], "type": "int16", "spacing": [1, 1, 1]})");
  expectRefused((dir / "small.raw").string(), (dir / "small.raw").string(), "dims x type");
}

TEST(BadInput, DimsTimesTypeLargerThanFileFromCommandLine) {
  const auto src = test::dataPath("ct/vtk_headsq_64x64x93_int16le.raw");
  LL_REQUIRE_DATA(src);
  expectRefused(src.string() + " --raw-dims 64,64,94 --raw-type int16", src.string(), "dims x type");
}

TEST(BadInput, ZeroSpacing) {
  const auto p = smallNifti(test::scratchDir());
  patch<std::int16_t>(p, 254, 0);  // sform off: the qform (pixdim) decides
  patch<float>(p, 80, 0.0f);       // pixdim[1] = 0
  expectRefused(p.string(), p.string(), "pixdim[1]");
}

TEST(BadInput, NegativeSpacing) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "n.raw", std::string(16, '\0'));
  test::writeText(dir / "n.raw.json", R"({"dims": [2, 2, 2], "type": "int16", "spacing": [1, -2, 1]})");
  expectRefused((dir / "n.raw").string(), (dir / "n.raw.json").string(), "spacing");
}

TEST(BadInput, NanSpacing) {
  const auto p = smallNifti(test::scratchDir());
  patch<std::int16_t>(p, 254, 0);
  patch<float>(p, 84, std::nanf(""));  // pixdim[2] = NaN
  expectRefused(p.string(), p.string(), "pixdim[2]");
}

TEST(BadInput, NanInSform) {
  const auto p = smallNifti(test::scratchDir());
  patch<float>(p, 280, std::nanf(""));
  expectRefused(p.string(), p.string(), "srow");
}

TEST(BadInput, DimsProductOverflows) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "o.raw", std::string(16, '\0'));
  test::writeText(dir / "o.raw.json", R"({"dims": [2147483647, 2147483647, 2147483647], "type": "float32"})");
  expectRefused((dir / "o.raw").string(), (dir / "o.raw").string(), "dims");
  const test::CliResult r = test::runCli("info " + (dir / "o.raw").string());
  EXPECT_NE(r.out.find("overflow"), std::string::npos) << r.out;
}

TEST(BadInput, OverMemoryCapRefusedBeforeAllocating) {
  // A 352-byte NIfTI header claiming 32767^3 int16 (64 GiB): refused by the cap, not by malloc.
  const auto p = smallNifti(test::scratchDir());
  fs::resize_file(p, 352);
  for (int i = 0; i < 3; ++i) patch<std::int16_t>(p, 42 + 2 * i, 32767);
  expectRefused(p.string(), p.string(), "memory cap");
  // A lower cap refuses a real file.
  const auto src = test::dataPath("groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz");
  LL_REQUIRE_DATA(src);
  expectRefused(src.string() + " --mem-cap-gib 0.001", src.string(), "memory cap");
}

TEST(BadInput, UnknownVoxelTypeNifti) {
  const auto p = smallNifti(test::scratchDir());
  patch<std::int16_t>(p, 70, 128);  // RGB24
  expectRefused(p.string(), p.string(), "datatype");
}

TEST(BadInput, UnknownVoxelTypeRaw) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "t.raw", std::string(16, '\0'));
  test::writeText(dir / "t.raw.json", R"({"dims": [2, 2, 2], "type": "complex64"})");
  expectRefused((dir / "t.raw").string(), (dir / "t.raw.json").string(), "type");
  expectRefused((dir / "t.raw").string() + " --raw-dims 2,2,2 --raw-type int12", "command line", "--raw-type");
}

TEST(BadInput, UnreadablePath) {
  const auto p = test::scratchDir() / "does_not_exist.nii.gz";
  expectRefused(p.string(), p.string(), "path");
}

TEST(BadInput, UnknownFormat) {
  const auto p = test::scratchDir() / "notes.txt";
  test::writeText(p, "hello");
  expectRefused(p.string(), p.string(), "format");
}

TEST(BadInput, EmptyDicomFolder) {
  const auto dir = test::scratchDir() / "empty";
  fs::create_directories(dir);
  expectRefused(dir.string(), dir.string(), "DICOM series");
}

TEST(BadInput, FolderWithTwoSeries) {
  const auto dir = test::twoSeriesFolder();
  if (dir.empty()) GTEST_SKIP() << "missing test data: the GE tilted series or pydicom's CT_small";
  expectRefused(dir.string(), dir.string(), "DICOM series");
  const test::CliResult ok = test::runCli("info --dicom-series 1 " + dir.string());
  EXPECT_EQ(ok.code, 0) << ok.out;
}

TEST(BadInput, TruncatedNrrd) {
  const auto src = test::dataPath("mri/stroke_flair_brain_gzip_oblique.nrrd");
  LL_REQUIRE_DATA(src);
  const auto p = test::scratchDir() / "trunc.nrrd";
  const std::string all = test::readAll(src);
  test::writeText(p, all.substr(0, all.size() / 2));
  expectRefused(p.string(), p.string(), "voxel data");
}

TEST(BadInput, TruncatedMetaImageRaw) {
  const auto dir = test::scratchDir();
  test::writeText(dir / "m.mhd", "NDims = 3\nDimSize = 10 10 10\nElementSpacing = 1 1 1\nElementType = MET_SHORT\n"
                                 "ElementByteOrderMSB = False\nElementDataFile = m.raw\n");
  test::writeText(dir / "m.raw", std::string(100, '\0'));
  expectRefused((dir / "m.mhd").string(), (dir / "m.raw").string(), "ElementDataFile");
}

TEST(BadInput, CorruptInv3) {
  const auto p = test::scratchDir() / "bad.inv3";
  gzipTo("this is not a tar archive at all", p);
  expectRefused(p.string(), p.string(), "archive");
}

TEST(BadInput, NotGzipInv3) {
  const auto p = test::scratchDir() / "bad2.inv3";
  test::writeText(p, std::string(600, 'x'));
  expectRefused(p.string(), p.string(), "archive");
}
