// NRRD and MetaImage through ITK (geometry and values exactly as the header says, LPS -> RAS).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/itk_volume_io.hpp"

namespace ll::io::detail {

namespace {

// ITK 5.2's MetaIO trusts its header: it reads NDims values for every array-valued key (NDims^2
// for TransformMatrix) into fixed arrays, allocates CompressedDataSize bytes before reading them,
// and prints "data not read completely" and returns a short read instead of failing. So the header
// MetaIO will read (every line up to ElementDataFile, where it stops too) is checked here first:
// text lines, NDims in MetaIO's own range, DimSize, ElementNumberOfChannels and ElementType as the
// format defines them, and the declared data (uncompressed size, or CompressedDataSize) within the
// data file. Hand-written, because MetaIO offers no validating parse; fuzz_metaimage found each.
void checkMetaImageHeader(const std::filesystem::path& path, std::uint64_t memoryCap) {
  const std::string file = path.string();
  std::ifstream f(path, std::ios::binary);
  std::string line, dataFile, type;
  std::vector<std::int64_t> dims;
  std::int64_t nDims = -1, channels = 1, headerSize = 0, compressedSize = -1;
  bool compressed = false;
  int lineNo = 0;
  // A whole number in [lo, hi] as the value of `key` ("3", "3.0"; MetaIO reads numbers as double).
  auto whole = [&](const std::string& key, const std::string& val, double lo, double hi, const char* what) {
    std::istringstream vs(val);
    double d = 0;
    std::string rest;
    if (!(vs >> d) || (vs >> rest) || !(d >= lo && d <= hi) || d != std::floor(d))
      throw InputError(file, key, std::string("expected ") + what + ", got '" + val + "'");
    return std::int64_t(d);
  };
  while (std::getline(f, line)) {
    ++lineNo;
    // The header is text: MetaIO (ITK 5.2) reads past a buffer on some binary header lines (a
    // heap overflow fuzz_metaimage found).
    // Carriage returns inside a line hid a key from this check that MetaIO still read (an
    // ElementDataFile followed by a run of them: a division by zero in MetaIO that fuzz_metaimage
    // found); only a CRLF line end is text.
    for (std::size_t ci = 0; ci < line.size(); ++ci)
      if (const unsigned char c = line[ci]; c < 0x20 && c != '\t' && !(c == '\r' && ci + 1 == line.size())) {
        char what[96];
        std::snprintf(what, sizeof what, "expected text lines 'Key = Value', found byte 0x%02X on line %d", c, lineNo);
        throw InputError(file, "MetaImage header", what);
      }
    const auto eq = line.find_first_of("=:");  // MetaIO's key ends at either
    {
      // MetaIO copies an unknown key into a 255-byte name (strcpy: a buffer overflow that
      // fuzz_metaimage found); it reads keys of up to 500 characters.
      const auto b = line.find_first_not_of(" \t");
      const auto e = std::min(line.find_first_of("=:\r"), line.size());
      if (b != std::string::npos && e > b && e - b > 254)
        throw InputError(file, "MetaImage header", "expected keys of at most 254 characters, line " + std::to_string(lineNo) + " has one of " +
                                                       std::to_string(e - b));
    }
    if (eq == std::string::npos) {
      // MetaIO's key runs on to the next '=' across lines, so the next line's key ("ElementDataFile")
      // is not seen where this check sees it, and MetaIO reads binary data as header (a heap
      // overflow in MetaImage::ReadStream that fuzz_metaimage found behind a cut-off key).
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      throw InputError(file, "MetaImage header", "expected 'Key = Value' on line " + std::to_string(lineNo) + ", got no '='");
    }
    auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t\r"), e = t.find_last_not_of(" \t\r");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    const std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    if (key == "NDims") {
      // MetaIO keeps at most 10 dimensions (its MetaObject arrays); LayerLens reads 2 to 4 (below).
      nDims = whole(key, val, 1, 10, "a whole number of dimensions from 1 to 10");
    } else if (key == "DimSize") {
      if (nDims < 0) throw InputError(file, key, "expected NDims before DimSize");
      std::istringstream vs(val);
      std::string tok;
      while (vs >> tok) dims.push_back(whole(key, tok, 1, 9.2e18, "NDims positive whole sizes"));
      if (std::int64_t(dims.size()) != nDims)
        throw InputError(file, key, "expected " + std::to_string(nDims) + " sizes (NDims), got " + std::to_string(dims.size()));
    } else if (key == "ElementType") {
      type = val;
    } else if (key == "ElementNumberOfChannels") {
      channels = whole(key, val, 1, 1 << 16, "a whole number of channels from 1 to 65536");
    } else if (key == "CompressedData") {
      compressed = val == "True" || val == "true";
    } else if (key == "CompressedDataSize") {
      compressedSize = whole(key, val, 0, 9.2e18, "a whole number of bytes");
    } else if (key == "HeaderSize") {
      headerSize = whole(key, val, -1, 9.2e18, "-1 (data at the end of the file) or a whole number of bytes");
    } else if (key == "ElementDataFile") {
      // MetaIO reads an empty name as the file itself and sizes its buffer from a failed
      // stream position (new[] of 2^64 - 1 bytes, a fuzz_metaimage finding).
      if (val.empty()) throw InputError(file, key, "expected LOCAL or the name of the data file");
      dataFile = val;
      break;
    }
  }
  if (dataFile.empty() || dims.empty()) return;  // not an image MetaIO can read: ITK says so
  static const std::map<std::string, std::uint64_t> sizes = {
      {"MET_UCHAR", 1}, {"MET_CHAR", 1}, {"MET_SHORT", 2}, {"MET_USHORT", 2}, {"MET_INT", 4}, {"MET_UINT", 4},
      {"MET_LONG", 4}, {"MET_ULONG", 4}, {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}, {"MET_FLOAT", 4}, {"MET_DOUBLE", 8}};
  auto it = sizes.find(type);
  if (it == sizes.end()) {
    std::string list;
    for (const auto& [name, bytes] : sizes) list += (list.empty() ? "" : ", ") + name;
    throw InputError(file, "ElementType", "expected one of " + list + ", got '" + type + "'");
  }
  // dims x channels x type, refused past the memory cap before MetaIO sizes a buffer from it.
  std::uint64_t need = it->second * std::uint64_t(channels);
  double needed = double(need);  // the figure for the message, without overflow
  for (std::int64_t d : dims) needed *= double(d);
  for (std::int64_t d : dims) {
    if (need > memoryCap / std::uint64_t(d)) {
      char what[160];
      std::snprintf(what, sizeof what, "expected an image within the memory cap of %llu bytes (--mem-cap-gib), "
                    "DimSize x ElementNumberOfChannels x ElementType is %.4g bytes", (unsigned long long)memoryCap, needed);
      throw InputError(file, "DimSize", what);
    }
    need *= std::uint64_t(d);
  }
  if (dataFile.find('%') != std::string::npos) {
    // A numbered slice list, "PATTERN MIN MAX STEP": MetaIO divides by STEP (a zero one raised
    // SIGFPE in fuzz_metaimage); the files themselves are ITK's to read.
    std::istringstream ls(dataFile);
    std::string pattern, rest;
    long long lo = 0, hi = 0, step = 0;
    if (!(ls >> pattern >> lo >> hi >> step) || (ls >> rest) || step == 0)
      throw InputError(file, "ElementDataFile", "expected 'PATTERN MIN MAX STEP' with a non-zero STEP for a numbered slice list, got '" +
                                                    dataFile + "'");
    return;
  }
  if (dataFile.rfind("LIST", 0) == 0) {
    // An explicit list of slice files, one name a line after the header. MetaIO opens each and
    // sizes its buffer from the stream, so a name it cannot open made it allocate 2^64 - 1 bytes
    // (a fuzz_metaimage finding): every name must be a non-empty file beside the header.
    std::string name;
    std::int64_t listed = 0;
    while (listed < dims.back() && std::getline(f, name)) {
      while (!name.empty() && (name.back() == '\r' || name.back() == ' ' || name.back() == '\t')) name.pop_back();
      if (name.empty()) continue;
      const std::filesystem::path slice = path.parent_path() / name;
      std::error_code sec;
      if (!std::filesystem::is_regular_file(slice, sec) || std::filesystem::file_size(slice, sec) == 0 || sec)
        throw InputError(file, "ElementDataFile", "expected LIST to be followed by the names of non-empty slice files, '" +
                                                      slice.string() + "' is not one");
      ++listed;
    }
    if (listed < dims.back())
      throw InputError(file, "ElementDataFile", "expected " + std::to_string(dims.back()) + " slice files after LIST, found " +
                                                    std::to_string(listed));
    return;  // the slices themselves are ITK's to read
  }
  std::filesystem::path data;
  std::uint64_t have = 0;
  std::error_code ec;
  if (dataFile == "LOCAL") {
    const auto pos = f.tellg();
    if (pos < 0) throw InputError(file, "ElementDataFile", "expected the data after the header, the file ends with it");
    data = path;
    const auto total = std::filesystem::file_size(path, ec);
    if (ec) return;
    have = total > std::uint64_t(pos) ? total - std::uint64_t(pos) : 0;
  } else {
    data = path.parent_path() / dataFile;
    const auto total = std::filesystem::file_size(data, ec);
    if (ec) throw InputError(data.string(), "ElementDataFile", "expected a readable data file: " + ec.message());
    have = total > std::uint64_t(std::max<std::int64_t>(headerSize, 0)) ? total - std::uint64_t(std::max<std::int64_t>(headerSize, 0)) : 0;
  }
  if (compressed) {
    // MetaIO allocates CompressedDataSize bytes and reads them; without the key it takes the rest of the file.
    if (have == 0) throw InputError(data.string(), "ElementDataFile", "expected compressed data, the file holds none");
    if (compressedSize > 0 && std::uint64_t(compressedSize) > have)
      throw InputError(data.string(), "CompressedDataSize", "expected at most the " + std::to_string(have) +
                                                                " bytes the file holds, got " + std::to_string(compressedSize) + " (truncated?)");
    return;  // the inflated size is zlib's to check
  }
  if (have < need)
    throw InputError(data.string(), "ElementDataFile", "expected " + std::to_string(need) + " bytes (DimSize x ElementType), the file holds " +
                                                          std::to_string(have) + " (truncated?)");
}

}  // namespace

Volume readItkFile(const std::filesystem::path& path, const std::string& format, const ReadOptions& opt) {
  const std::string file = path.string();
  if (format != "nrrd") checkMetaImageHeader(path, opt.memoryCap);
  ItkRead r = readWithItk(path, format == "nrrd" ? ItkFormat::Nrrd : ItkFormat::Meta, opt.memoryCap, opt.frame);
  Volume& v = r.volume;
  if (r.frames > 0) {
    v.meta()["frames"] = std::to_string(r.frames);
    v.meta()["frame"] = std::to_string(opt.frame);
  }
  checkAffine(v.worldFromVoxel(), file, format == "nrrd" ? "space directions" : "ElementSpacing/TransformMatrix");
  v.meta()["format"] = format;
  v.meta()["stored_as"] = r.fileType;
  v.meta()["geometry_source"] = format == "nrrd" ? "space directions/origin" : "TransformMatrix/Offset/ElementSpacing";
  return std::move(v);
}

}  // namespace ll::io::detail
