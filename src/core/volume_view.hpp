#pragma once
// Plain, non-owning views of voxel data for kernels (host-device safe).
#include <cstdint>

#include "core/hd.hpp"
#include "core/voxel_type.hpp"

namespace ll {

// Typed view: x fastest, then y, then z. Stored values; real = slope * stored + intercept.
template <class T>
struct VolumeViewT {
  const T* data = nullptr;
  int nx = 0, ny = 0, nz = 0;
  float slope = 1.f, intercept = 0.f;
  LL_HD std::int64_t index(int i, int j, int k) const {
    return (std::int64_t(k) * ny + j) * std::int64_t(nx) + i;
  }
  LL_HD T at(int i, int j, int k) const { return data[index(i, j, k)]; }
};

// Type-erased view; kernels dispatch on `type` once, outside the inner loop.
struct VolumeView {
  const void* data = nullptr;
  VoxelType type = VoxelType::UInt8;
  int nx = 0, ny = 0, nz = 0;
  float slope = 1.f, intercept = 0.f;
  template <class T>
  LL_HD VolumeViewT<T> as() const {
    return VolumeViewT<T>{static_cast<const T*>(data), nx, ny, nz, slope, intercept};
  }
};

}  // namespace ll
