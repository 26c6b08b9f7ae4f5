// Regression tests of what the fuzz targets (fuzz/, docs/fuzzing.md) found.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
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

// A regression file of fuzz/findings/ is there and refused with an InputError on `field`.
void expectFindingRefused(const std::string& name, const std::string& field) {
  const std::filesystem::path f = finding(name.c_str());
  ASSERT_TRUE(std::filesystem::exists(f)) << f;
  expectRefused(f, field);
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

// fuzz_dicom, every finding in fuzz/findings/dicom_*.dcm: GDCM allocated a corrupt length (1.5 GB
// in a 51 kB file; 1.1 GB behind an element without a VR; 3.9 GB behind GDCM's invalid VR "??" in
// 14 bytes without a preamble; 3.4 GB in its little-endian re-read of a big-endian file; 892 MB
// behind an unknown VR, read as a long one, and 705 MB so in a big-endian file; 1.77 GB of pixel
// data in 2 kB, over the cap; 4 GB in its re-reads of a data set with an unknown VR, as 16-bit
// lengths and as mixed explicit / implicit VR; 1.1 GB reading as big endian a file whose preamble
// was followed by (0802,0000)) or asserted (a file cut inside its first element or at its end, an
// undefined length on an OB, pixel data without a VR, an unknown ACR-NEMA Recognition Code, one
// padded with NULs, a SamplesPerPixel of 2, pixel data without BitsAllocated, BitsStored above
// BitsAllocated, (0028,0005) as CS, a RescaleIntercept without a slope, an item longer than its
// sequence: FileMetaInformation::ReadCompat and DataSet::ReadWithLength, a PALETTE COLOR image
// without its palette: gdcmPixmapReader.cxx:960) while ITK grouped the
// folder. io/dicom_scan.cpp refuses each first, naming the element (for the later findings, the
// element checked below).
TEST(FuzzFindings, DicomFindingsAreRefusedBeforeGdcm) {
  const std::map<std::string, std::string> fields = {
      {"dicom_item_past_sequence_readcompat.dcm", "DICOM element (FFFE,E000)"},
      {"dicom_item_past_sequence_read_with_length.dcm", "DICOM element (FFFE,E000)"},
      {"dicom_bits_stored_over_bits_allocated.dcm", "DICOM element (0028,0101)"},
      {"dicom_image_dimensions_vr_cs.dcm", "DICOM element (0028,0005)"},
      {"dicom_recognition_code_nul_padded.dcm", "DICOM element (0008,0010)"},
      {"dicom_rescale_intercept_without_slope.dcm", "DICOM element (0028,1053)"},
      {"dicom_invalid_vr_reread_huge_vl.dcm", "DICOM element (0000,0000)"},
      {"dicom_unknown_vr_mixed_reread_huge_vl.dcm", "DICOM element (0043,1046)"},
      {"dicom_preamble_big_endian_guess.dcm", "DICOM element (4C49,4341)"},
      {"dicom_item_outside_sequence.dcm", "DICOM element (FFFE,FFCE)"},
      {"dicom_palette_without_tables.dcm", "DICOM element (0028,1101)"},
  };
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(LAYERLENS_SOURCE_DIR) / "fuzz/findings")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("dicom_", 0) != 0) continue;
    SCOPED_TRACE(name);
    ++n;
    const std::filesystem::path dir = test::scratchDir() / ("dicom_" + std::to_string(n));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(e.path(), dir / "x.dcm");
    io::ReadOptions opt;
    opt.memoryCap = std::uint64_t(64) << 20;  // the fuzz targets' cap (fuzz/fuzz_file.hpp)
    for (const auto& p : {dir, dir / "x.dcm"}) {
      try {
        io::readVolume(p, opt);
        FAIL() << "expected an InputError for " << p;
      } catch (const InputError& err) {
        EXPECT_EQ(err.field().rfind("DICOM element (", 0), 0u) << err.what();
        if (const auto it = fields.find(name); it != fields.end()) {
          EXPECT_EQ(err.field(), it->second) << err.what();
        }
      }
    }
  }
  EXPECT_GE(n, 26);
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

// fuzz_metaimage: "NDims = 1000000000000001 2.5" made MetaIO read 10^15 values for DimSize (the
// run's 25 s timeout); NDims is now checked (1 to 10, MetaIO's limit) before MetaIO reads.
TEST(FuzzFindings, MetaImageHugeNDimsIsRefusedBeforeMetaIo) {
  expectFindingRefused("metaimage_huge_ndims.mha", "NDims");
}

// fuzz_metaimage: an unknown header key of more than 254 characters made MetaIO strcpy it into a
// 255-byte name (a buffer overflow, caught by glibc's fortify check: the process aborted).
TEST(FuzzFindings, MetaImageLongKeyIsRefusedBeforeMetaIo) {
  expectFindingRefused("metaimage_long_key.mha", "MetaImage header");
}

// fuzz_metaimage: compressed data with an empty ElementDataFile at the end of the file: MetaIO
// sized its buffer from a failed stream position (new[] of 2^64 - 1 bytes).
TEST(FuzzFindings, MetaImageEmptyDataFileIsRefusedBeforeMetaIo) {
  expectFindingRefused("metaimage_empty_data_file.mha", "ElementDataFile");
}

// fuzz_metaimage: a numbered slice list ('%' in ElementDataFile) without a non-zero STEP made
// MetaIO divide by zero (SIGFPE).
TEST(FuzzFindings, MetaImageSlicePatternWithoutStepIsRefusedBeforeMetaIo) {
  // The file's cut-off "BinaryData0 ..." line (no '=') is refused before its ElementDataFile.
  expectFindingRefused("metaimage_slice_pattern_zero_step.mha", "MetaImage header");
}

// fuzz_metaimage: a header line cut before its '=' ("BinaryDataByteOr"): MetaIO's key ran on into
// the next line, so it missed "ElementDataFile = LOCAL", read the binary data as header and
// read past a heap buffer (strlen in MetaImage::ReadStream).
TEST(FuzzFindings, MetaImageKeyWithoutValueIsRefusedBeforeMetaIo) {
  expectFindingRefused("metaimage_key_without_value.mha", "MetaImage header");
}

// fuzz_metaimage: "ElementDataFile = LIST..." followed by names of no file: MetaIO sized its
// buffer from the failed open (new[] of 2^64 - 1 bytes).
TEST(FuzzFindings, MetaImageListWithoutFilesIsRefusedBeforeMetaIo) {
  expectFindingRefused("metaimage_list_without_files.mha", "ElementDataFile");
}

// fuzz_metaimage: an ElementDataFile key followed by carriage returns: this check did not see the
// key, MetaIO did, read the rest as a numbered slice list and divided by zero (SIGFPE).
TEST(FuzzFindings, MetaImageCarriageReturnsInsideALineAreRefusedBeforeMetaIo) {
  expectFindingRefused("metaimage_carriage_returns_in_key.mha", "MetaImage header");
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
