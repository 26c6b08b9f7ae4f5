#include "io/inv3.hpp"

#include <archive.h>
#include <archive_entry.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "io/file_type.hpp"
#include "io/formats.hpp"
#include "io/plist.hpp"

namespace ll::io {

namespace fs = std::filesystem;
using detail::FileType;

namespace {

struct ArchiveFree {
  void operator()(archive* a) const { archive_read_free(a); }
};

struct MatrixInfo {
  Dims dims;
  FileType type = FileType::Int16;
  Vec3 spacing;
  std::string filename;
  std::string modality, name;
  int orientation = 0;
};

std::string baseName(const std::string& p) {
  auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

MatrixInfo parseMain(const std::string& xml, const std::string& file) {
  const PlistValue root = parsePlist(xml, file + ":main.plist");
  if (root.kind != PlistValue::Kind::Dict) throw InputError(file, "main.plist", "expected a <dict> at the root");
  const PlistValue* m = root.find("matrix");
  if (!m || m->kind != PlistValue::Kind::Dict) throw InputError(file, "main.plist matrix", "expected a dict with shape, dtype, filename");
  MatrixInfo info;
  const PlistValue* shape = m->find("shape");
  if (!shape || shape->kind != PlistValue::Kind::Array || shape->array.size() != 3)
    throw InputError(file, "matrix.shape", "expected an array of three integers (z, y, x)");
  std::int64_t s[3];
  for (int i = 0; i < 3; ++i) {
    const PlistValue& e = shape->array[std::size_t(i)];
    if (e.kind != PlistValue::Kind::Integer || !(e.number >= 1) || e.number > 2147483647.0)
      throw InputError(file, "matrix.shape", "expected three integers in 1..2^31-1");
    s[i] = std::int64_t(e.number);
  }
  info.dims = {s[2], s[1], s[0]};  // numpy shape (z, y, x), x fastest
  const PlistValue* dt = m->find("dtype");
  if (!dt || dt->kind != PlistValue::Kind::String) throw InputError(file, "matrix.dtype", "expected a string such as int16");
  const std::string& t = dt->text;
  if (t == "int16") info.type = FileType::Int16;
  else if (t == "uint16") info.type = FileType::UInt16;
  else if (t == "uint8") info.type = FileType::UInt8;
  else if (t == "int8") info.type = FileType::Int8;
  else if (t == "int32") info.type = FileType::Int32;
  else if (t == "float32") info.type = FileType::Float32;
  else if (t == "float64") info.type = FileType::Float64;
  else throw InputError(file, "matrix.dtype", "expected int16, uint16, uint8, int8, int32, float32 or float64, got \"" + t + "\"");
  const PlistValue* fn = m->find("filename");
  info.filename = fn && fn->kind == PlistValue::Kind::String && !fn->text.empty() ? fn->text : "matrix.dat";
  const PlistValue* sp = root.find("spacing");
  if (!sp || sp->kind != PlistValue::Kind::Array || sp->array.size() != 3)
    throw InputError(file, "spacing", "expected an array of three numbers > 0 (x, y, z mm)");
  for (int i = 0; i < 3; ++i) {
    const PlistValue& e = sp->array[std::size_t(i)];
    if (!e.isNumber()) throw InputError(file, "spacing", "expected three numbers > 0");
    info.spacing[i] = e.number;
  }
  detail::checkSpacing(info.spacing, file, "spacing");
  if (const PlistValue* mo = root.find("modality"); mo && mo->kind == PlistValue::Kind::String) info.modality = mo->text;
  if (const PlistValue* nm = root.find("name"); nm && nm->kind == PlistValue::Kind::String) info.name = nm->text;
  if (const PlistValue* o = root.find("orientation"); o && o->isNumber()) info.orientation = int(o->number);
  return info;
}

// Reads up to `size` bytes of the current entry into dst; returns bytes read; throws on errors.
std::size_t readEntry(archive* a, void* dst, std::size_t size, const std::string& file, const std::string& entry) {
  std::size_t got = 0;
  auto* p = static_cast<char*>(dst);
  while (got < size) {
    const la_ssize_t n = archive_read_data(a, p + got, size - got);
    if (n < 0) {
      const char* e = archive_error_string(a);
      throw InputError(file, entry, std::string("expected a readable tar entry: ") + (e ? e : "read error"));
    }
    if (n == 0) break;
    got += std::size_t(n);
  }
  return got;
}

Volume readArchive(archive* a, const std::string& file, const ReadOptions& opt) {
  std::optional<MatrixInfo> info;
  std::vector<char> pendingMatrix;  // matrix.dat met before main.plist (not InVesalius' order)
  std::string pendingName;
  std::optional<Volume> vol;
  auto fill = [&](const MatrixInfo& mi, const std::function<std::size_t(void*, std::size_t)>& read,
                  std::int64_t entrySize) {
    VoxelType native;
    const bool nat = detail::isNative(mi.type, &native);
    const VoxelType vt = nat ? native : (mi.type == FileType::Int8 ? VoxelType::Int16 : VoxelType::Float32);
    detail::checkVolumeSize(mi.dims, vt, opt.memoryCap, file);
    const std::uint64_t need = std::uint64_t(mi.dims.count()) * detail::fileTypeSize(mi.type);
    if (entrySize >= 0 && std::uint64_t(entrySize) < need)
      throw InputError(file, mi.filename, "expected " + std::to_string(need) + " bytes (shape x dtype), the entry holds " +
                                              std::to_string(entrySize));
    const Vec3 s = mi.spacing;
    Mat4 m = Mat4::identity();
    m.m[0][0] = -s.x;
    m.m[1][1] = s.y;
    m.m[2][2] = s.z;
    m.m[0][3] = s.x * double(mi.dims.x - 1) / 2;
    m.m[1][3] = -s.y * double(mi.dims.y - 1) / 2;
    m.m[2][3] = -s.z * double(mi.dims.z - 1) / 2;
    Volume v(mi.dims, vt, m, opt.memoryCap);
    std::size_t got;
    if (nat) {
      got = read(v.data(), std::size_t(need));
    } else {
      std::vector<char> buf(need);
      got = read(buf.data(), buf.size());
      detail::convertBuffer(buf.data(), mi.type, v.data(), vt, std::size_t(mi.dims.count()), false);
    }
    if (got < need)
      throw InputError(file, mi.filename, "expected " + std::to_string(need) + " bytes (shape x dtype), got " +
                                              std::to_string(got) + " (truncated?)");
    v.meta()["format"] = "inv3";
    v.meta()["stored_as"] = detail::fileTypeName(mi.type);
    v.meta()["geometry_source"] = "assumed LAS, centred at the origin (InVesalius stores no patient axes)";
    if (!mi.modality.empty()) v.meta()["modality"] = mi.modality;
    if (!mi.name.empty()) v.meta()["description"] = mi.name;
    vol = std::move(v);
  };
  archive_entry* e = nullptr;
  for (;;) {
    const int r = archive_read_next_header(a, &e);
    if (r == ARCHIVE_EOF) break;
    if (r != ARCHIVE_OK && r != ARCHIVE_WARN) {
      const char* es = archive_error_string(a);
      throw InputError(file, "archive", std::string("expected a gzip'd tar (InVesalius .inv3): ") + (es ? es : "bad archive"));
    }
    const char* pn = archive_entry_pathname(e);
    const std::string name = baseName(pn ? pn : "");
    const std::int64_t size = archive_entry_size_is_set(e) ? archive_entry_size(e) : -1;
    if (name == "main.plist" && !info) {
      if (size > (1 << 20)) throw InputError(file, "main.plist", "expected at most 1 MiB");
      std::string xml(std::size_t(size >= 0 ? size : (1 << 20)), '\0');
      xml.resize(readEntry(a, xml.data(), xml.size(), file, "main.plist"));
      info = parseMain(xml, file);
      if (!pendingMatrix.empty() && pendingName == info->filename) {
        std::size_t off = 0;
        fill(*info, [&](void* d, std::size_t n) {
          const std::size_t k = std::min(n, pendingMatrix.size() - off);
          std::memcpy(d, pendingMatrix.data() + off, k);
          off += k;
          return k;
        }, std::int64_t(pendingMatrix.size()));
        break;
      }
    } else if (info && name == info->filename) {
      fill(*info, [&](void* d, std::size_t n) { return readEntry(a, d, n, file, name); }, size);
      break;
    } else if (!info && name.size() > 4 && name.compare(name.size() - 4, 4, ".dat") == 0 && name.rfind("mask", 0) != 0) {
      if (size < 0 || std::uint64_t(size) > opt.memoryCap)
        throw InputError(file, name, "expected a matrix no larger than the memory cap");
      pendingMatrix.resize(std::size_t(size));
      pendingMatrix.resize(readEntry(a, pendingMatrix.data(), pendingMatrix.size(), file, name));
      pendingName = name;
    }
  }
  if (!info) throw InputError(file, "main.plist", "expected an InVesalius project holding main.plist, none found");
  if (!vol) throw InputError(file, info->filename, "expected the voxel matrix named in main.plist, not found in the archive");
  return std::move(*vol);
}

}  // namespace

Volume readInv3Memory(const void* data, std::size_t size, const std::string& name, const ReadOptions& opt) {
  std::unique_ptr<archive, ArchiveFree> a(archive_read_new());
  archive_read_support_filter_gzip(a.get());
  archive_read_support_filter_none(a.get());
  archive_read_support_format_tar(a.get());
  if (archive_read_open_memory(a.get(), data, size) != ARCHIVE_OK) {
    const char* es = archive_error_string(a.get());
    throw InputError(name, "archive", std::string("expected a gzip'd tar (InVesalius .inv3): ") + (es ? es : "cannot open"));
  }
  return readArchive(a.get(), name, opt);
}

namespace detail {

Volume readInv3(const fs::path& path, const ReadOptions& opt) {
  const std::string file = path.string();
  std::unique_ptr<archive, ArchiveFree> a(archive_read_new());
  archive_read_support_filter_gzip(a.get());
  archive_read_support_filter_none(a.get());
  archive_read_support_format_tar(a.get());
  if (archive_read_open_filename(a.get(), file.c_str(), 1 << 16) != ARCHIVE_OK) {
    const char* es = archive_error_string(a.get());
    throw InputError(file, "archive", std::string("expected a gzip'd tar (InVesalius .inv3): ") + (es ? es : "cannot open"));
  }
  return readArchive(a.get(), file, opt);
}

}  // namespace detail
}  // namespace ll::io
