#pragma once
// Small copies of real scans for tests and fuzz seeds: every `stride`-th voxel along each axis
// (nearest, no filtering: the values and the voxel type stay those of the file), with the
// geometry scaled to match, so the copy covers the same head in world space.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "core/volume.hpp"

namespace ll::test {

inline Volume downsampleByStride(const Volume& in, std::int64_t stride) {
  const Dims d = in.dims();
  const std::int64_t s = std::max<std::int64_t>(1, stride);
  const Dims o{(d.x + s - 1) / s, (d.y + s - 1) / s, (d.z + s - 1) / s};
  Volume out(o, in.type(), in.worldFromVoxel() * Mat4::scale({double(s), double(s), double(s)}));
  out.setRescale(in.slope(), in.intercept());
  const std::size_t vs = voxelSize(in.type());
  const auto* src = static_cast<const unsigned char*>(in.data());
  auto* dst = static_cast<unsigned char*>(out.data());
  for (std::int64_t k = 0; k < o.z; ++k)
    for (std::int64_t j = 0; j < o.y; ++j)
      for (std::int64_t i = 0; i < o.x; ++i)
        std::memcpy(dst + std::size_t(out.index(i, j, k)) * vs, src + std::size_t(in.index(i * s, j * s, k * s)) * vs, vs);
  return out;
}

// The stride that brings the longest axis to at most maxAxis voxels.
inline std::int64_t strideForAxis(const Volume& in, std::int64_t maxAxis) {
  const Dims d = in.dims();
  return std::max<std::int64_t>(1, (std::max({d.x, d.y, d.z}) + maxAxis - 1) / maxAxis);
}

}  // namespace ll::test
