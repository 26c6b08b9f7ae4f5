#include "core/volume.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "core/huge_pages.hpp"

namespace ll {

std::string_view voxelTypeName(VoxelType t) {
  switch (t) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Int32: return "int32";
    case VoxelType::Float32: return "float32";
  }
  return "unknown";
}

std::optional<VoxelType> parseVoxelType(std::string_view n) {
  std::string s(n);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (s == "uint8" || s == "u8" || s == "uchar" || s == "unsigned char" || s == "met_uchar") return VoxelType::UInt8;
  if (s == "int16" || s == "i16" || s == "short" || s == "met_short") return VoxelType::Int16;
  if (s == "uint16" || s == "u16" || s == "ushort" || s == "unsigned short" || s == "met_ushort") return VoxelType::UInt16;
  if (s == "int32" || s == "i32" || s == "int" || s == "met_int") return VoxelType::Int32;
  if (s == "float32" || s == "f32" || s == "float" || s == "met_float") return VoxelType::Float32;
  return std::nullopt;
}

void throwTypeMismatch(VoxelType want, VoxelType have) {
  throw Error(ErrorKind::Internal, "voxel type mismatch: asked for " + std::string(voxelTypeName(want)) +
                                       ", volume holds " + std::string(voxelTypeName(have)));
}

void Volume::FreeAligned::operator()(void* p) const noexcept { std::free(p); }

std::uint64_t Volume::checkedByteSize(Dims d, VoxelType type, std::uint64_t cap, const std::string& context) {
  auto bad = [&](const std::string& m) { throw InputError(context, "dims", m); };
  if (d.x <= 0 || d.y <= 0 || d.z <= 0)
    bad("expected positive dimensions, got " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
        std::to_string(d.z));
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t n = std::uint64_t(d.x);
  for (std::uint64_t f : {std::uint64_t(d.y), std::uint64_t(d.z), std::uint64_t(voxelSize(type))}) {
    if (n > kMax / f) bad("dimensions overflow 64 bits");
    n *= f;
  }
  if (n > cap)
    bad(std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) + " " +
        std::string(voxelTypeName(type)) + " needs " + std::to_string(n) + " bytes, over the memory cap of " +
        std::to_string(cap) + " bytes");
  if (d.x > std::numeric_limits<int>::max() || d.y > std::numeric_limits<int>::max() ||
      d.z > std::numeric_limits<int>::max())
    bad("a dimension exceeds 2^31-1");
  return n;
}

Volume::Volume(Dims dims, VoxelType type, const Mat4& wfv, std::uint64_t cap)
    : dims_(dims), type_(type), worldFromVoxel_(wfv) {
  std::uint64_t n = checkedByteSize(dims, type, cap);
  std::size_t alloc = (std::size_t(n) + 63) / 64 * 64;
  void* p = std::aligned_alloc(64, alloc);
  if (!p) throw Error(ErrorKind::Io, "out of memory allocating " + std::to_string(alloc) + " bytes");
  adviseHugePages(p, alloc);  // before the memset's first touch (huge_pages.hpp)
  std::memset(p, 0, alloc);
  data_ = std::shared_ptr<void>(p, FreeAligned{});
}

Volume Volume::borrow(Dims dims, VoxelType type, const Mat4& wfv, void* data, std::shared_ptr<void> owner) {
  checkedByteSize(dims, type, std::numeric_limits<std::uint64_t>::max());
  if (!data) throw Error(ErrorKind::Internal, "Volume::borrow: null data");
  Volume v;
  v.dims_ = dims;
  v.type_ = type;
  v.worldFromVoxel_ = wfv;
  v.data_ = std::shared_ptr<void>(std::move(owner), data);
  return v;
}

Volume Volume::clone() const {
  Volume v(dims_, type_, worldFromVoxel_, std::numeric_limits<std::uint64_t>::max());
  if (byteSize()) std::memcpy(v.data(), data(), byteSize());
  v.slope_ = slope_;
  v.intercept_ = intercept_;
  v.meta_ = meta_;
  return v;
}

Mat4 Volume::voxelFromWorld() const {
  Mat4 inv;
  if (!invert(worldFromVoxel_, inv)) throw Error(ErrorKind::Internal, "worldFromVoxel is singular");
  return inv;
}

Vec3 Volume::spacing() const {
  return {length(worldFromVoxel_.column(0)), length(worldFromVoxel_.column(1)), length(worldFromVoxel_.column(2))};
}

std::string orientationCode(const Mat4& m) {
  std::string code;
  const char pos[3] = {'R', 'A', 'S'}, neg[3] = {'L', 'P', 'I'};
  bool used[3] = {false, false, false};
  for (int c = 0; c < 3; ++c) {
    Vec3 col = m.column(c);
    int best = -1;
    double bv = -1;
    for (int r = 0; r < 3; ++r)
      if (!used[r] && std::fabs(col[r]) > bv) { bv = std::fabs(col[r]); best = r; }
    if (best < 0) return "???";
    used[best] = true;
    code += col[best] >= 0 ? pos[best] : neg[best];
  }
  return code;
}

std::string Volume::orientationCode() const { return ll::orientationCode(worldFromVoxel_); }

Box Volume::worldBounds() const {
  Box b{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (int c = 0; c < 8; ++c) {
    Vec3 v{(c & 1) ? double(dims_.x) - 0.5 : -0.5, (c & 2) ? double(dims_.y) - 0.5 : -0.5,
           (c & 4) ? double(dims_.z) - 0.5 : -0.5};
    Vec3 w = worldFromVoxel_.transformPoint(v);
    b.lo = vmin(b.lo, w);
    b.hi = vmax(b.hi, w);
  }
  return b;
}

double Volume::storedAt(std::int64_t idx) const {
  return dispatchVoxelType(type_, [&](auto tag) -> double {
    using T = decltype(tag);
    return double(static_cast<const T*>(data())[idx]);
  });
}

ValueRange Volume::storedRange() const {
  return dispatchVoxelType(type_, [&](auto tag) -> ValueRange {
    using T = decltype(tag);
    const T* p = static_cast<const T*>(data());
    const std::int64_t n = voxelCount();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    // Accumulators in T and selects the compiler vectorises (minps / pminsw): a 524 MB volume
    // is one memory-bound pass, where std::minmax_element (positions, scalar) took ~5x as long.
    if constexpr (std::is_floating_point_v<T>) {
      // A NaN compares false, so it is left out; an all-NaN volume keeps lo > hi.
      T mn = std::numeric_limits<T>::infinity(), mx = -mn;
      for (std::int64_t i = 0; i < n; ++i) {
        mn = p[i] < mn ? p[i] : mn;
        mx = p[i] > mx ? p[i] : mx;
      }
      lo = mn;
      hi = mx;
    } else if (n > 0) {
      T mn = p[0], mx = p[0];
      for (std::int64_t i = 0; i < n; ++i) {
        mn = p[i] < mn ? p[i] : mn;
        mx = p[i] > mx ? p[i] : mx;
      }
      lo = mn;
      hi = mx;
    }
    if (lo > hi) return {0, 0};
    return {lo, hi};
  });
}

ValueRange Volume::valueRange() const {
  ValueRange r = storedRange();
  double a = slope_ * r.min + intercept_, b = slope_ * r.max + intercept_;
  return {std::min(a, b), std::max(a, b)};
}

std::uint64_t Volume::nanCount() const {
  if (type_ != VoxelType::Float32) return 0;
  const float* p = static_cast<const float*>(data());
  std::uint64_t c = 0;
  for (std::int64_t i = 0; i < voxelCount(); ++i) c += std::isnan(p[i]) ? 1 : 0;
  return c;
}

Histogram Volume::histogram(std::size_t bins) const {
  ValueRange r = valueRange();
  double hi = r.max;
  // Integer data: make the top value fall inside the last bin.
  if (hi <= r.min) hi = r.min + 1;
  else hi = hi + (hi - r.min) * 1e-9 + 1e-12;
  return histogram(bins, r.min, hi);
}

Histogram Volume::histogram(std::size_t bins, double lo, double hi) const {
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.counts.assign(bins, 0);
  if (bins == 0 || !(hi > lo)) return h;
  const double scale = double(bins) / (hi - lo);
  dispatchVoxelType(type_, [&](auto tag) {
    using T = decltype(tag);
    const T* p = static_cast<const T*>(data());
    for (std::int64_t i = 0; i < voxelCount(); ++i) {
      double v = slope_ * double(p[i]) + intercept_;
      if (!(v >= lo && v < hi)) continue;
      std::size_t b = std::size_t((v - lo) * scale);
      if (b >= bins) b = bins - 1;
      ++h.counts[b];
    }
  });
  return h;
}

VolumeView Volume::view() const {
  return VolumeView{data(), type_, int(dims_.x), int(dims_.y), int(dims_.z), float(slope_), float(intercept_)};
}

}  // namespace ll
