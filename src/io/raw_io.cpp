// RAW volumes: JSON sidecar, command-line geometry, and folders of per-slice files.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/raw_sidecar.hpp"

namespace ll::io {

namespace fs = std::filesystem;
using detail::FileType;

namespace {

bool parseFileType(std::string s, FileType& out) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (auto v = parseVoxelType(s)) {
    switch (*v) {
      case VoxelType::UInt8: out = FileType::UInt8; return true;
      case VoxelType::Int16: out = FileType::Int16; return true;
      case VoxelType::UInt16: out = FileType::UInt16; return true;
      case VoxelType::Int32: out = FileType::Int32; return true;
      case VoxelType::Float32: out = FileType::Float32; return true;
    }
  }
  if (s == "int8" || s == "i8" || s == "char") { out = FileType::Int8; return true; }
  if (s == "uint32" || s == "u32" || s == "uint") { out = FileType::UInt32; return true; }
  if (s == "float64" || s == "f64" || s == "double") { out = FileType::Float64; return true; }
  return false;
}

FileType geometryFileType(const RawGeometry& g) {
  FileType t = FileType::Int16;
  if (!g.fileType.empty() && parseFileType(g.fileType, t)) return t;
  parseFileType(std::string(voxelTypeName(g.type)), t);
  return t;
}

const char* kTypes = "uint8, int8, int16, uint16, int32, uint32, float32 or float64";

void setType(RawGeometry& g, const std::string& name, const std::string& file, const std::string& field) {
  FileType t;
  if (!parseFileType(name, t)) throw InputError(file, field, std::string("expected one of ") + kTypes + ", got \"" + name + "\"");
  VoxelType v;
  if (detail::isNative(t, &v)) {
    g.type = v;
    g.fileType.clear();
  } else {
    g.fileType = detail::fileTypeName(t);
  }
}

std::vector<double> parseCsv(const std::string& s, const std::string& file, const std::string& field) {
  std::vector<double> out;
  std::string tok;
  std::stringstream ss(s);
  while (std::getline(ss, tok, ',')) {
    try {
      std::size_t used = 0;
      double v = std::stod(tok, &used);
      while (used < tok.size() && std::isspace((unsigned char)tok[used])) ++used;
      if (used != tok.size()) throw std::invalid_argument(tok);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError(file, field, "expected three comma-separated numbers, got \"" + s + "\"");
    }
  }
  if (out.size() != 3) throw InputError(file, field, "expected three comma-separated numbers, got \"" + s + "\"");
  return out;
}

Mat4 geometryAffine(const RawGeometry& g) { return g.worldFromVoxel ? *g.worldFromVoxel : Mat4::scale(g.spacing); }

}  // namespace

RawGeometry parseRawGeometry(const std::string& dims, const std::string& type, const std::string& spacing,
                             bool bigEndian, std::uint64_t headerBytes, const std::string& context) {
  RawGeometry g;
  auto d = parseCsv(dims, context, "--raw-dims");
  for (double x : d)
    if (!(x >= 1) || x != std::floor(x) || x > 2147483647.0)
      throw InputError(context, "--raw-dims", "expected three whole numbers >= 1, got \"" + dims + "\"");
  g.dims = {std::int64_t(d[0]), std::int64_t(d[1]), std::int64_t(d[2])};
  setType(g, type, context, "--raw-type");
  auto s = parseCsv(spacing, context, "--raw-spacing");
  g.spacing = {s[0], s[1], s[2]};
  detail::checkSpacing(g.spacing, context, "--raw-spacing");
  g.bigEndian = bigEndian;
  g.headerBytes = headerBytes;
  return g;
}

RawSidecar parseRawSidecar(std::string_view text, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    throw InputError(file, "json", "expected valid JSON: " + msg);
  }
  if (!j.is_object()) throw InputError(file, "json", "expected a JSON object at the top level");
  RawSidecar sc;
  RawGeometry& g = sc.geometry;
  auto num = [&](const nlohmann::json& v, const std::string& field) -> double {
    if (!v.is_number()) throw InputError(file, field, "expected a number, got " + std::string(v.type_name()));
    return v.get<double>();
  };
  // dims
  if (!j.contains("dims")) throw InputError(file, "dims", "expected an array of three integers >= 1, it is missing");
  const auto& jd = j["dims"];
  if (!jd.is_array() || jd.size() != 3) throw InputError(file, "dims", "expected an array of three integers >= 1");
  std::int64_t dd[3];
  for (int i = 0; i < 3; ++i) {
    if (!jd[i].is_number_integer() || jd[i].get<std::int64_t>() < 1 || jd[i].get<std::int64_t>() > 2147483647)
      throw InputError(file, "dims", "expected an array of three integers in 1..2^31-1, got " + jd.dump());
    dd[i] = jd[i].get<std::int64_t>();
  }
  g.dims = {dd[0], dd[1], dd[2]};
  // type
  if (!j.contains("type") || !j["type"].is_string())
    throw InputError(file, "type", std::string("expected a string: ") + kTypes);
  setType(g, j["type"].get<std::string>(), file, "type");
  // endianness
  if (j.contains("endianness")) {
    if (!j["endianness"].is_string()) throw InputError(file, "endianness", "expected \"little\" or \"big\"");
    const std::string e = j["endianness"].get<std::string>();
    if (e == "little") g.bigEndian = false;
    else if (e == "big") g.bigEndian = true;
    else throw InputError(file, "endianness", "expected \"little\" or \"big\", got \"" + e + "\"");
  }
  // header_bytes
  if (j.contains("header_bytes")) {
    const auto& h = j["header_bytes"];
    if (!h.is_number_integer() || h.get<std::int64_t>() < 0)
      throw InputError(file, "header_bytes", "expected an integer >= 0, got " + h.dump());
    g.headerBytes = h.get<std::uint64_t>();
  }
  // spacing
  bool haveSpacing = false;
  if (j.contains("spacing")) {
    const auto& s = j["spacing"];
    if (!s.is_array() || s.size() != 3) throw InputError(file, "spacing", "expected an array of three numbers > 0 (mm)");
    g.spacing = {num(s[0], "spacing"), num(s[1], "spacing"), num(s[2], "spacing")};
    detail::checkSpacing(g.spacing, file, "spacing");
    haveSpacing = true;
  }
  // affine
  if (j.contains("affine")) {
    const auto& a = j["affine"];
    if (!a.is_array() || (a.size() != 3 && a.size() != 4))
      throw InputError(file, "affine", "expected 3 or 4 rows of 4 numbers (RAS+ mm, row-major)");
    Mat4 m = Mat4::identity();
    for (std::size_t r = 0; r < a.size(); ++r) {
      if (!a[r].is_array() || a[r].size() != 4) throw InputError(file, "affine", "expected rows of 4 numbers");
      for (int c = 0; c < 4; ++c) m.m[r][c] = num(a[r][std::size_t(c)], "affine");
    }
    if (a.size() == 4 && (m.m[3][0] != 0 || m.m[3][1] != 0 || m.m[3][2] != 0 || m.m[3][3] != 1))
      throw InputError(file, "affine", "expected the last row to be [0, 0, 0, 1]");
    detail::checkAffine(m, file, "affine");
    const Vec3 cs{length(m.column(0)), length(m.column(1)), length(m.column(2))};
    if (haveSpacing)
      for (int i = 0; i < 3; ++i)
        if (std::fabs(cs[i] - g.spacing[i]) > 1e-3 * std::max(1.0, g.spacing[i]))
          throw InputError(file, "spacing", "expected it to equal the affine's column lengths");
    g.spacing = cs;
    g.worldFromVoxel = m;
  }
  if (j.contains("rescale")) {
    const auto& r = j["rescale"];
    if (!r.is_object()) throw InputError(file, "rescale", "expected {\"slope\": s, \"intercept\": i}");
    if (r.contains("slope")) sc.slope = num(r["slope"], "rescale.slope");
    if (r.contains("intercept")) sc.intercept = num(r["intercept"], "rescale.intercept");
    if (!std::isfinite(sc.slope) || sc.slope == 0 || !std::isfinite(sc.intercept))
      throw InputError(file, "rescale", "expected a finite non-zero slope and a finite intercept");
  }
  if (j.contains("data_file")) {
    if (!j["data_file"].is_string() || j["data_file"].get<std::string>().empty())
      throw InputError(file, "data_file", "expected a non-empty file name");
    sc.dataFile = j["data_file"].get<std::string>();
  }
  return sc;
}

std::string makeRawSidecar(const Volume& v, const std::string& dataFile) {
  nlohmann::ordered_json j;
  j["format"] = "layerlens-raw";
  j["version"] = 1;
  j["dims"] = {v.dims().x, v.dims().y, v.dims().z};
  j["type"] = std::string(voxelTypeName(v.type()));
  j["endianness"] = "little";
  const Vec3 s = v.spacing();
  j["spacing"] = {s.x, s.y, s.z};
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r) a.push_back({v.worldFromVoxel().m[r][0], v.worldFromVoxel().m[r][1],
                                           v.worldFromVoxel().m[r][2], v.worldFromVoxel().m[r][3]});
  j["affine"] = a;
  j["rescale"] = {{"slope", v.slope()}, {"intercept", v.intercept()}};
  j["header_bytes"] = 0;
  j["data_file"] = dataFile;
  return j.dump(2) + "\n";
}

namespace detail {

namespace {

// Reads `count` voxels of the geometry's type from `in` at its current position into v.
void readVoxels(std::istream& in, const RawGeometry& g, Volume& v, std::size_t first, std::size_t count,
                const std::string& file) {
  const FileType ft = geometryFileType(g);
  const std::size_t es = fileTypeSize(ft);
  VoxelType native;
  if (isNative(ft, &native)) {
    auto* dst = static_cast<char*>(v.data()) + first * es;
    in.read(dst, std::streamsize(count * es));
    if (std::size_t(in.gcount()) != count * es) throw InputError(file, "data", "expected more voxel bytes, the file ended early");
    if (g.bigEndian) swapInPlace(dst, es, count);
    return;
  }
  std::vector<char> buf(count * es);
  in.read(buf.data(), std::streamsize(buf.size()));
  if (std::size_t(in.gcount()) != buf.size()) throw InputError(file, "data", "expected more voxel bytes, the file ended early");
  convertBuffer(buf.data(), ft, static_cast<char*>(v.data()) + first * voxelSize(v.type()), v.type(), count, g.bigEndian);
}

VoxelType volumeTypeFor(const RawGeometry& g) {
  const FileType ft = geometryFileType(g);
  VoxelType v;
  if (isNative(ft, &v)) return v;
  // uint32 could be int32 when values fit, but that needs the data first; float32 is safe.
  return ft == FileType::Int8 ? VoxelType::Int16 : VoxelType::Float32;
}

Volume readRawWith(const fs::path& dataPath, const RawGeometry& g, double slope, double intercept,
                   const ReadOptions& opt, const std::string& geometryFrom) {
  const std::string file = dataPath.string();
  const FileType ft = geometryFileType(g);
  checkSpacing(g.spacing, file, "spacing");
  if (g.worldFromVoxel) checkAffine(*g.worldFromVoxel, file, "affine");
  const VoxelType vt = volumeTypeFor(g);
  checkVolumeSize(g.dims, vt, opt.memoryCap, file);
  const std::uint64_t need = std::uint64_t(g.dims.count()) * fileTypeSize(ft);
  std::error_code ec;
  const auto size = fs::file_size(dataPath, ec);
  if (ec) throw InputError(file, "path", "expected a readable RAW file: " + ec.message());
  if (g.headerBytes > size || size - g.headerBytes < need) {
    std::ostringstream os;
    os << "expected " << g.headerBytes << " header bytes + " << g.dims.x << "x" << g.dims.y << "x" << g.dims.z << " "
       << fileTypeName(ft) << " = " << (g.headerBytes + need) << " bytes, the file holds " << size;
    throw InputError(file, "dims x type", os.str());
  }
  Volume v(g.dims, vt, geometryAffine(g), opt.memoryCap);
  std::ifstream in(dataPath, std::ios::binary);
  if (!in) throw InputError(file, "path", "expected a readable file, cannot open it");
  in.seekg(std::streamoff(g.headerBytes));
  readVoxels(in, g, v, 0, std::size_t(g.dims.count()), file);
  v.setRescale(slope, intercept);
  v.meta()["format"] = "raw";
  v.meta()["stored_as"] = fileTypeName(ft);
  v.meta()["geometry_source"] = geometryFrom;
  if (size - g.headerBytes > need) v.meta()["raw_note"] = std::to_string(size - g.headerBytes - need) + " trailing bytes ignored";
  return v;
}

std::string readSmallFile(const fs::path& p, std::uint64_t limit) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) throw InputError(p.string(), "path", "expected a readable file: " + ec.message());
  if (size > limit) throw InputError(p.string(), "size", "expected a sidecar of at most " + std::to_string(limit) + " bytes");
  std::ifstream f(p, std::ios::binary);
  std::string s(size, '\0');
  f.read(s.data(), std::streamsize(size));
  return s;
}

}  // namespace

Volume readRaw(const fs::path& path, const ReadOptions& opt) {
  if (opt.raw) return readRawWith(path, *opt.raw, 1.0, 0.0, opt, "command line");
  fs::path sidecar = path;
  sidecar += ".json";
  std::error_code ec;
  if (!fs::exists(sidecar, ec)) {
    sidecar = path;
    sidecar.replace_extension(".json");
  }
  if (!fs::exists(sidecar, ec))
    throw InputError(path.string(), "geometry",
                     "expected a JSON sidecar (" + path.filename().string() + ".json) or --raw-dims/--raw-type/--raw-spacing");
  const RawSidecar sc = parseRawSidecar(readSmallFile(sidecar, 1 << 20), sidecar.string());
  fs::path data = path;
  if (!sc.dataFile.empty()) {
    data = sidecar.parent_path() / sc.dataFile;
    if (fs::path(sc.dataFile).filename() != fs::path(sc.dataFile))
      throw InputError(sidecar.string(), "data_file", "expected a plain file name next to the sidecar");
  }
  Volume v = readRawWith(data, sc.geometry, sc.slope, sc.intercept, opt, "sidecar " + sidecar.filename().string());
  bakeIntegerRescale(v);
  return v;
}

Volume readRawSliceFolder(const fs::path& folder, const ReadOptions& opt) {
  // A folder of equally sized headerless slice files (VTK's quarter.1 ... quarter.93): sorted by
  // the number at the end of the name, each file one k-slice of the geometry in opt.raw.
  const std::string dir = folder.string();
  const RawGeometry& g = *opt.raw;
  std::vector<std::pair<long long, fs::path>> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (!e.is_regular_file()) continue;
    const std::string n = e.path().filename().string();
    std::size_t p = n.size();
    while (p > 0 && std::isdigit((unsigned char)n[p - 1])) --p;
    if (p == n.size() || n.size() - p > 9) continue;
    files.emplace_back(std::stoll(n.substr(p)), e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir, "slices", "expected files whose names end in a slice number");
  if (std::int64_t(files.size()) != g.dims.z)
    throw InputError(dir, "--raw-dims", "expected " + std::to_string(g.dims.z) + " slice files (dims z), found " +
                                            std::to_string(files.size()));
  const FileType ft = geometryFileType(g);
  const VoxelType vt = volumeTypeFor(g);
  checkVolumeSize(g.dims, vt, opt.memoryCap, dir);
  const std::uint64_t sliceBytes = std::uint64_t(g.dims.x * g.dims.y) * fileTypeSize(ft);
  Volume v(g.dims, vt, geometryAffine(g), opt.memoryCap);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string f = files[k].second.string();
    std::error_code ec;
    const auto size = fs::file_size(files[k].second, ec);
    if (ec || size < g.headerBytes + sliceBytes)
      throw InputError(f, "dims x type", "expected " + std::to_string(g.headerBytes + sliceBytes) + " bytes per slice, got " +
                                             std::to_string(ec ? 0 : size));
    std::ifstream in(files[k].second, std::ios::binary);
    in.seekg(std::streamoff(g.headerBytes));
    readVoxels(in, g, v, k * std::size_t(g.dims.x * g.dims.y), std::size_t(g.dims.x * g.dims.y), f);
  }
  v.meta()["format"] = "raw-slices";
  v.meta()["stored_as"] = fileTypeName(ft);
  v.meta()["geometry_source"] = "command line";
  return v;
}

void writeRaw(const Volume& v, const fs::path& path) {
  fs::path sidecar = path;
  sidecar += ".json";
  writeAtomically(path, [&](const fs::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f.write(static_cast<const char*>(v.data()), std::streamsize(v.byteSize()));
    if (!f) throw Error(ErrorKind::Io, path.string() + ": write failed");
  });
  const std::string text = makeRawSidecar(v, path.filename().string());
  writeAtomically(sidecar, [&](const fs::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw Error(ErrorKind::Io, sidecar.string() + ": write failed");
  });
}

}  // namespace detail
}  // namespace ll::io
