// Regression tests of what the fuzz targets (fuzz/, docs/fuzzing.md) found.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "support/test_data.hpp"
#include "mri/outputs.hpp"
#include "transfer/tf_io.hpp"

using namespace ll;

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
