#pragma once
// Per-volume and per-pixel formulas that the CPU and the CUDA backends both need outside the
// march: the voxel gradients of the gradient grid and the 8-bit rounding of the output. One copy,
// host-device, so the two backends cannot drift apart (their parity test depends on both; the
// brick ranges both skip by come from one host build, render/common/brick_grid.hpp).
#include <cstdint>

#include "core/hd.hpp"
#include "render/kernel/kmath.hpp"

namespace ll::render {

// A colour channel in [0, 1] to 8 bits: round half up, clamped.
LL_HD_INLINE std::uint8_t unitToByte(float v) {
  v = v * 255.f + 0.5f;
  return std::uint8_t(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : v));
}

// Model-frame gradient (value units per mm) at voxel (x, y, z): central differences, one-sided at
// the border. G is the inverse transpose of worldFromVoxel's linear part (row-major).
template <class T>
LL_HD inline void voxelGradient(const T* d, int nx, int ny, int nz, int x, int y, int z, const double (&G)[3][3],
                                double slope, double out[3]) {
  const int xa = kmaxi(x - 1, 0), xb = kmini(x + 1, nx - 1);
  const int ya = kmaxi(y - 1, 0), yb = kmini(y + 1, ny - 1);
  const int za = kmaxi(z - 1, 0), zb = kmini(z + 1, nz - 1);
  auto at = [&](int i, int j, int k) { return double(d[(std::int64_t(k) * ny + j) * std::int64_t(nx) + i]); };
  const double g[3] = {xb > xa ? (at(xb, y, z) - at(xa, y, z)) / double(xb - xa) : 0.0,
                       yb > ya ? (at(x, yb, z) - at(x, ya, z)) / double(yb - ya) : 0.0,
                       zb > za ? (at(x, y, zb) - at(x, y, za)) / double(zb - za) : 0.0};
  for (int i = 0; i < 3; ++i) out[i] = slope * (G[i][0] * g[0] + G[i][1] * g[1] + G[i][2] * g[2]);
}

}  // namespace ll::render
