// Pixel values and geometry of pydicom's test files (Debian python3-pydicom) as we read them,
// against pydicom's own reading (pixel_array x RescaleSlope + RescaleIntercept, per frame), for
// every greyscale transfer syntax among them that GDCM decodes. Where pydicom has no decoder here
// (JPEG-LS: needs CharLS or GDCM's Python module), the file's lossless twin is the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "dicom_test_util.hpp"
#include "io/volume_io.hpp"
#include "io_test_util.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// Compared with pydicom: file, transfer syntax.
const std::vector<std::pair<std::string, std::string>> kCompared = {
    {"CT_small.dcm", "explicit VR little endian"},
    {"MR_small.dcm", "explicit VR little endian"},
    {"MR_small_padded.dcm", "explicit VR little endian, PixelData longer than needed"},
    {"MR_small_implicit.dcm", "implicit VR little endian"},
    {"MR_small_bigendian.dcm", "explicit VR big endian"},
    {"MR_small_expb.dcm", "explicit VR big endian"},
    {"image_dfl.dcm", "deflated explicit VR little endian"},
    {"MR_small_RLE.dcm", "RLE lossless"},
    {"rtdose.dcm", "implicit VR little endian, 15 frames"},
    {"rtdose_1frame.dcm", "implicit VR little endian, 1 frame"},
    {"rtdose_expb.dcm", "explicit VR big endian, 15 frames"},
    {"rtdose_expb_1frame.dcm", "explicit VR big endian, 1 frame"},
    {"rtdose_rle.dcm", "RLE lossless, 15 frames"},
    {"rtdose_rle_1frame.dcm", "RLE lossless, 1 frame"},
    // pydicom decodes JPEG 2000 through Pillow (Debian python3-pil, with OpenJPEG).
    {"MR_small_jp2klossless.dcm", "JPEG 2000 lossless"},
    {"693_J2KI.dcm", "JPEG 2000"},
    {"JPEG2000.dcm", "JPEG 2000"},
    {"J2K_pixelrep_mismatch.dcm", "JPEG 2000 lossless, stream unsigned, header signed 13-bit"},
};
// No pydicom decoder here; the reference is the same image stored uncompressed.
const std::vector<std::pair<std::string, std::string>> kLosslessTwins = {
    {"MR_small_jpeg_ls_lossless.dcm", "MR_small.dcm"},
};

struct Reference {
  nlohmann::json entry;
  std::vector<float> values;
};

std::map<std::string, Reference> loadReferences(const fs::path& out) {
  std::map<std::string, Reference> refs;
  std::ifstream f(out / "manifest.json");
  const nlohmann::json m = nlohmann::json::parse(f);
  for (const auto& e : m.at("files")) {
    Reference r;
    r.entry = e;
    if (e.at("status") == "ok") {
      const std::string raw = test::readAll(out / e.at("values").get<std::string>());
      r.values.resize(raw.size() / sizeof(float));
      std::memcpy(r.values.data(), raw.data(), r.values.size() * sizeof(float));
    }
    refs[e.at("name").get<std::string>()] = std::move(r);
  }
  return refs;
}

// Values and geometry of `ours` against pydicom's reading `ref`; returns the number of voxels off.
std::int64_t compare(const Volume& ours, const Reference& ref, const std::string& what) {
  const auto& e = ref.entry;
  const Dims want{e.at("cols").get<std::int64_t>(), e.at("rows").get<std::int64_t>(),
                  e.at("frames").get<std::int64_t>()};
  EXPECT_EQ(ours.dims(), want) << what;
  if (ours.dims() != want || std::int64_t(ref.values.size()) != want.count()) return want.count();
  std::int64_t bad = 0;
  double worst = 0;
  for (std::int64_t n = 0; n < want.count(); ++n) {
    const double a = ours.valueAt(n), b = ref.values[std::size_t(n)];
    const double d = std::fabs(a - b);
    worst = std::max(worst, d);
    if (d > 1e-6 * std::max(1.0, std::fabs(b))) ++bad;
  }
  EXPECT_EQ(bad, 0) << what << ": " << bad << " of " << want.count()
                    << " voxels differ from pydicom, worst by " << worst;
  if (e.contains("ipp")) {
    const Mat4& m = ours.worldFromVoxel();
    const auto v3 = [&](const char* k) {
      return Vec3{e.at(k)[0].get<double>(), e.at(k)[1].get<double>(), e.at(k)[2].get<double>()};
    };
    const auto ras = [](Vec3 p) { return Vec3{-p.x, -p.y, p.z}; };
    const Vec3 o = ras(v3("ipp")), c0 = ras(v3("row")) * e.at("dx").get<double>(),
               c1 = ras(v3("col")) * e.at("dy").get<double>();
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(m.m[r][3], o[r], 1e-4) << what << " origin";
      EXPECT_NEAR(m.m[r][0], c0[r], 1e-6) << what << " column axis";
      EXPECT_NEAR(m.m[r][1], c1[r], 1e-6) << what << " row axis";
    }
    if (e.contains("dz")) {
      const Vec3 c2 = ras(normalize(cross(v3("row"), v3("col")))) * e.at("dz").get<double>();
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(m.m[r][2], c2[r], 1e-6) << what << " slice axis";
    }
  }
  return bad;
}

}  // namespace

TEST(DicomPydicom, ValuesAndGeometryMatchPydicomInEveryTransferSyntax) {
  LL_REQUIRE_PYDICOM(files);
  const fs::path out = test::scratchDir();
  std::string args = "reference '" + out.string() + "'";
  for (const auto& [name, ts] : kCompared) args += " '" + (files / name).string() + "'";
  for (const auto& [name, twin] : kLosslessTwins) args += " '" + (files / twin).string() + "'";
  const auto r = test::runDicomHelper(args);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto refs = loadReferences(out);
  int compared = 0;
  std::vector<std::string> skipped;
  for (const auto& [name, ts] : kCompared) {
    const Reference& ref = refs.at(name);
    if (ref.entry.at("status") != "ok") {
      // Only JPEG 2000 may lack a decoder (pydicom without Pillow); numpy and pydicom's RLE
      // handler decode the rest, so a skip there is a failure.
      const bool j2k = ts.rfind("JPEG 2000", 0) == 0;
      if (!j2k)
        ADD_FAILURE() << name << " (" << ts
                      << "): pydicom could not decode it: " << ref.entry.value("reason", "");
      skipped.push_back(name + " (" + ts +
                        "): pydicom cannot decode it here: " + ref.entry.value("reason", ""));
      continue;
    }
    Volume v = io::readVolume(files / name);
    compare(v, ref, name + " (" + ts + ")");
    ++compared;
  }
  for (const auto& [name, twin] : kLosslessTwins) {
    Volume v = io::readVolume(files / name);
    compare(v, refs.at(twin), name + " (against " + twin + ")");
    ++compared;
  }
  std::cout << "compared with pydicom: " << compared << " files\n";
  for (const auto& s : skipped) std::cout << "  skipped " << s << "\n";
  EXPECT_EQ(compared + int(skipped.size()), int(kCompared.size() + kLosslessTwins.size()));
}

// The greyscale 12-bit JPEG Extended files: pydicom has no decoder for them here (Pillow reads
// 8-bit JPEG only), so we check what we can: both read, and the fixed file gives the same pixels
// as the one with the broken header (pydicom's README: "fixed version of JPEG-lossy.dcm").
TEST(DicomPydicom, JpegExtended12BitDecodes) {
  LL_REQUIRE_PYDICOM(files);
  Volume a = io::readVolume(files / "JPEG-lossy.dcm");
  Volume b = io::readVolume(files / "JPGExtended.dcm");
  ASSERT_EQ(a.dims(), (Dims{256, 1024, 1}));
  ASSERT_EQ(b.dims(), a.dims());
  double lo = 1e300, hi = -1e300;
  std::int64_t differ = 0;
  for (std::int64_t n = 0; n < a.dims().count(); ++n) {
    lo = std::min(lo, a.valueAt(n));
    hi = std::max(hi, a.valueAt(n));
    if (a.valueAt(n) != b.valueAt(n)) ++differ;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GE(lo, 0);
  EXPECT_LE(hi, 4095) << "12 bits stored";
  EXPECT_GT(hi, lo);
}

// What we do not read, refused with the field named: colour (every JPEG baseline and JPEG
// lossless sample pydicom ships is RGB/YBR) and a broken segmentation.
TEST(DicomPydicom, ColourAndBrokenSegmentationAreRefused) {
  LL_REQUIRE_PYDICOM(files);
  for (const char* f :
       {"SC_rgb_jpeg_dcmtk.dcm", "SC_rgb_jpeg_gdcm.dcm", "SC_rgb_rle.dcm", "SC_rgb_small_odd.dcm"})
    test::inputErrorOf([&] { io::readVolume(files / f); }, "SamplesPerPixel");
  // The 1-bit segmentation is also inconsistent (NumberOfFrames 1, 3 per-frame items: cut from a
  // multi-frame file), which is found first.
  const std::string w = test::inputErrorOf([&] { io::readVolume(files / "liver_1frame.dcm"); },
                                           "PerFrameFunctionalGroupsSequence");
  EXPECT_NE(w.find("expected one item per frame (1), got 3"), std::string::npos) << w;
}
