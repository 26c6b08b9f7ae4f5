#include "io/dicom_scan.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace ll::io {

namespace {

// The VRs of PS3.5 Table 6.2-1 (GDCM refuses any other in the file meta information).
bool knownVr(char a, char b) {
  static const char* kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV",
                               "OW", "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  for (const char* v : kVrs)
    if (v[0] == a && v[1] == b) return true;
  return false;
}

// VRs whose explicit-VR header has 2 reserved bytes and a 32-bit length (PS3.5 Table 7.1-1).
bool longVr(char a, char b) {
  static const char* kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
  for (const char* v : kLong)
    if (v[0] == a && v[1] == b) return true;
  return false;
}

// A little-endian 32-bit length.
std::uint64_t le32(const unsigned char* p) {
  return std::uint64_t(p[0]) | (std::uint64_t(p[1]) << 8) | (std::uint64_t(p[2]) << 16) | (std::uint64_t(p[3]) << 24);
}


constexpr std::uint64_t kUndefined = 0xFFFFFFFFu;

// The dictionary VR of the elements GDCM's image reader and ITK's GDCMImageIO read through
// gdcm::Attribute<>, which asserts (Debian builds GDCM with asserts: the process aborts) when the
// element's explicit VR is not compatible with it (gdcmAttribute.h, SetFromDataElement). A fuzz
// finding gave Instance Number the VR SH. "xs" is US or SS (VR::US_SS).
struct AttributeVr {
  unsigned group, element;
  const char* vr;
};
constexpr AttributeVr kAttributeVrs[] = {
    {0x0018, 0x0050, "DS"}, {0x0018, 0x0088, "DS"}, {0x0018, 0x1164, "DS"}, {0x0020, 0x0013, "IS"},
    {0x0020, 0x0032, "DS"}, {0x0020, 0x0037, "DS"}, {0x0028, 0x0002, "US"}, {0x0028, 0x0006, "US"},
    {0x0028, 0x0008, "IS"}, {0x0028, 0x0010, "US"}, {0x0028, 0x0011, "US"}, {0x0028, 0x0030, "DS"},
    {0x0028, 0x0005, "US"}, {0x0028, 0x0100, "US"}, {0x0028, 0x0101, "US"}, {0x0028, 0x0102, "US"}, {0x0028, 0x0103, "US"},
    {0x0028, 0x0106, "xs"}, {0x0028, 0x0107, "xs"}, {0x0028, 0x1050, "DS"}, {0x0028, 0x1051, "DS"},
    {0x0028, 0x1052, "DS"}, {0x0028, 0x1053, "DS"}, {0x0054, 0x0081, "US"}, {0x3004, 0x000C, "DS"},
    {0x3004, 0x000E, "DS"},
    // Overlays: GDCM reads every overlay group 60xx (even xx) through gdcm::Attribute<0x6000, ...>.
    {0x6000, 0x0010, "US"}, {0x6000, 0x0011, "US"}, {0x6000, 0x0015, "IS"}, {0x6000, 0x0050, "SS"},
    {0x6000, 0x0100, "US"}, {0x6000, 0x0102, "US"},
};

// The VR an element of the table must have, or nullptr when the element is not in it.
const char* attributeVr(unsigned group, unsigned element) {
  const unsigned overlay = (group & 0xFF01) == 0x6000 ? 0x6000 : group;  // the groups 6000 to 601E
  for (const AttributeVr& a : kAttributeVrs)
    if (a.group == overlay && a.element == element) return a.vr;
  return nullptr;
}

// gdcm::VR::Compatible for the table's VRs: the same VR, UN (the value is read as the
// dictionary says), or US / SS for "xs".
bool attributeVrCompatible(const char* want, char a, char b) {
  if (a == 'U' && b == 'N') return true;
  if (want[0] == 'x') return (a == 'U' || a == 'S') && b == 'S';
  return want[0] == a && want[1] == b;
}

// The size of one value of a binary VR (PS3.5 Table 6.2-1): a length must be a multiple of it.
// GDCM byte-swaps and reads such values in units of this size.
unsigned valueUnit(char a, char b) {
  const std::string vr{a, b};
  if (vr == "US" || vr == "SS" || vr == "OW") return 2;
  if (vr == "UL" || vr == "SL" || vr == "FL" || vr == "OF" || vr == "AT" || vr == "OL") return 4;
  if (vr == "FD" || vr == "OD" || vr == "SV" || vr == "UV" || vr == "OV") return 8;
  return 1;
}

std::string tagField(unsigned group, unsigned element) {
  char tag[32];
  std::snprintf(tag, sizeof tag, "DICOM element (%04X,%04X)", group, element);
  return tag;
}

// A value for a message: its first 32 bytes, other than printable ASCII shown as '?'.
std::string printable(const std::string& s) {
  std::string shown;
  for (char c : s.substr(0, 32)) shown += (c >= 0x20 && c < 0x7F) ? c : '?';
  return s.size() > 32 ? shown + "..." : shown;
}

// The image module's values that GDCM's image reader (and our frame reader through GDCM's pixel
// format) asserts on, collected over a data set and checked together at its end: the file's own,
// and each item's (an icon image in (0088,0200) has its own pixel format; functional groups hold
// a rescale in an item).
struct ImageModule {
  unsigned bitsAllocated = 0;  // 0: not seen
  std::optional<unsigned> bitsStored, highBit, pixelRepresentation;
  bool intercept = false, slope = false;
  // A palette colour image (PhotometricInterpretation as GDCM matches it: a prefix of
  // "PALETTE COLOR"): GDCM's palette reader asserts on a palette it cannot use.
  bool palette = false, segmented = false;
  std::optional<unsigned> descriptor[3][3];  // (0028,1101-1103): entries, first value, bits
  std::optional<std::uint64_t> lutBytes[3];  // (0028,1201-1203)

  void note(const std::filesystem::path& file, unsigned group, unsigned element, const std::string& value,
            std::uint64_t length, bool topLevel, bool bigEndian) {
    const auto us = [&]() -> std::optional<unsigned> {
      if (value.size() < 2) return std::nullopt;
      const auto* p = reinterpret_cast<const unsigned char*>(value.data());
      return bigEndian ? unsigned(p[1] | (p[0] << 8)) : unsigned(p[0] | (p[1] << 8));
    };
    const auto refuse = [&](const std::string& what) { throw InputError(file.string(), tagField(group, element), "expected " + what); };
    if (group == 0x0028 && element == 0x0002) {  // SamplesPerPixel (gdcmPixelFormat.h)
      if (const auto spp = us(); spp && *spp != 1 && *spp != 3 && *spp != 4)
        refuse("SamplesPerPixel 1, 3 or 4, got " + std::to_string(*spp));
    } else if (group == 0x0028 && element == 0x0100) {  // BitsAllocated
      if (const auto ba = us()) {
        // 0 makes GDCM's pixel format "unknown" with BitsStored above it: an assert when it is used.
        if (*ba == 0) refuse("BitsAllocated of at least 1, got 0");
        if (bitsAllocated == 0) bitsAllocated = *ba;
      }
    } else if (group == 0x0028 && element == 0x0101 && !bitsStored) {
      bitsStored = us();
    } else if (group == 0x0028 && element == 0x0102 && !highBit) {
      highBit = us();
    } else if (group == 0x0028 && element == 0x0103 && !pixelRepresentation) {
      pixelRepresentation = us();
    } else if (group == 0x0028 && element == 0x0008 && !value.empty()) {  // NumberOfFrames (IS)
      if (std::strtoll(value.c_str(), nullptr, 10) == 0) refuse("a NumberOfFrames of at least 1");
    } else if (group == 0x0028 && element == 0x1052) {  // RescaleIntercept
      intercept = true;
    } else if (group == 0x0028 && element == 0x1053) {  // RescaleSlope (DS)
      // GDCM asserts that the slope it reads (0 when the text is not a number) is not 0
      // (gdcmImageHelper.cxx, GetRescaleInterceptSlopeValue).
      slope = true;
      char* end = nullptr;
      const double s = std::strtod(value.c_str(), &end);
      if (!value.empty() && (end == value.c_str() || !(s != 0.0) || !std::isfinite(s)))
        refuse("a RescaleSlope that is a non-zero number, got '" + printable(value) + "'");
    } else if (group == 0x0028 && element == 0x0004) {  // PhotometricInterpretation (CS)
      std::string pi = value.c_str();
      while (!pi.empty() && pi.back() == ' ') pi.pop_back();
      pi.erase(0, pi.find_first_not_of(' ') == std::string::npos ? pi.size() : pi.find_first_not_of(' '));
      palette = !pi.empty() && std::string("PALETTE COLOR").rfind(pi, 0) == 0;
    } else if (group == 0x0028 && element >= 0x1101 && element <= 0x1103 && value.size() >= 6) {
      const auto* p = reinterpret_cast<const unsigned char*>(value.data());
      for (int k = 0; k < 3; ++k)
        descriptor[element - 0x1101][k] = bigEndian ? unsigned(p[2 * k + 1] | (p[2 * k] << 8)) : unsigned(p[2 * k] | (p[2 * k + 1] << 8));
    } else if (group == 0x0028 && element >= 0x1201 && element <= 0x1203) {
      lutBytes[element - 0x1201] = length;
    } else if (group == 0x0028 && element >= 0x1221 && element <= 0x1223) {
      segmented = true;
    } else if (group == 0x0008 && element == 0x0010 && topLevel && !value.empty()) {
      // The retired ACR-NEMA Recognition Code: GDCM's ACR-NEMA image reader asserts that the whole
      // value is "ACR-NEMA 1.0" or "ACR-NEMA 2.0", unless it is LIBIDO's code up to a NUL
      // (gdcmPixmapReader.cxx, ReadACRNEMAImage).
      const std::string c = value.c_str();
      if (value != "ACR-NEMA 1.0" && value != "ACR-NEMA 2.0" && c != "ACRNEMA_LIBIDO_1.1" && c != "ACRNEMA_LIBIDO_1.0")
        refuse("a Recognition Code of ACR-NEMA 1.0 or 2.0 (a retired ACR-NEMA element), got '" + printable(value) + "'");
    }
  }

  void check(const std::filesystem::path& file) const {
    const auto refuse = [&](unsigned element, const std::string& what) {
      throw InputError(file.string(), tagField(0x0028, element), "expected " + what);
    };
    if (bitsAllocated != 0) {
      // The sizes GDCM's pixel format has a type for (PixelFormat::GetScalarType asserts on others).
      static const unsigned kSizes[] = {1, 8, 12, 16, 24, 32, 64};
      if (std::find(std::begin(kSizes), std::end(kSizes), bitsAllocated) == std::end(kSizes))
        refuse(0x0100, "BitsAllocated of 1, 8, 12, 16, 24, 32 or 64, got " + std::to_string(bitsAllocated));
      if (bitsStored && (*bitsStored == 0 || *bitsStored > bitsAllocated))
        refuse(0x0101, "BitsStored of 1 to BitsAllocated (" + std::to_string(bitsAllocated) + "), got " + std::to_string(*bitsStored));
      if (highBit && *highBit >= bitsAllocated)
        refuse(0x0102, "HighBit below BitsAllocated (" + std::to_string(bitsAllocated) + "), got " + std::to_string(*highBit));
    }
    if (pixelRepresentation && *pixelRepresentation > 1)
      refuse(0x0103, "PixelRepresentation 0 (unsigned) or 1 (signed), got " + std::to_string(*pixelRepresentation));
    // GDCM has no signed single-bit type (an assert in PixelFormat::GetScalarType).
    if (pixelRepresentation == 1u && bitsAllocated == 1) refuse(0x0103, "PixelRepresentation 0 for BitsAllocated 1, got 1");
    if (intercept && !slope) refuse(0x1053, "a RescaleSlope with the RescaleIntercept (0028,1052)");
    if (!palette) return;
    // GDCM's palette reader (gdcmPixmapReader.cxx, gdcmLookupTable.cxx) asserts on a segmented
    // palette, on BitsAllocated other than 8 or 16, on a missing table, a first mapped value other
    // than 0, and on table data not as long as its descriptor says.
    if (segmented) refuse(0x1221, "no segmented palette (PALETTE COLOR with (0028,1221-1223) is not read)");
    if (bitsAllocated != 8 && bitsAllocated != 16)
      refuse(0x0100, "BitsAllocated 8 or 16 for PALETTE COLOR, got " + std::to_string(bitsAllocated));
    for (unsigned k = 0; k < 3; ++k) {
      const auto& d = descriptor[k];
      if (!d[0] || d[1] != 0u || (d[2] != 8u && d[2] != 16u))
        refuse(0x1101 + k, "a palette descriptor of 3 values: entries, first mapped value 0, 8 or 16 bits");
      const std::uint64_t want = std::uint64_t(*d[0] == 0 ? 65536 : *d[0]) * (*d[2] / 8);
      if (lutBytes[k] != want)
        refuse(0x1201 + k, "palette data of " + std::to_string(want) + " bytes (its descriptor's entries x bits / 8), got " +
                               (lutBytes[k] ? std::to_string(*lutBytes[k]) : std::string("none")));
    }
  }
};

}  // namespace

void checkDicomElementLengths(const std::filesystem::path& file, std::uint64_t memoryCap) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;  // the reader reports it
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  auto readAt = [&](std::uint64_t pos, unsigned char* buf, std::size_t n) {
    if (pos + n > size) return false;
    in.seekg(std::streamoff(pos));
    return bool(in.read(reinterpret_cast<char*>(buf), std::streamsize(n)));
  };
  auto tagName = tagField;
  auto refuse = [&](unsigned group, unsigned element, std::uint64_t len, std::uint64_t at) {
    throw InputError(file.string(), tagName(group, element),
                     "expected at most the " + std::to_string(size > at ? size - at : 0) + " bytes the file has left, declares " +
                         std::to_string(len) + ": the file is truncated or corrupt");
  };
  // The file meta information (group 0002) as GDCM parses it (gdcmFileMetaInformation.cxx):
  // it asserts, and Debian's GDCM keeps asserts, so the process aborts, on a sequence, an
  // undefined length or a truncated element there, and on a file that ends inside or right after
  // the group. PS3.10 7.1 makes the group explicit VR little endian, elements of known VRs.
  auto badMeta = [&](unsigned group, unsigned element, const std::string& what) {
    throw InputError(file.string(), group == 0 && element == 0 ? std::string("DICOM file meta information") : tagName(group, element),
                     "expected " + what + " (the file meta information, group 0002, is corrupt)");
  };

  // Where the data set starts and how GDCM will read the start of the file.
  unsigned char h[12];
  std::uint64_t pos = 0;
  bool inMeta = false, implicitMeta = false, implicitVr = false, tsKnown = false, bigEndian = false;
  // The data set's numbers in its byte order (group 0002 is always little endian).
  auto u16 = [&](const unsigned char* p) { return bigEndian ? unsigned(p[1] | (p[0] << 8)) : unsigned(p[0] | (p[1] << 8)); };
  auto u32 = [&](const unsigned char* p) {
    return bigEndian ? (std::uint64_t(p[3]) | (std::uint64_t(p[2]) << 8) | (std::uint64_t(p[1]) << 16) | (std::uint64_t(p[0]) << 24))
                     : le32(p);
  };
  // GDCM's own test for "a VR here" (VR::GetVRType): a known VR, or "??", its name for INVALID.
  auto vrOrInvalid = [](const unsigned char* p) {
    return knownVr(char(p[0]), char(p[1])) || (p[0] == '?' && p[1] == '?');
  };
  // GDCM's guess of the encoding from the first element at `base` when it finds no file meta
  // information to read (FileMetaInformation::ReadCompat, in its order of tests): sets where the
  // walk starts and how it reads; false where GDCM finds no DICOM there (left to GDCM).
  auto guess = [&](std::uint64_t base) {
    pos = base;
    if (!readAt(base, h, 4)) return false;  // GDCM: "Cannot read very first tag"
    const unsigned group = unsigned(h[0] | (h[1] << 8)), element = unsigned(h[2] | (h[3] << 8));
    if (size - base < 8) {
      // A first element GDCM takes as the start of a data set, cut by the end of the file: GDCM
      // reads on past the end and asserts (gdcmReader.cxx, its element readers); what it
      // refuses itself (no VR to be read, or none it knows) is left to it.
      const bool parsed = group == 0x0002 || group == 0x0008 || group == 0x0800 || element == 0x0010 ||
                          (size - base >= 6 && readAt(base, h, 6) && vrOrInvalid(h + 4));
      if (parsed)
        throw InputError(file.string(), tagName(group, element),
                         "expected a whole element, the file ends after " + std::to_string(size) + " bytes");
      return false;
    }
    readAt(base, h, 8);
    if (group == 0x0002) {
      inMeta = true;
      implicitMeta = !knownVr(char(h[4]), char(h[5]));
    } else if (group == 0x0008) {
      implicitVr = !vrOrInvalid(h + 4);
      tsKnown = true;
    } else if (group == 0x0800) {
      if (!vrOrInvalid(h + 4)) return false;  // implicit big endian (ACR-NEMA): GDCM refuses it
      bigEndian = tsKnown = true;
    } else if (element == 0x0010) {
      implicitVr = !vrOrInvalid(h + 4);
      tsKnown = true;
    } else if (vrOrInvalid(h + 4)) {
      bigEndian = group > 0xFF || element > 0xFF;  // GDCM's guess of the byte order
      tsKnown = true;
    } else if (group == 0 && element == 0 && le32(h + 4) == 4) {
      implicitVr = tsKnown = true;  // a (0000,0000) element first: GDCM reads the rest implicit
    } else {
      return false;  // GDCM finds no DICOM here
    }
    return true;
  };
  if (readAt(128, h, 4) && h[0] == 'D' && h[1] == 'I' && h[2] == 'C' && h[3] == 'M') {
    // GDCM reads group 0002 from a (0002,0000) UL; for anything else it guesses again from the
    // same place (a fuzz finding began (0802,0000) UL there: GDCM read the rest as explicit VR
    // big endian). Its guess runs on the stream that failed to read that first element: on a file
    // that ends there the stream is spent and GDCM asserts (FileMetaInformation::ReadCompat).
    if (!readAt(132, h, 6)) badMeta(0, 0, "a file meta information (group 0002), the file ends after the preamble");
    if (h[0] == 0x02 && h[1] == 0 && h[2] == 0 && h[3] == 0 && h[4] == 'U' && h[5] == 'L') {
      pos = 132;
      inMeta = true;  // explicit VR little endian (PS3.10 7.1)
    } else if (!guess(132)) {
      return;
    }
  } else if (!guess(0)) {
    return;
  }

  // From here the walk follows the data set strictly and refuses what is not a well-formed one,
  // instead of following GDCM's fallbacks for broken files: each of those re-reads the file
  // another way (an unknown VR as a 16-bit-length VR, then as mixed explicit / implicit VR after
  // re-reading the file meta information from a stream it does not clear: the assert in
  // FileMetaInformation::ReadCompat; a sequence whose items overrun it by a search for the next
  // item: the assert in DataSet::ReadWithLength), and the lengths those re-reads find are what
  // GDCM allocated over 1 GB for in a few kB. A file GDCM reads in one pass is what this walk
  // accepts: every element header whole and of a known VR, every length within the file and
  // within the sequence or item that holds it, sequences and items nested and closed, and the
  // image module's values consistent.
  struct Open {
    unsigned group, element;  // the sequence's tag (items: their sequence's)
    bool item;                // an item (else a sequence or encapsulated pixel data)
    bool fragments;           // encapsulated pixel data: items of bytes, not of elements
    bool implicit;            // the VR encoding of the elements inside
    std::uint64_t end;        // its own end, kUndefined until a delimiter closes it
    std::uint64_t limit;      // the nearest defined end around it (or the file's size)
    ImageModule image;        // an item's own image-module values
  };
  std::vector<Open> open;
  ImageModule image;  // the data set's
  auto module = [&]() -> ImageModule& { return open.empty() ? image : open.back().image; };
  // Closing an item checks its values.
  auto close = [&]() {
    if (open.back().item) open.back().image.check(file);
    open.pop_back();
  };
  auto within = [&]() { return open.empty() ? size : open.back().limit; };
  auto containerName = [&](const Open& o) {
    return std::string(o.item ? "an item of " : "") + (o.fragments ? "the encapsulated pixel data " : "the sequence ") +
           tagName(o.group, o.element).substr(14);
  };
  auto enter = [&](unsigned group, unsigned element, bool item, bool fragments, bool implicit, std::uint64_t end) {
    open.push_back({group, element, item, fragments, implicit, end, std::min(within(), end == kUndefined ? size : end), {}});
  };
  // Elements that end past the sequence or item holding them: GDCM's reading of such a sequence
  // searches for the next item and asserts (gdcmDataSet.txx) or re-reads the whole file.
  auto overruns = [&](unsigned group, unsigned element, std::uint64_t endAt) {
    if (open.empty() || endAt <= open.back().limit) return;
    throw InputError(file.string(), tagName(group, element),
                     "expected an element within " + containerName(open.back()) + " (which ends at byte " +
                         std::to_string(open.back().limit) + "), it ends at byte " + std::to_string(endAt));
  };

  // At most this many elements: enough for any header, bounded for a crafted file.
  for (int count = 0; count < 100000; ++count) {
    // Sequences and items of a defined length end where their length says.
    while (!open.empty() && open.back().end != kUndefined && pos >= open.back().end) close();
    if (!open.empty() && pos >= open.back().limit && open.back().limit < size)  // (the file's end: below)
      throw InputError(file.string(), tagName(open.back().group, open.back().element),
                       "expected " + containerName(open.back()) + " to be closed by its delimiter before byte " +
                           std::to_string(open.back().limit));
    if (pos + 4 > size) {
      if (inMeta) badMeta(0, 0, "a data set after the file meta information, the file ends");
      if (!open.empty())
        throw InputError(file.string(), tagName(open.back().group, open.back().element),
                         "expected " + containerName(open.back()) + " to be closed, the file ends inside it");
      break;
    }
    if (!readAt(pos, h, 4)) return;
    if (inMeta && unsigned(h[0] | (h[1] << 8)) != 0x0002) {
      inMeta = false;
      // No transfer syntax in the meta information: GDCM guesses from the first element.
      if (!tsKnown && readAt(pos, h, 8)) implicitVr = !vrOrInvalid(h + 4);
    }
    const unsigned group = inMeta ? unsigned(h[0] | (h[1] << 8)) : u16(h), element = inMeta ? unsigned(h[2] | (h[3] << 8)) : u16(h + 2);
    std::uint64_t len = 0, header = 8;
    if (inMeta) {
      // Every element of the group whole, with a known VR, no sequence, no undefined length.
      if (!readAt(pos, h, 8)) badMeta(group, element, "a whole element, the file ends");
      if (implicitMeta) {
        len = le32(h + 4);
        if (len == kUndefined) badMeta(group, element, "a defined length");
      } else {
        const char a = char(h[4]), b = char(h[5]);
        if (!knownVr(a, b)) badMeta(group, element, "an explicit VR");
        if (a == 'S' && b == 'Q') badMeta(group, element, "no sequence");
        if (longVr(a, b)) {
          if (!readAt(pos + 8, h + 8, 4)) badMeta(group, element, "a whole element, the file ends");
          len = le32(h + 8);
          header = 12;
          if (len == kUndefined) badMeta(group, element, "a defined length");
        } else {
          len = unsigned(h[6] | (h[7] << 8));
        }
      }
      if (pos + header + len > size) refuse(group, element, len, pos + header);
      if (element == 0x0010 && len > 0 && len < 128) {  // transfer syntax of the data set
        std::string ts(std::size_t(len), '\0');
        if (!readAt(pos + header, reinterpret_cast<unsigned char*>(ts.data()), ts.size())) return;
        while (!ts.empty() && (ts.back() == '\0' || ts.back() == ' ')) ts.pop_back();
        if (ts == "1.2.840.10008.1.2.1.99") return;  // a deflated data set is not followed
        implicitVr = ts == "1.2.840.10008.1.2";
        bigEndian = ts == "1.2.840.10008.1.2.2";  // explicit VR big endian (retired)
        tsKnown = true;
      }
      pos += header + len;
      continue;
    }
    // An element header cut by the end of the file (a tag, maybe a VR, no whole length): GDCM
    // reads on past the end and asserts ("Should not happen" in its element readers).
    auto cut = [&]() {
      throw InputError(file.string(), tagName(group, element),
                       "expected a whole element, the file ends " + std::to_string(size - pos) + " bytes into it");
    };
    if (!readAt(pos, h, 8)) cut();
    const bool inSequence = !open.empty() && !open.back().item;
    if (group == 0xFFFE) {  // items and delimiters: a tag and a 32-bit length
      len = u32(h + 4);
      if (inSequence && element == 0xE000) {
        if (len != kUndefined) {
          if (pos + 8 + len > size) refuse(group, element, len, pos + 8);
          overruns(group, element, pos + 8 + len);
        }
        if (open.back().fragments) {  // a fragment of encapsulated pixel data: bytes
          if (len == kUndefined)
            throw InputError(file.string(), tagName(group, element), "expected a defined length for a fragment of encapsulated pixel data");
          pos += 8 + len;
        } else {
          const Open seq = open.back();
          enter(seq.group, seq.element, true, false, seq.implicit, len == kUndefined ? kUndefined : pos + 8 + len);
          pos += 8;
        }
        continue;
      }
      if (inSequence && element == 0xE0DD && open.back().end == kUndefined) {  // sequence delimiter
        close();
        pos += 8;
        continue;
      }
      if (!inSequence && element == 0xE00D && !open.empty() && open.back().end == kUndefined) {  // item delimiter
        close();
        pos += 8;
        continue;
      }
      throw InputError(file.string(), tagName(group, element),
                       "expected " + (open.empty() ? std::string("a data element, not an item or delimiter, outside any sequence")
                                                   : inSequence ? "an item (FFFE,E000) or the delimiter of " + containerName(open.back())
                                                                : "a data element or the delimiter of " + containerName(open.back())));
    }
    if (inSequence)
      throw InputError(file.string(), tagName(group, element), "expected an item (FFFE,E000) in " + containerName(open.back()));
    const bool implicitHere = open.empty() ? implicitVr : open.back().implicit;
    // Pixel data: the image's own at the top level; an icon's may sit in a sequence.
    const bool pixelTag = group == 0x7FE0 && element == 0x0010, pixelData = pixelTag && open.empty();
    char vrA = 0, vrB = 0;  // the explicit VR, 0 in implicit VR
    bool sequence = false, sequenceImplicit = implicitHere;
    if (implicitHere) {
      len = u32(h + 4);
      // GDCM's reading of a GE file with 13-byte values reads 10 (gdcmImplicitDataElement.txx).
      if (len == 13 && !(group == 0x0008 && (element == 0x0070 || element == 0x0080))) len = 10;
      sequence = len == kUndefined && !pixelTag;
      // A defined-length sequence in implicit VR: GDCM keeps its bytes and parses them as items
      // where the value is read as a sequence; so does this walk.
      unsigned char first[4];
      if (len != kUndefined && len >= 8 && readAt(pos + 8, first, 4) && u16(first) == 0xFFFE && u16(first + 2) == 0xE000)
        sequence = true;
    } else {
      vrA = char(h[4]);
      vrB = char(h[5]);
      if (!knownVr(vrA, vrB)) {
        // GDCM re-reads a data set with an unknown VR (or none) in other encodings, whose lengths
        // are what it allocated over 1 GB for in the fuzz findings; a VR is required.
        std::string shown;
        for (char c : {vrA, vrB}) shown += (c >= 0x20 && c < 0x7F) ? c : '?';
        throw InputError(file.string(), tagName(group, element),
                         pixelData ? std::string("expected pixel data with a VR (OB, OW, ...)")
                                   : "expected a VR of PS3.5 (explicit VR transfer syntax), got '" + shown + "'");
      }
      // GDCM asserts that pixel data is not a sequence, and that undefined-length (encapsulated)
      // pixel data is OB, OW or UN (gdcmExplicitDataElement.txx).
      if (pixelTag && !((vrA == 'O' && (vrB == 'B' || vrB == 'W')) || (vrA == 'U' && vrB == 'N')))
        throw InputError(file.string(), tagName(group, element), std::string("expected pixel data of VR OB, OW or UN, got ") + vrA + vrB);
      if (longVr(vrA, vrB)) {
        if (!readAt(pos + 8, h + 8, 4)) cut();
        len = u32(h + 8);
        header = 12;
        const bool un = vrA == 'U' && vrB == 'N';
        sequence = (vrA == 'S' && vrB == 'Q') || (un && len == kUndefined);
        sequenceImplicit = un;  // CP-246: a UN of undefined length holds implicit VR items
        // An undefined length is for sequences, UN (CP-246) and encapsulated pixel data only;
        // GDCM asserts on any other (gdcmExplicitDataElement.txx).
        if (len == kUndefined && !sequence && !pixelTag)
          throw InputError(file.string(), tagName(group, element),
                           std::string("expected a defined length for VR ") + vrA + vrB +
                               " (only SQ, UN and encapsulated pixel data may have an undefined one)");
      } else {
        len = u16(h + 6);
        // GDCM's reading of a buggy private UL of 6 bytes reads 4 (gdcmExplicitDataElement.txx).
        if (len == 6 && group == 0x0009 && vrA == 'U' && vrB == 'L') len = 4;
      }
      if (const unsigned unit = valueUnit(vrA, vrB); unit > 1 && len != kUndefined && len % unit != 0)
        throw InputError(file.string(), tagName(group, element),
                         std::string("expected a length that is a multiple of ") + std::to_string(unit) + " for VR " + vrA + vrB +
                             ", got " + std::to_string(len));
      if (const char* want = attributeVr(group, element); want && !attributeVrCompatible(want, vrA, vrB))
        throw InputError(file.string(), tagName(group, element),
                         std::string("expected VR ") + (want[0] == 'x' ? "US or SS" : want) + ", got " + vrA + vrB);
    }
    // Pixel data (an icon's too) without a non-zero BitsAllocated before it: GDCM's pixel format
    // is "unknown", with BitsStored above BitsAllocated (an assert in gdcmPixelFormat.cxx).
    if (pixelTag && module().bitsAllocated == 0)
      throw InputError(file.string(), tagName(group, element), "expected BitsAllocated (0028,0100) before the pixel data");
    if (pixelData) {
      if (len != kUndefined && pos + header + len > size) {
        // Pixel data past the end is left to the frame reader, which names the frames it expected
        // and both byte counts (GDCM reads what is there), as long as what GDCM allocates for it
        // first is within the memory cap (1.77 GB declared in a 2 kB fuzz finding).
        if (len > memoryCap)
          throw InputError(file.string(), tagName(group, element),
                           "expected pixel data within the memory cap of " + std::to_string(memoryCap) +
                               " bytes (--mem-cap-gib), declares " + std::to_string(len) + " bytes and the file has " +
                               std::to_string(size - pos - header) + " left");
        break;
      }
    }
    if (pixelTag && len == kUndefined) {  // encapsulated: an offset table and fragments, as items
      enter(group, element, false, true, false, kUndefined);
      pos += header;
      continue;
    }
    if (len != kUndefined) {
      if (pos + header + len > size) refuse(group, element, len, pos + header);
      overruns(group, element, pos + header + len);
    }
    if (sequence) {
      enter(group, element, false, false, sequenceImplicit, len == kUndefined ? kUndefined : pos + header + len);
      pos += header;
      continue;
    }
    // The values GDCM's image reader asserts on; the image module's own are those of the data
    // set, not of its sequences (functional groups keep theirs in sequences).
    std::string value;  // its first 256 bytes: more than any of the values checked has
    if (len > 0) {
      value.resize(std::size_t(std::min<std::uint64_t>(len, 256)));
      if (!readAt(pos + header, reinterpret_cast<unsigned char*>(value.data()), value.size())) return;
    }
    module().note(file, group, element, value, len, open.empty(), bigEndian);
    pos += header + len;
  }
  image.check(file);
}

}  // namespace ll::io
