#include "io/nifti_header.hpp"

#include <nifti2_io.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace ll::io::detail {

namespace fs = std::filesystem;

namespace {

struct GzCloser {
  void operator()(gzFile f) const { if (f) gzclose(f); }
};
using GzPtr = std::unique_ptr<gzFile_s, GzCloser>;

template <class T>
T rd(const unsigned char* b, std::size_t off, bool swap) {
  unsigned char t[sizeof(T)];
  std::memcpy(t, b + off, sizeof(T));
  if (swap) std::reverse(t, t + sizeof(T));
  T v;
  std::memcpy(&v, t, sizeof(T));
  return v;
}

bool datatypeToFileType(int dt, FileType& out) {
  switch (dt) {
    case 2: out = FileType::UInt8; return true;
    case 4: out = FileType::Int16; return true;
    case 8: out = FileType::Int32; return true;
    case 16: out = FileType::Float32; return true;
    case 64: out = FileType::Float64; return true;
    case 256: out = FileType::Int8; return true;
    case 512: out = FileType::UInt16; return true;
    case 768: out = FileType::UInt32; return true;
    case 1024: out = FileType::Int64; return true;
    case 1280: out = FileType::UInt64; return true;
    default: return false;
  }
}

// The standard's types a Volume cannot hold, named for the error message.
const char* unsupportedDatatype(int dt) {
  switch (dt) {
    case 1: return "binary (1 bit)";
    case 32: return "complex64";
    case 128: return "RGB24";
    case 1536: return "float128";
    case 1792: return "complex128";
    case 2048: return "complex256";
    case 2304: return "RGBA32";
    default: return nullptr;
  }
}

int fileTypeToDatatype(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8: return 2;
    case VoxelType::Int16: return 4;
    case VoxelType::UInt16: return 512;
    case VoxelType::Int32: return 8;
    case VoxelType::Float32: return 16;
  }
  return 0;
}

std::string str(const unsigned char* b, std::size_t n) {
  std::string s(reinterpret_cast<const char*>(b), n);
  s.resize(std::strlen(s.c_str()));
  return s;
}

// Byte offsets of the fields NIfTI-1 and NIfTI-2 share (same order, other widths). quatern_b..d,
// qoffset_x..z and srow_x/y/z follow each other, so one offset places all three.
struct FieldOffsets {
  std::size_t dim, datatype, pixdim, sclSlope, descrip, qformCode, quatern;
};

// Reads the shared fields; Dim, Real and Code are the version's widths of dim[], of the float
// fields and of the xform codes.
template <class Dim, class Real, class Code>
void readFields(const unsigned char* b, bool s, const FieldOffsets& o, NiftiHeader& h) {
  h.datatype = rd<std::int16_t>(b, o.datatype, s);
  for (int i = 0; i < 8; ++i) h.dim[i] = rd<Dim>(b, o.dim + sizeof(Dim) * i, s);
  for (int i = 0; i < 8; ++i) h.pixdim[i] = rd<Real>(b, o.pixdim + sizeof(Real) * i, s);
  h.sclSlope = rd<Real>(b, o.sclSlope, s);
  h.sclInter = rd<Real>(b, o.sclSlope + sizeof(Real), s);
  h.descrip = str(b + o.descrip, 80);
  h.qformCode = rd<Code>(b, o.qformCode, s);
  h.sformCode = rd<Code>(b, o.qformCode + sizeof(Code), s);
  const std::size_t q = o.quatern, r = sizeof(Real);
  for (int i = 0; i < 3; ++i) h.quatern[i] = rd<Real>(b, q + r * i, s);
  for (int i = 0; i < 3; ++i) h.qoffset[i] = rd<Real>(b, q + r * (3 + i), s);
  for (int row = 0; row < 3; ++row)
    for (int c = 0; c < 4; ++c) h.srow[row][c] = rd<Real>(b, q + r * (6 + 4 * row + c), s);
}

}  // namespace

NiftiHeader parseNiftiHeader(const unsigned char* b, std::size_t size, const std::string& file) {
  if (size < 348)
    throw InputError(file, "header", "expected at least 348 bytes of NIfTI header, got " + std::to_string(size));
  NiftiHeader h;
  const std::int32_t szLE = rd<std::int32_t>(b, 0, false);
  const std::int32_t szBE = rd<std::int32_t>(b, 0, true);
  if (szLE == 348 || szBE == 348) {
    h.version = 1;
    h.swapped = szLE != 348;
  } else if (szLE == 540 || szBE == 540) {
    h.version = 2;
    h.swapped = szLE != 540;
    if (size < 540)
      throw InputError(file, "header", "expected 540 bytes of NIfTI-2 header, got " + std::to_string(size));
  } else {
    throw InputError(file, "sizeof_hdr", "expected 348 (NIfTI-1) or 540 (NIfTI-2), got " + std::to_string(szLE));
  }
  const bool s = h.swapped;
  if (h.version == 1) {
    const std::string magic = str(b + 344, 4);
    if (magic != "n+1" && magic != "ni1")
      throw InputError(file, "magic", "expected \"n+1\" or \"ni1\", got \"" + magic + "\"");
    h.pair = magic == "ni1";
    readFields<std::int16_t, float, std::int16_t>(b, s, {40, 70, 76, 112, 148, 252, 256}, h);
    const float vo = rd<float>(b, 108, s);
    if (!std::isfinite(vo) || vo < 0 || vo > 1e9)
      throw InputError(file, "vox_offset", "expected a finite offset >= 0, got " + std::to_string(vo));
    h.voxOffset = std::int64_t(vo);
    if (magic == "n+1" && h.voxOffset < 348)
      throw InputError(file, "vox_offset", "expected >= 348 for a single-file NIfTI-1, got " + std::to_string(h.voxOffset));
  } else {
    const std::string magic = str(b + 4, 3);
    if (magic != "n+2" && magic != "ni2")
      throw InputError(file, "magic", "expected \"n+2\" or \"ni2\", got \"" + magic + "\"");
    h.pair = magic == "ni2";
    readFields<std::int64_t, double, std::int32_t>(b, s, {16, 12, 104, 176, 240, 344, 352}, h);
    h.voxOffset = rd<std::int64_t>(b, 168, s);
    if (h.voxOffset < 0 || (magic == "n+2" && h.voxOffset < 540))
      throw InputError(file, "vox_offset", "expected >= 540 for a single-file NIfTI-2, got " + std::to_string(h.voxOffset));
  }
  if (h.dim[0] < 1 || h.dim[0] > 7)
    throw InputError(file, "dim[0]", "expected a rank of 1..7, got " + std::to_string(h.dim[0]));
  for (int i = h.dim[0] + 1; i < 8; ++i) h.dim[i] = 1;  // unused dims are 1 by the standard
  for (int i = 1; i <= h.dim[0]; ++i)
    if (h.dim[i] < 1)
      throw InputError(file, "dim[" + std::to_string(i) + "]", "expected >= 1, got " + std::to_string(h.dim[i]));
  // dim[4] is the frame axis (time, echo, diffusion direction): one 3-D volume is read from it.
  // dim[5..7] (vector/tensor components, further axes) are refused.
  std::int64_t extra = 1;
  for (int i = 5; i <= 7; ++i) {
    if (h.dim[i] > 1 && extra > (std::int64_t(1) << 40) / h.dim[i]) extra = std::int64_t(1) << 40;
    else extra *= h.dim[i];
  }
  if (extra != 1) {
    std::ostringstream os;
    os << "expected a 3-D volume or a 4-D series of them (dim[5..7] = 1), got dim = [";
    for (int i = 0; i < 8; ++i) os << (i ? ", " : "") << h.dim[i];
    os << "]";
    throw InputError(file, "dim[5..7]", os.str());
  }
  if (!datatypeToFileType(h.datatype, h.fileType)) {
    const char* known = unsupportedDatatype(h.datatype);
    throw InputError(file, "datatype",
                     "expected a scalar type (uint8, int8, int16, uint16, int32, uint32, int64, uint64, float32, "
                     "float64), got code " + std::to_string(h.datatype) +
                         (known ? std::string(" (") + known + ", which a Volume cannot hold)" : std::string()));
  }
  return h;
}

void quietNiftiLib() {
  static std::once_flag once;
  std::call_once(once, [] { nifti_set_debug_level(0); });
}

fs::path niftiHeaderPath(const fs::path& path) {
  quietNiftiLib();
  char* name = nifti_findhdrname(path.string().c_str());
  if (!name) return {};
  fs::path p(name);
  std::free(name);
  return p;
}

NiftiHeader readNiftiHeader(const fs::path& given) {
  std::error_code ec;
  if (!fs::is_regular_file(given, ec))
    throw InputError(given.string(), "path", "expected a readable file, it does not exist or is not a file");
  const fs::path path = niftiHeaderPath(given);
  if (path.empty())
    throw InputError(given.string(), "header",
                     "expected a NIfTI name ending in .nii, .nii.gz, .hdr, .hdr.gz, or a .img / .img.gz with its .hdr / "
                     ".hdr.gz beside it (nifti_clib finds the files by name)");
  const std::string file = path.string();
  GzPtr gz(gzopen(file.c_str(), "rb"));
  if (!gz) throw InputError(file, "path", "expected a readable file, cannot open it");
  unsigned char buf[540] = {};
  const int got = gzread(gz.get(), buf, sizeof(buf));
  if (got < 0) throw InputError(file, "gzip", "expected a valid gzip stream, got a read error");
  return parseNiftiHeader(buf, std::size_t(got), file);
}

namespace {

Mat4 fromDmat(const nifti_dmat44& d) {
  Mat4 m = Mat4::identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = d.m[r][c];
  return m;
}

}  // namespace

Mat4 niftiQform(const NiftiHeader& h) {
  // nifti_clib's quaternion -> matrix (double precision); a non-positive pixdim counts as 1, as there.
  return fromDmat(nifti_quatern_to_dmat44(h.quatern[0], h.quatern[1], h.quatern[2], h.qoffset[0], h.qoffset[1],
                                          h.qoffset[2], h.pixdim[1], h.pixdim[2], h.pixdim[3],
                                          h.pixdim[0] < 0 ? -1.0 : 1.0));
}

Mat4 niftiSform(const NiftiHeader& h) {
  Mat4 m = Mat4::identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = h.srow[r][c];
  return m;
}

bool isSheared(const Mat4& m) {
  double maxCos = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      const double la = length(m.column(a)), lb = length(m.column(b));
      if (la > 0 && lb > 0) maxCos = std::max(maxCos, std::fabs(dot(m.column(a), m.column(b))) / (la * lb));
    }
  return maxCos > 1e-3;
}

Mat4 niftiBaseAffine(const NiftiHeader& h) {
  // nibabel's shape_zoom_affine(shape, zooms, x_flip=True): diag(-dx, dy, dz), centre at 0.
  Mat4 m = Mat4::identity();
  for (int i = 0; i < 3; ++i) {
    const double zoom = h.pixdim[i + 1] * (i == 0 ? -1.0 : 1.0);
    m.m[i][i] = zoom;
    m.m[i][3] = -0.5 * double(h.dim[i + 1] - 1) * zoom;
  }
  return m;
}

Mat4 niftiWorldFromVoxel(const NiftiHeader& h, const std::string& file, std::string* source) {
  auto checkPixdim = [&](const char* why) {
    for (int i = 1; i <= 3; ++i)
      if (!std::isfinite(h.pixdim[i]) || !(h.pixdim[i] > 0))
        throw InputError(file, "pixdim[" + std::to_string(i) + "]",
                         std::string("expected a finite spacing > 0 mm (") + why + "), got " + std::to_string(h.pixdim[i]));
  };
  if (h.sformCode > 0) {
    const Mat4 s = niftiSform(h);
    // Deliberate exception to "sform first": a sheared sform next to a valid qform. dcm2niix's
    // gantry-tilt-corrected output (ct/ge_hispeed_head_ct_tiltcorrected_hu.nii.gz) keeps the
    // acquisition's shear in the sform although the voxels were de-sheared; its qform matches our
    // own reconstruction from the DICOM slices to 0.2 mm, the sform misses by 19 mm. A qform can
    // not shear, so when the sform does and qform_code > 0 the qform is used (source says so).
    bool qOk = h.qformCode > 0;
    for (int i = 1; i <= 3; ++i) qOk = qOk && std::isfinite(h.pixdim[i]) && h.pixdim[i] > 0;
    if (isSheared(s) && qOk) {
      if (source) *source = "qform (sform is sheared)";
      return niftiQform(h);
    }
    if (source) *source = "sform";
    return s;
  }
  if (h.qformCode > 0) {
    checkPixdim("used by the qform");
    if (source) *source = "qform";
    return niftiQform(h);
  }
  checkPixdim("no qform or sform, so the grid is pixdim-scaled");
  if (source) *source = "pixdim";
  return niftiBaseAffine(h);
}

std::uint64_t niftiFrameBytes(const NiftiHeader& h) {
  std::uint64_t n = fileTypeSize(h.fileType);
  for (int i = 1; i <= 3; ++i) {
    const auto d = std::uint64_t(h.dim[i]);
    if (d != 0 && n > std::uint64_t(-1) / d) return std::uint64_t(-1);
    n *= d;
  }
  return n;
}

std::uint64_t niftiDataBytes(const NiftiHeader& h) {
  const std::uint64_t frame = niftiFrameBytes(h), frames = std::uint64_t(h.frames());
  if (frame == std::uint64_t(-1) || (frame != 0 && frames > std::uint64_t(-1) / frame)) return std::uint64_t(-1);
  return frame * frames;
}

void checkNiftiDataSize(const NiftiHeader& h, const fs::path& dataPath, std::uint64_t offset) {
  const std::string file = dataPath.string();
  const std::uint64_t need = niftiDataBytes(h);
  if (need == std::uint64_t(-1) || offset > std::uint64_t(-1) - need)
    throw InputError(file, "dim", "expected dims x type to fit in 64 bits");
  const std::uint64_t total = offset + need;
  auto fail = [&](std::uint64_t have) {
    std::ostringstream os;
    os << "expected " << total << " bytes (vox_offset " << offset << " + " << h.dim[1] << "x" << h.dim[2] << "x"
       << h.dim[3];
    if (h.frames() > 1) os << "x" << h.frames();
    os << " " << fileTypeName(h.fileType) << "), the file holds " << have << " (truncated?)";
    throw InputError(dataPath.string(), "data size", os.str());
  };
  std::error_code ec;
  const auto onDisk = fs::file_size(dataPath, ec);
  if (ec) throw InputError(dataPath.string(), "path", "expected a readable file: " + ec.message());
  // Uncompressed: the size on disk tells. gzip: the trailer's ISIZE (length mod 2^32) tells in one
  // seek when it matches; otherwise (truncated, multi-member or > 4 GiB) we count by inflating.
  unsigned char magic[2] = {0, 0};
  {
    std::ifstream f(dataPath, std::ios::binary);
    f.read(reinterpret_cast<char*>(magic), 2);
  }
  const bool gz = magic[0] == 0x1f && magic[1] == 0x8b;
  if (!gz) {
    if (onDisk < total) fail(onDisk);
    return;
  }
  if (onDisk >= 18) {
    std::ifstream f(dataPath, std::ios::binary);
    f.seekg(std::streamoff(onDisk - 4));
    unsigned char t[4];
    if (f.read(reinterpret_cast<char*>(t), 4)) {
      const std::uint32_t isize = std::uint32_t(t[0]) | std::uint32_t(t[1]) << 8 | std::uint32_t(t[2]) << 16 |
                                  std::uint32_t(t[3]) << 24;
      if (isize == std::uint32_t(total & 0xffffffffu)) return;
    }
  }
  GzPtr g(gzopen(dataPath.string().c_str(), "rb"));
  if (!g) throw InputError(dataPath.string(), "path", "expected a readable file, cannot open it");
  std::vector<unsigned char> buf(1 << 20);
  std::uint64_t have = 0;
  for (;;) {
    const int n = gzread(g.get(), buf.data(), unsigned(buf.size()));
    if (n < 0) {
      int err = 0;
      const char* msg = gzerror(g.get(), &err);
      throw InputError(dataPath.string(), "gzip", std::string("expected a valid gzip stream, got: ") + (msg ? msg : "error"));
    }
    if (n == 0) break;
    have += std::uint64_t(n);
    if (have >= total) return;
  }
  fail(have);
}

// ---- writer ----

namespace {

void put16(unsigned char* b, std::size_t off, std::int16_t v) { std::memcpy(b + off, &v, 2); }
void put32(unsigned char* b, std::size_t off, std::int32_t v) { std::memcpy(b + off, &v, 4); }
void putf(unsigned char* b, std::size_t off, float v) { std::memcpy(b + off, &v, 4); }

}  // namespace

void writeNifti1(const Volume& v, const fs::path& path, bool gzip, int xformCode) {
  LL_CHECK(!v.empty());
  const Dims& d = v.dims();
  if (d.x > 32767 || d.y > 32767 || d.z > 32767)
    throw InputError(path.string(), "dims", "expected each dimension <= 32767 for NIfTI-1");
  unsigned char h[352] = {};
  put32(h, 0, 348);
  h[39] = 0;  // dim_info
  put16(h, 40, 3);
  put16(h, 42, std::int16_t(d.x));
  put16(h, 44, std::int16_t(d.y));
  put16(h, 46, std::int16_t(d.z));
  for (int i = 4; i < 8; ++i) put16(h, 40 + 2 * i, 1);
  put16(h, 70, std::int16_t(fileTypeToDatatype(v.type())));
  put16(h, 72, std::int16_t(voxelSize(v.type()) * 8));
  const Mat4& m = v.worldFromVoxel();
  // The qform is the affine's closest rotation + scale (nifti_clib: column norms, polar
  // decomposition, qfac from the determinant).
  nifti_dmat44 dm{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) dm.m[r][c] = m.m[r][c];
  double q[3], qoff[3], pix[4];
  nifti_dmat44_to_quatern(dm, &q[0], &q[1], &q[2], &qoff[0], &qoff[1], &qoff[2], &pix[1], &pix[2], &pix[3], &pix[0]);
  putf(h, 76, float(pix[0]));
  for (int i = 1; i <= 3; ++i) putf(h, 76 + 4 * i, float(pix[i]));
  putf(h, 108, 352.0f);
  putf(h, 112, float(v.slope()));
  putf(h, 116, float(v.intercept()));
  h[123] = 2;  // xyzt_units: NIFTI_UNITS_MM
  const ValueRange r = v.valueRange();
  putf(h, 124, float(r.max));
  putf(h, 128, float(r.min));
  std::string desc = "layerlens";
  if (auto it = v.meta().find("description"); it != v.meta().end() && !it->second.empty()) desc = it->second;
  std::memcpy(h + 148, desc.data(), std::min<std::size_t>(desc.size(), 79));
  // A sheared affine has no qform (a rotation + scales): its qform_code is 0, so every reader,
  // ours included (niftiWorldFromVoxel prefers a valid qform over a sheared sform), takes the sform.
  put16(h, 252, std::int16_t(isSheared(m) ? 0 : xformCode));
  put16(h, 254, std::int16_t(xformCode));
  for (int i = 0; i < 3; ++i) putf(h, 256 + 4 * i, float(q[i]));
  for (int i = 0; i < 3; ++i) putf(h, 268 + 4 * i, float(m.m[i][3]));
  for (int rr = 0; rr < 3; ++rr)
    for (int c = 0; c < 4; ++c) putf(h, 280 + 16 * rr + 4 * c, float(m.m[rr][c]));
  std::memcpy(h + 344, "n+1\0", 4);
  const std::string file = path.string();
  if (gzip) {
    GzPtr g(gzopen(file.c_str(), "wb6"));
    if (!g) throw Error(ErrorKind::Io, file + ": cannot open for writing");
    bool ok = gzwrite(g.get(), h, sizeof(h)) == int(sizeof(h));
    const auto* p = static_cast<const unsigned char*>(v.data());
    std::size_t left = v.byteSize();
    while (ok && left > 0) {
      const unsigned n = unsigned(std::min<std::size_t>(left, std::size_t(1) << 30));
      ok = gzwrite(g.get(), p, n) == int(n);
      p += n;
      left -= n;
    }
    if (gzclose(g.release()) != Z_OK) ok = false;
    if (!ok) throw Error(ErrorKind::Io, file + ": write failed");
  } else {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(h), sizeof(h));
    f.write(static_cast<const char*>(v.data()), std::streamsize(v.byteSize()));
    if (!f) throw Error(ErrorKind::Io, file + ": write failed");
  }
}

}  // namespace ll::io::detail
