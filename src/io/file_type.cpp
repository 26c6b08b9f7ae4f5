#include "io/file_type.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

#include "core/error.hpp"

namespace ll::io::detail {

namespace {

template <class F>
decltype(auto) dispatchFileType(FileType t, F&& f) {
  switch (t) {
    case FileType::UInt8: return f(std::uint8_t{});
    case FileType::Int8: return f(std::int8_t{});
    case FileType::Int16: return f(std::int16_t{});
    case FileType::UInt16: return f(std::uint16_t{});
    case FileType::Int32: return f(std::int32_t{});
    case FileType::UInt32: return f(std::uint32_t{});
    case FileType::Int64: return f(std::int64_t{});
    case FileType::UInt64: return f(std::uint64_t{});
    case FileType::Float32: return f(float{});
    case FileType::Float64: break;
  }
  return f(double{});
}

template <class T>
T loadValue(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

}  // namespace

std::size_t fileTypeSize(FileType t) {
  return dispatchFileType(t, [](auto tag) { return sizeof(tag); });
}

std::string fileTypeName(FileType t) {
  switch (t) {
    case FileType::UInt8: return "uint8";
    case FileType::Int8: return "int8";
    case FileType::Int16: return "int16";
    case FileType::UInt16: return "uint16";
    case FileType::Int32: return "int32";
    case FileType::UInt32: return "uint32";
    case FileType::Int64: return "int64";
    case FileType::UInt64: return "uint64";
    case FileType::Float32: return "float32";
    case FileType::Float64: return "float64";
  }
  return "unknown";
}

bool isNative(FileType t, VoxelType* out) {
  VoxelType v;
  switch (t) {
    case FileType::UInt8: v = VoxelType::UInt8; break;
    case FileType::Int16: v = VoxelType::Int16; break;
    case FileType::UInt16: v = VoxelType::UInt16; break;
    case FileType::Int32: v = VoxelType::Int32; break;
    case FileType::Float32: v = VoxelType::Float32; break;
    default: return false;
  }
  if (out) *out = v;
  return true;
}

VoxelType chooseVolumeType(FileType t, const void* data, std::size_t count) {
  VoxelType native;
  if (isNative(t, &native)) return native;
  if (t == FileType::Int8) return VoxelType::Int16;
  if (t == FileType::Float64) return VoxelType::Float32;
  // uint32 / int64 / uint64: int32 when every value fits (labels, counts), else float32.
  return dispatchFileType(t, [&](auto tag) {
    using T = decltype(tag);
    if constexpr (std::is_integral_v<T>) {
      const T* p = static_cast<const T*>(data);
      for (std::size_t i = 0; i < count; ++i) {
        if constexpr (std::is_signed_v<T>) {
          if (p[i] < T(std::numeric_limits<std::int32_t>::min())) return VoxelType::Float32;
        }
        if (p[i] > T(std::numeric_limits<std::int32_t>::max())) return VoxelType::Float32;
      }
      return VoxelType::Int32;
    } else {
      return VoxelType::Float32;
    }
  });
}

void convertBuffer(const void* src, FileType from, void* dst, VoxelType to, std::size_t count, bool swap) {
  const auto* s = static_cast<const unsigned char*>(src);
  VoxelType native;
  if (isNative(from, &native) && native == to) {
    std::memcpy(dst, src, count * voxelSize(to));
    if (swap) swapInPlace(dst, voxelSize(to), count);
    return;
  }
  dispatchFileType(from, [&](auto ftag) {
    using F = decltype(ftag);
    dispatchVoxelType(to, [&](auto ttag) {
      using T = decltype(ttag);
      T* d = static_cast<T*>(dst);
      for (std::size_t i = 0; i < count; ++i) d[i] = static_cast<T>(loadValue<F>(s + i * sizeof(F), swap));
    });
  });
}

void swapInPlace(void* data, std::size_t size, std::size_t count) {
  if (size <= 1) return;
  auto* p = static_cast<unsigned char*>(data);
  for (std::size_t i = 0; i < count; ++i) std::reverse(p + i * size, p + (i + 1) * size);
}

void bakeIntegerRescale(Volume& v) {
  const double slope = v.slope(), inter = v.intercept();
  if (v.type() == VoxelType::Float32 || v.empty()) return;
  if (slope != 1.0 || inter == 0.0 || inter != std::floor(inter) || std::fabs(inter) > 1e9) return;
  ValueRange r = v.storedRange();
  const double lo = r.min + inter, hi = r.max + inter;
  auto fits = [&](VoxelType t) {
    switch (t) {
      case VoxelType::UInt8: return lo >= 0 && hi <= 255;
      case VoxelType::Int16: return lo >= -32768 && hi <= 32767;
      case VoxelType::UInt16: return lo >= 0 && hi <= 65535;
      case VoxelType::Int32: return lo >= -2147483648.0 && hi <= 2147483647.0;
      case VoxelType::Float32: return true;
    }
    return false;
  };
  VoxelType target = v.type();
  if (!fits(target)) target = fits(VoxelType::Int16) ? VoxelType::Int16 : (fits(VoxelType::Int32) ? VoxelType::Int32 : VoxelType::Float32);
  if (target == VoxelType::Float32) return;  // keep the exact integers plus a rescale instead
  // In place when the target is as wide as the stored type (uint16 + intercept -> int16, the
  // common CT case): no second copy of a big volume. The two types are then the same or a
  // signed/unsigned pair, which may alias.
  const bool inPlace = voxelSize(target) == voxelSize(v.type());
  // In place, the new Volume borrows the old one's buffer and keeps the old one as its owner.
  std::shared_ptr<Volume> old;
  Volume out;
  if (inPlace) {
    old = std::make_shared<Volume>(std::move(v));
    out = Volume::borrow(old->dims(), target, old->worldFromVoxel(), old->data(), old);
  } else {
    out = Volume(v.dims(), target, v.worldFromVoxel(), std::numeric_limits<std::uint64_t>::max());
  }
  const Volume& src = inPlace ? *old : v;
  void* dst = out.data();
  const auto n = std::size_t(src.voxelCount());
  const auto iv = std::int64_t(inter);
  dispatchVoxelType(src.type(), [&](auto stag) {
    using S = decltype(stag);
    const S* s = static_cast<const S*>(src.data());
    dispatchVoxelType(target, [&](auto ttag) {
      using T = decltype(ttag);
      T* d = static_cast<T*>(dst);
      for (std::size_t i = 0; i < n; ++i) d[i] = static_cast<T>(std::int64_t(s[i]) + iv);
    });
  });
  out.meta() = src.meta();
  v = std::move(out);
  std::ostringstream os;
  os << "intercept " << iv << " added into " << voxelTypeName(target) << " voxels";
  v.meta()["rescale_baked"] = os.str();
  v.setRescale(1.0, 0.0);
}

void checkVolumeSize(Dims d, VoxelType type, std::uint64_t cap, const std::string& file) {
  std::ostringstream dims;
  dims << d.x << "x" << d.y << "x" << d.z;
  if (d.x <= 0 || d.y <= 0 || d.z <= 0) throw InputError(file, "dims", "expected positive dimensions, got " + dims.str());
  std::uint64_t n = std::uint64_t(d.x);
  for (std::uint64_t f : {std::uint64_t(d.y), std::uint64_t(d.z), std::uint64_t(voxelSize(type))}) {
    if (n > std::numeric_limits<std::uint64_t>::max() / f)
      throw InputError(file, "dims", "expected dims x type to fit in 64 bits, " + dims.str() + " overflows");
    n *= f;
  }
  if (n > cap)
    throw InputError(file, "dims", "expected at most the memory cap of " + std::to_string(cap) + " bytes, " + dims.str() +
                                       " " + std::string(voxelTypeName(type)) + " needs " + std::to_string(n));
  Volume::checkedByteSize(d, type, cap, file);
}

void checkFrame(std::int64_t frame, std::int64_t frames, const std::string& file) {
  if (frame >= 0 && frame < frames) return;
  std::ostringstream os;
  os << "expected a frame in 0.." << frames - 1 << " (the file holds " << frames << (frames == 1 ? " 3-D volume" : " 3-D volumes")
     << "), got " << frame;
  throw InputError(file, "--frame", os.str());
}

void checkSpacing(const Vec3& s, const std::string& file, const std::string& field) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(s[i]) || !(s[i] > 0)) {
      std::ostringstream os;
      os << "expected three finite spacings > 0 mm, got " << s.x << ", " << s.y << ", " << s.z;
      throw InputError(file, field, os.str());
    }
  }
}

void checkAffine(const Mat4& m, const std::string& file, const std::string& field) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m.m[r][c])) throw InputError(file, field, "expected finite affine entries, got NaN or infinity");
  const double det = m.m[0][0] * (m.m[1][1] * m.m[2][2] - m.m[1][2] * m.m[2][1]) -
                     m.m[0][1] * (m.m[1][0] * m.m[2][2] - m.m[1][2] * m.m[2][0]) +
                     m.m[0][2] * (m.m[1][0] * m.m[2][1] - m.m[1][1] * m.m[2][0]);
  if (!(std::fabs(det) > 1e-12)) throw InputError(file, field, "expected an invertible voxel-to-world matrix, got a singular one");
  checkSpacing({length(m.column(0)), length(m.column(1)), length(m.column(2))}, file, field);
}

}  // namespace ll::io::detail
