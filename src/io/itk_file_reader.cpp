// NRRD and MetaImage through ITK (geometry and values exactly as the header says, LPS -> RAS).
#include <algorithm>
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

// MetaIO prints "data not read completely" and returns a short read instead of failing, so the
// size of uncompressed MetaImage data is checked here first, from the header's own keys.
void checkMetaImageSize(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line, dataFile, type;
  std::vector<std::int64_t> dims;
  std::int64_t channels = 1, headerSize = 0;
  bool compressed = false;
  int lineNo = 0;
  while (std::getline(f, line)) {
    ++lineNo;
    // The header is text up to ElementDataFile. MetaIO (ITK 5.2) reads past a buffer on some
    // binary header lines (a heap overflow fuzz_metaimage found), so they are refused first.
    for (unsigned char c : line)
      if (c < 0x20 && c != '\t' && c != '\r') {
        char what[96];
        std::snprintf(what, sizeof what, "expected text lines 'Key = Value', found byte 0x%02X on line %d", c, lineNo);
        throw InputError(path.string(), "MetaImage header", what);
      }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t\r"), e = t.find_last_not_of(" \t\r");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    const std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    std::istringstream vs(val);
    if (key == "DimSize") { std::int64_t d; while (vs >> d) dims.push_back(d); }
    else if (key == "ElementType") type = val;
    else if (key == "ElementNumberOfChannels") vs >> channels;
    else if (key == "CompressedData") compressed = val == "True" || val == "true";
    else if (key == "HeaderSize") vs >> headerSize;
    else if (key == "ElementDataFile") { dataFile = val; break; }
  }
  if (compressed || dataFile.empty() || dims.empty() || headerSize < 0) return;  // ITK checks the rest
  static const std::map<std::string, std::uint64_t> sizes = {
      {"MET_UCHAR", 1}, {"MET_CHAR", 1}, {"MET_SHORT", 2}, {"MET_USHORT", 2}, {"MET_INT", 4}, {"MET_UINT", 4},
      {"MET_LONG", 4}, {"MET_ULONG", 4}, {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}, {"MET_FLOAT", 4}, {"MET_DOUBLE", 8}};
  auto it = sizes.find(type);
  if (it == sizes.end()) return;
  std::uint64_t need = it->second * std::uint64_t(std::max<std::int64_t>(channels, 1));
  for (std::int64_t d : dims) {
    if (d <= 0 || need > (std::uint64_t(1) << 62) / std::uint64_t(d)) return;
    need *= std::uint64_t(d);
  }
  std::filesystem::path data;
  std::uint64_t have = 0;
  std::error_code ec;
  if (dataFile == "LOCAL") {
    const auto pos = f.tellg();
    if (pos < 0) return;
    data = path;
    const auto total = std::filesystem::file_size(path, ec);
    if (ec) return;
    have = total > std::uint64_t(pos) ? total - std::uint64_t(pos) : 0;
  } else {
    if (dataFile.find('%') != std::string::npos || dataFile.rfind("LIST", 0) == 0) return;  // slice lists: ITK
    data = path.parent_path() / dataFile;
    const auto total = std::filesystem::file_size(data, ec);
    if (ec) throw InputError(data.string(), "ElementDataFile", "expected a readable data file: " + ec.message());
    have = total > std::uint64_t(headerSize) ? total - std::uint64_t(headerSize) : 0;
  }
  if (have < need)
    throw InputError(data.string(), "ElementDataFile", "expected " + std::to_string(need) + " bytes (DimSize x ElementType), the file holds " +
                                                          std::to_string(have) + " (truncated?)");
}

}  // namespace

Volume readItkFile(const std::filesystem::path& path, const std::string& format, const ReadOptions& opt) {
  const std::string file = path.string();
  if (format != "nrrd") checkMetaImageSize(path);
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
