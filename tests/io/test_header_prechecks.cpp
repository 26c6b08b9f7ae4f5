// The checks that run before Debian's GDCM and ITK MetaIO parse a file (io/dicom_scan.cpp,
// io/itk_file_reader.cpp): what those libraries would abort on, allocate without bound or loop on
// is refused with an InputError naming the field; well-formed files pass untouched.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.hpp"
#include "io/dicom_scan.hpp"
#include "io/volume_io.hpp"
#include "support/test_data.hpp"

using namespace ll;
namespace fs = std::filesystem;

namespace {

// Little-endian DICOM bytes, element by element.
struct DicomBytes {
  std::string b;
  void tag(unsigned g, unsigned e) {
    u16(g);
    u16(e);
  }
  void u16(unsigned v) {
    b += char(v & 0xFF);
    b += char((v >> 8) & 0xFF);
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b += char((v >> (8 * i)) & 0xFF);
  }
  void shortVr(unsigned g, unsigned e, const char* vr, const std::string& value) {
    tag(g, e);
    b += vr;
    u16(unsigned(value.size()));
    b += value;
  }
  void longVr(unsigned g, unsigned e, const char* vr, std::uint32_t len, const std::string& value) {
    tag(g, e);
    b += vr;
    u16(0);
    u32(len);
    b += value;
  }
  static DicomBytes preamble() {
    DicomBytes d;
    d.b.assign(128, '\0');
    d.b += "DICM";
    return d;
  }
  // (0002,0000) group length and (0002,0010) explicit VR little endian.
  void meta() {
    const std::string ts("1.2.840.10008.1.2.1\0", 20);
    shortVr(0x0002, 0x0000, "UL", std::string("\x1c\0\0\0", 4));
    shortVr(0x0002, 0x0010, "UI", ts);
  }
  void dataSet() {
    shortVr(0x0008, 0x0060, "CS", "CT");
    shortVr(0x0028, 0x0010, "US", std::string("\x02\0", 2));
  }
};

fs::path write(const std::string& bytes, const std::string& name) {
  const fs::path p = test::scratchDir() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  return p;
}

// The InputError's field, or "" when none was thrown.
std::string refusedField(const fs::path& p) {
  try {
    io::checkDicomElementLengths(p, kDefaultMemoryCap);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string());
    return e.field();
  }
  return "";
}

std::string readField(const fs::path& p) {
  try {
    io::readVolume(p);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
    return e.field();
  }
  return "";
}

}  // namespace

TEST(DicomPrecheck, WellFormedFilesPass) {
  DicomBytes d = DicomBytes::preamble();
  d.meta();
  d.dataSet();
  EXPECT_EQ(refusedField(write(d.b, "ok.dcm")), "");
  // Without a preamble (a bare data set, as GDCM reads it too), and a file that is not DICOM.
  DicomBytes bare;
  bare.dataSet();
  EXPECT_EQ(refusedField(write(bare.b, "bare.dcm")), "");
  EXPECT_EQ(refusedField(write("README: these are the scans of one patient\n", "README")), "");
}

// Debian's GDCM asserts (the process aborts) on these file meta informations.
TEST(DicomPrecheck, CorruptFileMetaInformationIsRefused) {
  {  // the file ends right after group 0002
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    EXPECT_EQ(refusedField(write(d.b, "meta_only.dcm")), "DICOM file meta information");
  }
  {  // a sequence in group 0002
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.longVr(0x0002, 0x0001, "SQ", 0, "");
    d.dataSet();
    EXPECT_EQ(refusedField(write(d.b, "meta_sq.dcm")), "DICOM element (0002,0001)");
  }
  {  // an undefined length in group 0002
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.longVr(0x0002, 0x0001, "OB", 0xFFFFFFFFu, "");
    d.dataSet();
    EXPECT_EQ(refusedField(write(d.b, "meta_undefined.dcm")), "DICOM element (0002,0001)");
  }
  {  // no VR in group 0002
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.shortVr(0x0002, 0x0012, "zz", "1.2");
    d.dataSet();
    EXPECT_EQ(refusedField(write(d.b, "meta_no_vr.dcm")), "DICOM element (0002,0012)");
  }
  {  // an element of group 0002 cut by the end of the file
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.tag(0x0002, 0x0012);
    d.b += "U";
    EXPECT_EQ(refusedField(write(d.b, "meta_cut.dcm")), "DICOM element (0002,0012)");
  }
  {  // a length past the end in group 0002
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.longVr(0x0002, 0x0001, "OB", 1u << 30, "xx");
    EXPECT_EQ(refusedField(write(d.b, "meta_long.dcm")), "DICOM element (0002,0001)");
  }
}

// Files without a preamble are walked as GDCM guesses them (FileMetaInformation::ReadCompat).
TEST(DicomPrecheck, LengthsPastTheEndWithoutPreambleAreRefused) {
  DicomBytes d;
  d.dataSet();
  d.longVr(0x0008, 0x1030, "UT", 1u << 31, "Head");
  EXPECT_EQ(refusedField(write(d.b, "bare_long.dcm")), "DICOM element (0008,1030)");
  // "??" is GDCM's name for an invalid VR: read with a 32-bit length after 2 reserved bytes.
  DicomBytes q;
  q.longVr(0x000A, 0x0000, "??", 0xE5EA0000u, "");
  EXPECT_EQ(refusedField(write(q.b, "bare_invalid_vr.dcm")), "DICOM element (000A,0000)");
}

// Pixel data past the end goes to the frame reader (both byte counts), unless GDCM would first
// allocate more than the memory cap for it.
TEST(DicomPrecheck, PixelDataPastTheEndOverTheCapIsRefused) {
  DicomBytes d = DicomBytes::preamble();
  d.meta();
  d.dataSet();
  d.shortVr(0x0028, 0x0100, "US", std::string("\x10\0", 2));  // BitsAllocated 16
  d.longVr(0x7FE0, 0x0010, "OW", 1768702208u, std::string(64, '\0'));
  const fs::path p = write(d.b, "pixels_huge.dcm");
  EXPECT_EQ(refusedField(p), "");  // within the default 8 GiB cap: the frame reader's to refuse
  try {
    io::checkDicomElementLengths(p, std::uint64_t(64) << 20);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "DICOM element (7FE0,0010)");
    EXPECT_NE(std::string(e.what()).find("memory cap"), std::string::npos) << e.what();
  }
}

// GDCM reads an unknown VR like a long one (2 reserved bytes, a 32-bit length: "ES" followed by
// ASCII digits declared 892 MB in a fuzz finding), then re-reads the data set other ways; the
// walk refuses an unknown VR in explicit VR outright.
TEST(DicomPrecheck, UnknownVrIsRefused) {
  DicomBytes d = DicomBytes::preamble();
  d.meta();
  d.dataSet();
  d.tag(0x0020, 0x0032);
  d.b += "ES";
  d.u16(4);
  d.b += "-125.0\\-123.5";
  EXPECT_EQ(refusedField(write(d.b, "unknown_vr.dcm")), "DICOM element (0020,0032)");
}

// Image attributes GDCM's image reader asserts on.
TEST(DicomPrecheck, ImageValuesGdcmAssertsOnAreRefused) {
  for (const auto& [tag, vr, value] : {std::tuple{0x0002u, "US", std::string("\x02\0", 2)},
                                       std::tuple{0x0008u, "IS", std::string("0 ")}}) {
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.dataSet();
    d.shortVr(0x0028, tag, vr, value);
    char want[32];
    std::snprintf(want, sizeof want, "DICOM element (0028,%04X)", tag);
    EXPECT_EQ(refusedField(write(d.b, "image_value.dcm")), want);
  }
}

TEST(MetaImagePrecheck, WellFormedHeaderReads) {
  const std::string header = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 1 2\nElementType = MET_UCHAR\n"
                             "ElementDataFile = LOCAL\n";
  const Volume v = io::readVolume(write(header + std::string(8, '\x07'), "ok.mha"));
  EXPECT_EQ(v.dims().z, 2);
  EXPECT_EQ(v.dataAs<std::uint8_t>()[7], 7);
  // CRLF line ends (a header written on Windows) pass the text check.
  std::string crlf;
  for (char c : header) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(io::readVolume(write(crlf + std::string(8, '\x07'), "crlf.mha")).dims().z, 2);
}

TEST(MetaImagePrecheck, BadHeaderFieldsAreRefusedBeforeMetaIo) {
  auto mha = [](const std::string& nd, const std::string& dims, const std::string& type, const std::string& extra) {
    return "ObjectType = Image\nNDims = " + nd + "\nDimSize = " + dims + "\nElementType = " + type + "\n" + extra +
           "ElementDataFile = LOCAL\n" + std::string(64, '\0');
  };
  // MetaIO reads NDims values for every array key: 10^15 dimensions looped for minutes (a fuzz finding).
  EXPECT_EQ(readField(write(mha("1000000000000001 2.5", "5 4 3", "MET_USHORT", ""), "nd_huge.mha")), "NDims");
  EXPECT_EQ(readField(write(mha("11", "2 2 2", "MET_UCHAR", ""), "nd_11.mha")), "NDims");
  EXPECT_EQ(readField(write(mha("0", "2 2 2", "MET_UCHAR", ""), "nd_0.mha")), "NDims");
  EXPECT_EQ(readField(write(mha("3", "2 2", "MET_UCHAR", ""), "dims_short.mha")), "DimSize");
  EXPECT_EQ(readField(write(mha("3", "2 0 2", "MET_UCHAR", ""), "dims_zero.mha")), "DimSize");
  EXPECT_EQ(readField(write(mha("3", "2 -2 2", "MET_UCHAR", ""), "dims_neg.mha")), "DimSize");
  EXPECT_EQ(readField(write(mha("3", "100000 100000 100000", "MET_UCHAR", ""), "dims_cap.mha")), "DimSize");
  EXPECT_EQ(readField(write(mha("3", "2 2 2", "MET_QUATERNION", ""), "type.mha")), "ElementType");
  EXPECT_EQ(readField(write(mha("3", "2 2 2", "MET_UCHAR", "ElementNumberOfChannels = 0\n"), "ch0.mha")),
            "ElementNumberOfChannels");
  EXPECT_EQ(readField(write(mha("3", "2 2 2", "MET_UCHAR", "ElementNumberOfChannels = 1e9\n"), "ch_huge.mha")),
            "ElementNumberOfChannels");
  // MetaIO allocates CompressedDataSize bytes before reading them.
  EXPECT_EQ(readField(write(mha("3", "2 2 2", "MET_UCHAR", "CompressedData = True\nCompressedDataSize = 4000000000\n"), "csize.mha")),
            "CompressedDataSize");
  // Uncompressed data shorter than DimSize x ElementType.
  EXPECT_EQ(readField(write(mha("3", "8 8 8", "MET_SHORT", ""), "short_data.mha")), "ElementDataFile");
  // A carriage return inside a line (a CRLF end is fine: WellFormedHeaderReads).
  EXPECT_EQ(readField(write(mha("3", "2 2 2", "MET_UCHAR", "Comment\r\r = x\n"), "cr.mha")), "MetaImage header");
  // A line without '=': MetaIO's key would run on into the next line (a fuzz finding).
  EXPECT_EQ(readField(write(mha("3", "2 2 2", "MET_UCHAR", "BinaryDataByteOr\n"), "no_value.mha")), "MetaImage header");
  // A numbered slice list must be 'PATTERN MIN MAX STEP' with a non-zero STEP (MetaIO divides by it).
  const std::string zeroStep =
      "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = s%03d.raw 1 2 0\n";
  EXPECT_EQ(readField(write(zeroStep, "zero_step.mha")), "ElementDataFile");
  // LIST must be followed by the names of existing slice files (MetaIO sized a buffer from a failed open).
  EXPECT_EQ(readField(write("ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LIST\nnope0.raw\nnope1.raw\n",
                            "list.mha")),
            "ElementDataFile");
}

// The walk accepts what GDCM reads in one pass and refuses the rest: GDCM's fallbacks for a
// sequence its items overrun re-read the whole file (the ReadCompat and DataSet::ReadWithLength
// asserts of the fuzz findings).
TEST(DicomPrecheck, SequencesAndItemsMustNestAndClose) {
  auto item = [](DicomBytes& d, std::uint32_t len) {
    d.tag(0xFFFE, 0xE000);
    d.u32(len);
  };
  auto delimiter = [](DicomBytes& d, unsigned element) {
    d.tag(0xFFFE, element);
    d.u32(0);
  };
  auto start = []() {
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.dataSet();
    return d;
  };
  const std::string id = std::string("\x10\0\x20\0", 4) + "LO" + std::string("\x04\0", 2) + "AB12";  // (0010,0020) LO, 12 bytes
  {  // defined lengths, undefined lengths with delimiters, CP-246 UN of implicit VR items, encapsulated pixel data
    DicomBytes d = start();
    d.longVr(0x0008, 0x1115, "SQ", 8 + 12, "");
    item(d, 12);
    d.b += id;
    d.longVr(0x0008, 0x1140, "SQ", 0xFFFFFFFFu, "");
    item(d, 0xFFFFFFFFu);
    d.b += id;
    delimiter(d, 0xE00D);
    delimiter(d, 0xE0DD);
    d.longVr(0x0009, 0x1001, "UN", 0xFFFFFFFFu, "");
    item(d, 12);
    d.tag(0x0010, 0x0020);  // implicit VR inside the UN: tag, 32-bit length, value
    d.u32(4);
    d.b += "AB12";
    delimiter(d, 0xE0DD);
    d.shortVr(0x0028, 0x0100, "US", std::string("\x08\0", 2));
    d.longVr(0x7FE0, 0x0010, "OB", 0xFFFFFFFFu, "");
    item(d, 0);  // the basic offset table
    item(d, 4);
    d.b += "JPEG";
    delimiter(d, 0xE0DD);
    EXPECT_EQ(refusedField(write(d.b, "sequences_ok.dcm")), "");
  }
  {  // an item longer than its sequence (fuzz findings: 122 bytes in a sequence of 72)
    DicomBytes d = start();
    d.longVr(0x0008, 0x1115, "SQ", 8 + 12, "");
    item(d, 14);
    d.b += id + "xx";
    EXPECT_EQ(refusedField(write(d.b, "item_overrun.dcm")), "DICOM element (FFFE,E000)");
  }
  {  // an element longer than its item
    DicomBytes d = start();
    d.longVr(0x0008, 0x1115, "SQ", 8 + 10, "");
    item(d, 10);
    d.b += id;
    EXPECT_EQ(refusedField(write(d.b, "element_overrun.dcm")), "DICOM element (0010,0020)");
  }
  {  // an item outside any sequence
    DicomBytes d = start();
    item(d, 12);
    d.b += id;
    EXPECT_EQ(refusedField(write(d.b, "item_outside.dcm")), "DICOM element (FFFE,E000)");
  }
  {  // an element directly in a sequence, not in an item
    DicomBytes d = start();
    d.longVr(0x0008, 0x1115, "SQ", 12, "");
    d.b += id;
    EXPECT_EQ(refusedField(write(d.b, "element_in_sequence.dcm")), "DICOM element (0010,0020)");
  }
  {  // an icon image's pixel format is checked in its item (0088,0200)
    DicomBytes d = start();
    const std::string bits = std::string("\x28\0\x00\x01", 4) + "US" + std::string("\x02\0\x01\0", 4) +  // BitsAllocated 1
                             std::string("\x28\0\x03\x01", 4) + "US" + std::string("\x02\0\x01\0", 4);   // PixelRepresentation 1
    d.longVr(0x0088, 0x0200, "SQ", 8 + 20, "");
    item(d, 20);
    d.b += bits;
    EXPECT_EQ(refusedField(write(d.b, "icon.dcm")), "DICOM element (0028,0103)");
  }
  {  // pixel data as a sequence (GDCM asserts it is not one)
    DicomBytes d = start();
    d.shortVr(0x0028, 0x0100, "US", std::string("\x08\0", 2));
    d.longVr(0x7FE0, 0x0010, "SQ", 0xFFFFFFFFu, "");
    delimiter(d, 0xE0DD);
    EXPECT_EQ(refusedField(write(d.b, "pixels_sq.dcm")), "DICOM element (7FE0,0010)");
  }
  {  // a sequence of undefined length the file ends in
    DicomBytes d = start();
    d.longVr(0x0008, 0x1115, "SQ", 0xFFFFFFFFu, "");
    item(d, 12);
    d.b += id;
    EXPECT_EQ(refusedField(write(d.b, "unclosed.dcm")), "DICOM element (0008,1115)");
  }
  {  // an item of undefined length its sequence's defined length ends in
    DicomBytes d = start();
    d.longVr(0x0008, 0x1115, "SQ", 8 + 12, "");
    item(d, 0xFFFFFFFFu);
    d.b += id;
    d.shortVr(0x0010, 0x0030, "DA", "20260101");
    EXPECT_EQ(refusedField(write(d.b, "item_unclosed.dcm")), "DICOM element (0008,1115)");
  }
}

// The image module's values, checked together: what GDCM's pixel format and image reader assert
// on (fuzz findings: BitsStored 16 over BitsAllocated 1, BitsAllocated 65520, a RescaleIntercept
// without a slope, (0028,0005) as CS, a Recognition Code "ACR-NEMA" padded with NULs).
TEST(DicomPrecheck, ImageModuleValuesMustBeConsistent) {
  using Element = std::tuple<unsigned, unsigned, const char*, std::string>;
  const auto us = [](unsigned v) { return std::string{char(v & 0xFF), char(v >> 8)}; };
  auto field = [&](const std::vector<Element>& elements, const std::string& name) {
    DicomBytes d = DicomBytes::preamble();
    d.meta();
    d.dataSet();
    for (const auto& [g, e, vr, value] : elements) d.shortVr(g, e, vr, value);
    return refusedField(write(d.b, name));
  };
  EXPECT_EQ(field({{0x0008, 0x0010, "LO", "ACR-NEMA 2.0"},
                   {0x0028, 0x0100, "US", us(16)},
                   {0x0028, 0x0101, "US", us(12)},
                   {0x0028, 0x0102, "US", us(11)},
                   {0x0028, 0x0103, "US", us(1)},
                   {0x0028, 0x1052, "DS", "-1024 "},
                   {0x0028, 0x1053, "DS", "1 "},
                   {0x6000, 0x0010, "US", us(2)}},
                  "image_ok.dcm"),
            "");
  EXPECT_EQ(field({{0x0028, 0x0100, "US", us(65520)}}, "ba.dcm"), "DICOM element (0028,0100)");
  EXPECT_EQ(field({{0x0028, 0x0100, "US", us(1)}, {0x0028, 0x0101, "US", us(16)}}, "bs.dcm"), "DICOM element (0028,0101)");
  EXPECT_EQ(field({{0x0028, 0x0100, "US", us(16)}, {0x0028, 0x0101, "US", us(0)}}, "bs0.dcm"), "DICOM element (0028,0101)");
  EXPECT_EQ(field({{0x0028, 0x0100, "US", us(16)}, {0x0028, 0x0102, "US", us(16)}}, "hb.dcm"), "DICOM element (0028,0102)");
  EXPECT_EQ(field({{0x0028, 0x0100, "US", us(16)}, {0x0028, 0x0103, "US", us(2)}}, "pr.dcm"), "DICOM element (0028,0103)");
  EXPECT_EQ(field({{0x0028, 0x0100, "US", us(1)}, {0x0028, 0x0103, "US", us(1)}}, "pr_bit.dcm"), "DICOM element (0028,0103)");
  EXPECT_EQ(field({{0x0028, 0x1053, "DS", "0.0 "}}, "slope0.dcm"), "DICOM element (0028,1053)");
  EXPECT_EQ(field({{0x0028, 0x1053, "DS", "e+"}}, "slope_text.dcm"), "DICOM element (0028,1053)");
  EXPECT_EQ(field({{0x0028, 0x1052, "DS", "600 "}}, "no_slope.dcm"), "DICOM element (0028,1053)");
  EXPECT_EQ(field({{0x0008, 0x0010, "LO", std::string("ACR-NEMA\0\0\0\0", 12)}}, "code.dcm"), "DICOM element (0008,0010)");
  EXPECT_EQ(field({{0x0028, 0x0005, "CS", "MONOCHROME2 "}}, "dims_cs.dcm"), "DICOM element (0028,0005)");
  EXPECT_EQ(field({{0x6002, 0x0010, "CS", "AB"}}, "overlay_cs.dcm"), "DICOM element (6002,0010)");
  EXPECT_EQ(field({{0x0028, 0x0011, "US", "abc"}}, "us_odd.dcm"), "DICOM element (0028,0011)");
  // PALETTE COLOR: GDCM's palette reader asserts without a usable palette (a fuzz finding had none).
  const auto us3 = [&](unsigned a, unsigned b, unsigned c) { return us(a) + us(b) + us(c); };
  std::vector<Element> paletteOk = {{0x0028, 0x0004, "CS", "PALETTE COLOR "}, {0x0028, 0x0100, "US", us(8)}};
  for (unsigned k = 0; k < 3; ++k) {
    paletteOk.push_back({0x0028, 0x1101 + k, "US", us3(4, 0, 8)});
    paletteOk.push_back({0x0028, 0x1201 + k, "US", "abcd"});  // 4 entries of 8 bits (OW in files; a short VR here)
  }
  EXPECT_EQ(field(paletteOk, "palette_ok.dcm"), "");
  EXPECT_EQ(field({{0x0028, 0x0004, "CS", "PALETTE COL "}, {0x0028, 0x0100, "US", us(8)}}, "palette_none.dcm"),
            "DICOM element (0028,1101)");
  std::vector<Element> paletteShort = paletteOk;
  std::get<3>(paletteShort.back()) = "ab";
  EXPECT_EQ(field(paletteShort, "palette_short.dcm"), "DICOM element (0028,1203)");
  std::vector<Element> palette12 = paletteOk;
  std::get<3>(palette12[1]) = us(12);
  EXPECT_EQ(field(palette12, "palette_12.dcm"), "DICOM element (0028,0100)");
}

// A preamble followed by something other than (0002,0000) UL: GDCM guesses the encoding from it
// as for a file without a preamble (a fuzz finding's (0802,0000) made it read big endian).
TEST(DicomPrecheck, PreambleWithoutGroupLengthIsGuessedLikeGdcm) {
  DicomBytes bare = DicomBytes::preamble();
  bare.dataSet();  // no file meta information: explicit VR little endian, as GDCM guesses
  EXPECT_EQ(refusedField(write(bare.b, "preamble_bare.dcm")), "");
  DicomBytes big = DicomBytes::preamble();
  big.tag(0x0208, 0x0000);  // (0802,0000) read big endian
  big.b += "UL";
  big.u16(0x0400);
  big.u32(0);
  big.dataSet();  // little endian numbers read as big endian: (0800,6000), a length of 0x0200 ...
  EXPECT_EQ(refusedField(write(big.b, "preamble_big.dcm")).rfind("DICOM element (", 0), 0u);
  // The file ends in the first element after the preamble: GDCM's guess would read a spent stream.
  DicomBytes cut = DicomBytes::preamble();
  cut.b += "\x08";
  EXPECT_EQ(refusedField(write(cut.b, "preamble_cut.dcm")), "DICOM file meta information");
}
