#include "io/dicom_scan.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace ll::io {

namespace {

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

bool vrLike(char a, char b) { return a >= 'A' && a <= 'Z' && b >= 'A' && b <= 'Z'; }

}  // namespace

void checkDicomElementLengths(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return;  // the reader reports it
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  auto readAt = [&](std::uint64_t pos, unsigned char* buf, std::size_t n) {
    if (pos + n > size) return false;
    in.seekg(std::streamoff(pos));
    return bool(in.read(reinterpret_cast<char*>(buf), std::streamsize(n)));
  };
  unsigned char magic[4];
  std::uint64_t pos = 0;
  if (readAt(128, magic, 4) && magic[0] == 'D' && magic[1] == 'I' && magic[2] == 'C' && magic[3] == 'M') pos = 132;
  else return;  // no preamble: not a file this walk can trust to be DICOM
  bool implicitVr = false;
  auto refuse = [&](unsigned group, unsigned element, std::uint64_t len, std::uint64_t at) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "DICOM element (%04X,%04X)", group, element);
    throw InputError(file.string(), tag,
                     "declares " + std::to_string(len) + " bytes but the file has " +
                         std::to_string(size > at ? size - at : 0) + " left: the file is truncated or corrupt");
  };
  // At most this many elements: enough for any header, bounded for a crafted file.
  for (int count = 0; count < 100000 && pos + 8 <= size; ++count) {
    unsigned char h[12];
    if (!readAt(pos, h, 8)) return;
    const unsigned group = unsigned(h[0] | (h[1] << 8)), element = unsigned(h[2] | (h[3] << 8));
    std::uint64_t len = 0, header = 8;
    bool sequence = false;
    if (group == 0xFFFE) {  // item / delimiters: tag + 32-bit length; an item's elements follow
      len = le32(h + 4);
      pos += 8;
      if (element == 0xE000 && len != 0xFFFFFFFFu && pos + len > size) refuse(group, element, len, pos);
      continue;
    }
    if (group != 0x0002 && implicitVr) {
      len = le32(h + 4);
      sequence = len == 0xFFFFFFFFu;  // undefined length in implicit VR: a sequence (or pixel data)
    } else {
      if (!vrLike(char(h[4]), char(h[5]))) {
        // No VR where explicit VR was declared: GDCM then reads this element as implicit VR (a
        // 32-bit length: the fuzz findings' 1.1 and 1.5 GB) and goes on; so does this walk.
        len = le32(h + 4);
        sequence = len == 0xFFFFFFFFu;
      } else if (longVr(char(h[4]), char(h[5]))) {
        if (!readAt(pos + 8, h + 8, 4)) return;
        len = le32(h + 8);
        header = 12;
      } else {
        len = unsigned(h[6] | (h[7] << 8));
      }
      if (vrLike(char(h[4]), char(h[5]))) sequence = h[4] == 'S' && h[5] == 'Q';
    }
    // Pixel data past the end is left to the frame reader, which names the frames it expected
    // and both byte counts; encapsulated pixel data is not a list of elements: the walk ends.
    // Elements after whole pixel data are walked on (GDCM reads them too).
    if (group == 0x7FE0 && element == 0x0010 && (len == 0xFFFFFFFFu || pos + header + len > size)) return;
    if (len != 0xFFFFFFFFu && pos + header + len > size) refuse(group, element, len, pos + header);
    if (group == 0x0002 && element == 0x0010 && len > 0 && len < 128) {  // transfer syntax
      std::string ts(std::size_t(len), '\0');
      if (!readAt(pos + header, reinterpret_cast<unsigned char*>(ts.data()), ts.size())) return;
      while (!ts.empty() && (ts.back() == '\0' || ts.back() == ' ')) ts.pop_back();
      // Explicit VR big endian (retired) and deflated data sets are not followed.
      if (ts == "1.2.840.10008.1.2.2" || ts == "1.2.840.10008.1.2.1.99") return;
      implicitVr = ts == "1.2.840.10008.1.2";
    }
    pos += header;
    // A sequence's items are walked in place (their elements are checked like the others).
    if (!sequence && len != 0xFFFFFFFFu) pos += len;
  }
}

}  // namespace ll::io
