#pragma once
// Per-volume and per-pixel formulas that the CPU and the CUDA backends both need outside the
// march: the brick value ranges for empty-space skipping, the voxel gradients of the gradient
// grid, and the 8-bit rounding of the output. One copy, host-device, so the two backends cannot
// drift apart (their parity test depends on all three).
#include <cstdint>

#include "core/hd.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/skip_grid.hpp"

namespace ll::render {

// A colour channel in [0, 1] to 8 bits: round half up, clamped.
LL_HD_INLINE std::uint8_t unitToByte(float v) {
  v = v * 255.f + 0.5f;
  return std::uint8_t(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : v));
}

// The value range of brick (kx, ky, kz) of edge B over voxels [k*B - border, (k+1)*B + border]
// per axis, clamped to the grid (skip_grid.hpp says why the bricks' border of 1), as real
// values: min/max in T, then the rescale in double, rounded to float. With border 0 the range
// is exactly the voxels the cells of points in the brick interpolate from.
template <class T>
LL_HD inline BrickRange brickValueRange(const T* data, int nx, int ny, int nz, int B, int kx, int ky, int kz,
                                        double slope, double intercept, int border = 1) {
  const int x0 = kmaxi(kx * B - border, 0), x1 = kmini((kx + 1) * B + border, nx - 1);
  const int y0 = kmaxi(ky * B - border, 0), y1 = kmini((ky + 1) * B + border, ny - 1);
  const int z0 = kmaxi(kz * B - border, 0), z1 = kmini((kz + 1) * B + border, nz - 1);
  T mn = data[(std::int64_t(z0) * ny + y0) * std::int64_t(nx) + x0], mx = mn;
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      const T* row = data + (std::int64_t(z) * ny + y) * std::int64_t(nx);
      for (int x = x0; x <= x1; ++x) {
        const T v = row[x];
        mn = v < mn ? v : mn;
        mx = v > mx ? v : mx;
      }
    }
  double a = slope * double(mn) + intercept, b = slope * double(mx) + intercept;
  if (a > b) {
    const double t = a;
    a = b;
    b = t;
  }
  return BrickRange{float(a), float(b)};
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
