// Regression tests of what the fuzz targets (fuzz/, docs/fuzzing.md) found.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/viewer/core/session.hpp"
#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "support/test_data.hpp"
#include "mri/outputs.hpp"
#include "transfer/tf_io.hpp"

using namespace ll;

namespace {

std::filesystem::path finding(const char* name) { return std::filesystem::path(LAYERLENS_SOURCE_DIR) / "fuzz/findings" / name; }

// readVolume(path) must throw an InputError naming `field`.
void expectRefused(const std::filesystem::path& p, const std::string& field) {
  try {
    io::readVolume(p);
    FAIL() << "expected an InputError for " << p;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

}  // namespace

// fuzz_layers_json: a number past double's range made nlohmann-json throw out_of_range (406),
// which the parser did not catch: the CLI died of an uncaught exception instead of exit 2.
TEST(FuzzFindings, LayersJsonNumberOverflowIsAnInputError) {
  EXPECT_THROW(mri::parseLayersJson("{\"format\": \"layerlens-layers/1\", \"volume\": 7E77777}", "/x/layers.json"),
               InputError);
}

// The same JSON library call in the transfer-function reader.
TEST(FuzzFindings, TransferFunctionNumberOverflowIsAnInputError) {
  EXPECT_THROW(parseTransferFunction("{\"bands\": [777777777777777777777E77777]}", "tf.json"), InputError);
}

// fuzz_dicom: an element declaring 1.5 GB in a 51 KB file, and one declaring 1.1 GB behind an
// element without a VR, made GDCM allocate the declared length while ITK grouped the folder;
// io/dicom_scan.cpp now refuses them first, naming the tag.
TEST(FuzzFindings, DicomElementLongerThanTheFileIsRefusedBeforeGdcm) {
  for (const char* name : {"dicom_gdcm_huge_vl.dcm", "dicom_gdcm_huge_vl_after_bad_vr.dcm"}) {
    SCOPED_TRACE(name);
    const std::filesystem::path finding = std::filesystem::path(LAYERLENS_SOURCE_DIR) / "fuzz/findings" / name;
    ASSERT_TRUE(std::filesystem::exists(finding)) << finding;
    const std::filesystem::path dir = test::scratchDir() / "dicom";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(finding, dir / "x.dcm");
    for (const auto& p : {dir, dir / "x.dcm"}) {
      try {
        io::readVolume(p);
        FAIL() << "expected an InputError for " << p;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("DICOM element ("), std::string::npos) << e.what();
      }
    }
  }
}

// fuzz_metaimage: a header line with control bytes (here the ElementDataFile name) made ITK 5.2's
// MetaIO read past a heap buffer (strlen in MetaImage::ReadStream); such headers are refused first.
TEST(FuzzFindings, MetaImageBinaryHeaderLineIsRefusedBeforeMetaIo) {
  const std::filesystem::path finding =
      std::filesystem::path(LAYERLENS_SOURCE_DIR) / "fuzz/findings/metaimage_binary_element_data_file.mha";
  ASSERT_TRUE(std::filesystem::exists(finding)) << finding;
  try {
    io::readVolume(finding);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MetaImage header"), std::string::npos) << e.what();
  }
}

// fuzz_dicom: 14 bytes without a preamble, an element with GDCM's invalid VR "??" declaring 3.9 GB
// (a 32-bit length after 2 reserved bytes, as GDCM reads it): GDCM allocated it while ITK grouped
// the folder. The walk now follows files without a preamble as GDCM guesses them.
TEST(FuzzFindings, DicomWithoutPreambleAndInvalidVrIsRefusedBeforeGdcm) {
  const std::filesystem::path f = finding("dicom_no_preamble_invalid_vr_huge_vl.dcm");
  ASSERT_TRUE(std::filesystem::exists(f)) << f;
  const std::filesystem::path dir = test::scratchDir() / "dicom_no_preamble";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(f, dir / "x.dcm");
  expectRefused(dir, "DICOM element (000A,0000)");
  expectRefused(dir / "x.dcm", "DICOM element (000A,0000)");
}

// fuzz_metaimage: "NDims = 1000000000000001 2.5" made MetaIO read 10^15 values for DimSize (the
// run's 25 s timeout); NDims is now checked (1 to 10, MetaIO's limit) before MetaIO reads.
TEST(FuzzFindings, MetaImageHugeNDimsIsRefusedBeforeMetaIo) {
  const std::filesystem::path f = finding("metaimage_huge_ndims.mha");
  ASSERT_TRUE(std::filesystem::exists(f)) << f;
  expectRefused(f, "NDims");
}

// fuzz_session: a number past double's range (1e33333333333) made nlohmann-json throw
// out_of_range, which the session reader did not catch (the viewer and `render --session` died).
TEST(FuzzFindings, SessionNumberOverflowIsAnInputError) {
  const std::filesystem::path f = finding("session_number_overflow.json");
  ASSERT_TRUE(std::filesystem::exists(f)) << f;
  std::ifstream in(f, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THROW(app::parseSession(text.str(), f), InputError);
  EXPECT_THROW(app::loadSession(f), InputError);
}
