#include "io/dicom_scan.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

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

// Two capitals: read as a VR (an unknown one as a short VR: a 16-bit length).
bool vrLike(char a, char b) { return a >= 'A' && a <= 'Z' && b >= 'A' && b <= 'Z'; }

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
    {0x0028, 0x0100, "US"}, {0x0028, 0x0101, "US"}, {0x0028, 0x0102, "US"}, {0x0028, 0x0103, "US"},
    {0x0028, 0x0106, "xs"}, {0x0028, 0x0107, "xs"}, {0x0028, 0x1050, "DS"}, {0x0028, 0x1051, "DS"},
    {0x0028, 0x1052, "DS"}, {0x0028, 0x1053, "DS"}, {0x0054, 0x0081, "US"}, {0x3004, 0x000C, "DS"},
    {0x3004, 0x000E, "DS"},
};

// The VR an element of the table must have, or nullptr when the element is not in it.
const char* attributeVr(unsigned group, unsigned element) {
  for (const AttributeVr& a : kAttributeVrs)
    if (a.group == group && a.element == element) return a.vr;
  return nullptr;
}

// gdcm::VR::Compatible for the table's VRs: the same VR, UN (the value is read as the
// dictionary says), or US / SS for "xs".
bool attributeVrCompatible(const char* want, char a, char b) {
  if (a == 'U' && b == 'N') return true;
  if (want[0] == 'x') return (a == 'U' || a == 'S') && b == 'S';
  return want[0] == a && want[1] == b;
}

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
  auto tagName = [](unsigned group, unsigned element) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "DICOM element (%04X,%04X)", group, element);
    return std::string(tag);
  };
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
  std::uint64_t dataStart = 0;  // where the data set begins (after group 0002)
  bool bitsAllocated = false;   // (0028,0100) seen, non-zero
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
  if (readAt(128, h, 4) && h[0] == 'D' && h[1] == 'I' && h[2] == 'C' && h[3] == 'M') {
    pos = 132;
    inMeta = true;  // GDCM reads group 0002 first, explicit VR
  } else {
    // No preamble: GDCM guesses from the first element (FileMetaInformation::ReadCompat, in its
    // order of tests); so does this walk, and leaves what GDCM refuses to GDCM.
    if (!readAt(0, h, 4)) return;  // GDCM: "Cannot read very first tag"
    const unsigned group = unsigned(h[0] | (h[1] << 8)), element = unsigned(h[2] | (h[3] << 8));
    if (size < 8) {
      // A first element GDCM takes as the start of a data set, cut by the end of the file: GDCM
      // reads on past the end and asserts (gdcmReader.cxx, its element readers); what it
      // refuses itself (no VR to be read, or none it knows) is left to it.
      const bool parsed = group == 0x0002 || group == 0x0008 || group == 0x0800 || element == 0x0010 ||
                          (size >= 6 && readAt(0, h, 6) && vrOrInvalid(h + 4));
      if (parsed)
        throw InputError(file.string(), tagName(group, element),
                         "expected a whole element, the file ends after " + std::to_string(size) + " bytes");
      return;
    }
    readAt(0, h, 8);
    if (group == 0x0002) {
      inMeta = true;
      implicitMeta = !knownVr(char(h[4]), char(h[5]));
    } else if (group == 0x0008) {
      implicitVr = !vrOrInvalid(h + 4);
      tsKnown = true;
    } else if (group == 0x0800) {
      if (!vrOrInvalid(h + 4)) return;  // implicit big endian (ACR-NEMA): GDCM refuses it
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
      return;  // GDCM finds no DICOM here
    }
  }

  // At most this many elements: enough for any header, bounded for a crafted file.
  for (int count = 0; count < 100000; ++count) {
    if (pos + 4 > size) {
      if (inMeta) badMeta(0, 0, "a data set after the file meta information, the file ends");
      return;
    }
    if (!readAt(pos, h, 4)) return;
    if (inMeta && unsigned(h[0] | (h[1] << 8)) != 0x0002) {
      inMeta = false;
      dataStart = pos;
      // No transfer syntax in the meta information: GDCM guesses from the first element.
      if (!tsKnown && readAt(pos, h, 8)) implicitVr = !vrOrInvalid(h + 4);
    }
    const unsigned group = inMeta ? unsigned(h[0] | (h[1] << 8)) : u16(h), element = inMeta ? unsigned(h[2] | (h[3] << 8)) : u16(h + 2);
    std::uint64_t len = 0, header = 8;
    bool sequence = false;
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
    if (group == 0xFFFE) {  // item / delimiters: tag + 32-bit length; an item's elements follow
      len = u32(h + 4);
      pos += 8;
      if (element == 0xE000 && len != kUndefined && pos + len > size) refuse(group, element, len, pos);
      continue;
    }
    if (!implicitVr && !knownVr(char(h[4]), char(h[5])) && group == 0x7FE0 && element == 0x0010)
      // GDCM's fallback reads pixel data with an unknown VR as a long VR and asserts on the
      // reserved bytes (gdcmVR16ExplicitDataElement.txx).
      throw InputError(file.string(), tagName(group, element), "expected pixel data with a VR (OB, OW, ...)");
    if (!implicitVr && !knownVr(char(h[4]), char(h[5]))) {
      // An unknown VR (GDCM's INVALID, which it reads like a long VR: 2 reserved bytes and a
      // 32-bit length; a mutated "DS" declared 892 MB of ASCII digits) or no VR at all.
      if (readAt(pos + 8, h + 8, 4)) {
        const std::uint64_t longLen = u32(h + 8);
        if (longLen != kUndefined && pos + 12 + longLen > size) refuse(group, element, longLen, pos + 12);
      }
      if (bigEndian) {
        // GDCM's fallback for a VR it cannot read re-reads the whole data set as little endian,
        // explicit where a VR is and implicit where none is; so does this walk.
        bigEndian = false;
        pos = dataStart;
        continue;
      }
    }
    if (implicitVr) {
      len = u32(h + 4);
      sequence = len == kUndefined;  // undefined length in implicit VR: a sequence (or pixel data)
    } else if (!vrLike(char(h[4]), char(h[5]))) {
      // No VR where explicit VR was declared: GDCM's fallbacks then read the element as implicit
      // VR (a 32-bit length after the tag: the fuzz findings' 1.1 and 1.5 GB); so does the walk.
      len = u32(h + 4);
      sequence = len == kUndefined;
    } else if (longVr(char(h[4]), char(h[5]))) {
      if (!readAt(pos + 8, h + 8, 4)) cut();
      len = u32(h + 8);
      header = 12;
      sequence = h[4] == 'S' && h[5] == 'Q';
      // An undefined length is for sequences, UN (CP-246) and encapsulated pixel data only;
      // GDCM asserts on any other (gdcmExplicitDataElement.txx).
      const bool un = h[4] == 'U' && h[5] == 'N';
      if (len == kUndefined && !sequence && !un && !(group == 0x7FE0 && element == 0x0010))
        throw InputError(file.string(), tagName(group, element),
                         std::string("expected a defined length for VR ") + char(h[4]) + char(h[5]) +
                             " (only SQ, UN and encapsulated pixel data may have an undefined one)");
    } else {
      len = u16(h + 6);  // a short VR, or two capitals GDCM does not know, as before
    }
    // Pixel data without a non-zero BitsAllocated before it: GDCM's pixel format is "unknown",
    // with BitsStored above BitsAllocated (an assert in gdcmPixelFormat.cxx).
    if (group == 0x7FE0 && element == 0x0010 && !bitsAllocated)
      throw InputError(file.string(), tagName(group, element), "expected BitsAllocated (0028,0100) before the pixel data");
    // Pixel data past the end is left to the frame reader, which names the frames it expected
    // and both byte counts, as long as what GDCM allocates for it first is within the memory cap
    // (1.77 GB declared in a 2 kB fuzz finding); encapsulated pixel data is not a list of
    // elements: the walk ends. Elements after whole pixel data are walked on (GDCM reads them too).
    if (group == 0x7FE0 && element == 0x0010 && len != kUndefined && pos + header + len > size && len > memoryCap)
      throw InputError(file.string(), tagName(group, element),
                       "expected pixel data within the memory cap of " + std::to_string(memoryCap) + " bytes (--mem-cap-gib), declares " +
                           std::to_string(len) + " bytes and the file has " + std::to_string(size - pos - header) + " left");
    if (group == 0x7FE0 && element == 0x0010 && (len == kUndefined || pos + header + len > size)) return;
    if (len != kUndefined && pos + header + len > size) refuse(group, element, len, pos + header);
    if (!implicitVr && vrLike(char(h[4]), char(h[5]))) {
      if (const char* want = attributeVr(group, element); want && !attributeVrCompatible(want, char(h[4]), char(h[5])))
        throw InputError(file.string(), tagName(group, element),
                         std::string("expected VR ") + (want[0] == 'x' ? "US or SS" : want) + ", got " + char(h[4]) + char(h[5]));
    }
    // Values GDCM's image reader asserts on (gdcmPixelFormat.h, gdcmPixmapReader.cxx).
    if (group == 0x0028 && element == 0x0002 && len >= 2 && len != kUndefined) {  // SamplesPerPixel (US)
      unsigned char v[2];
      if (!readAt(pos + header, v, 2)) return;
      const unsigned spp = u16(v);
      if (spp != 1 && spp != 3 && spp != 4)
        throw InputError(file.string(), tagName(group, element), "expected SamplesPerPixel 1, 3 or 4, got " + std::to_string(spp));
    }
    if (group == 0x0028 && element == 0x0100 && len >= 2 && len != kUndefined) {  // BitsAllocated (US)
      unsigned char v[2];
      if (!readAt(pos + header, v, 2)) return;
      // 0 makes GDCM's pixel format "unknown" with BitsStored above it: an assert when it is used.
      if (u16(v) == 0) throw InputError(file.string(), tagName(group, element), "expected BitsAllocated of at least 1, got 0");
      bitsAllocated = true;
    }
    if (group == 0x0028 && element == 0x0008 && len < 64) {  // NumberOfFrames (IS)
      std::string text(std::size_t(len), '\0');
      if (len > 0 && !readAt(pos + header, reinterpret_cast<unsigned char*>(text.data()), text.size())) return;
      long long frames = 0;
      std::sscanf(text.c_str(), "%lld", &frames);
      if (len > 0 && frames == 0)
        throw InputError(file.string(), tagName(group, element), "expected a NumberOfFrames of at least 1");
    }
    if (group == 0x0008 && element == 0x0010 && len < 256) {
      // The retired ACR-NEMA Recognition Code: GDCM's image reader asserts that it names ACR-NEMA
      // or MIPS 2.0 (gdcmPixmapReader.cxx), or LIBIDO's reversed form.
      std::string code(std::size_t(len), '\0');
      if (len > 0 && !readAt(pos + header, reinterpret_cast<unsigned char*>(code.data()), code.size())) return;
      static const char* kCodes[] = {"ACR-NEMA", "ACRNEMA", "MIPS 2.0", "CANRME_AILIBOD1_1."};
      bool known = false;
      for (const char* c : kCodes) known = known || code.rfind(c, 0) == 0;
      if (!known) {
        std::string shown;
        for (char c : code) shown += (c >= 0x20 && c < 0x7F) ? c : '?';
        throw InputError(file.string(), tagName(group, element),
                         "expected a Recognition Code naming ACR-NEMA or MIPS 2.0 (a retired ACR-NEMA element), got '" + shown + "'");
      }
    }
    pos += header;
    // A sequence's items are walked in place (their elements are checked like the others).
    if (!sequence && len != kUndefined) pos += len;
  }
}

}  // namespace ll::io
