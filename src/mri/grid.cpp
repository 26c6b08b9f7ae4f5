#include "mri/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ll::mri {

float sampleMm(const FloatGrid& g, Vec3 p) {
  double fx = std::clamp(p.x / g.spacing.x, 0.0, double(g.dims.x - 1));
  double fy = std::clamp(p.y / g.spacing.y, 0.0, double(g.dims.y - 1));
  double fz = std::clamp(p.z / g.spacing.z, 0.0, double(g.dims.z - 1));
  auto i0 = std::min<std::int64_t>(std::int64_t(fx), g.dims.x - 2 < 0 ? 0 : g.dims.x - 2);
  auto j0 = std::min<std::int64_t>(std::int64_t(fy), g.dims.y - 2 < 0 ? 0 : g.dims.y - 2);
  auto k0 = std::min<std::int64_t>(std::int64_t(fz), g.dims.z - 2 < 0 ? 0 : g.dims.z - 2);
  double tx = fx - double(i0), ty = fy - double(j0), tz = fz - double(k0);
  std::int64_t sx = g.dims.x > 1 ? 1 : 0, sy = g.dims.y > 1 ? g.dims.x : 0, sz = g.dims.z > 1 ? g.dims.x * g.dims.y : 0;
  const float* b = g.v.data() + g.index(i0, j0, k0);
  double c00 = b[0] * (1 - tx) + b[sx] * tx;
  double c10 = b[sy] * (1 - tx) + b[sy + sx] * tx;
  double c01 = b[sz] * (1 - tx) + b[sz + sx] * tx;
  double c11 = b[sz + sy] * (1 - tx) + b[sz + sy + sx] * tx;
  double c0 = c00 * (1 - ty) + c10 * ty, c1 = c01 * (1 - ty) + c11 * ty;
  return float(c0 * (1 - tz) + c1 * tz);
}

FloatGrid toFloatGrid(const Volume& vol) {
  FloatGrid g(vol.dims(), vol.spacing());
  const double s = vol.slope(), o = vol.intercept();
  dispatchVoxelType(vol.type(), [&](auto tag) {
    using T = decltype(tag);
    const T* p = vol.dataAs<T>();
    for (std::int64_t n = 0; n < g.size(); ++n) g[n] = float(s * double(p[n]) + o);
  });
  return g;
}

template <class T>
Volume toVolume(const Grid<T>& g, const Volume& like, VoxelType type) {
  Volume out(g.dims, type, like.worldFromVoxel(), std::numeric_limits<std::uint64_t>::max());
  dispatchVoxelType(type, [&](auto tag) {
    using U = decltype(tag);
    U* p = out.dataAs<U>();
    for (std::int64_t n = 0; n < g.size(); ++n) {
      double x = double(g[n]);
      if constexpr (std::is_integral_v<U>) {
        x = std::isfinite(x) ? std::round(x) : 0.0;
        x = std::clamp(x, double(std::numeric_limits<U>::lowest()), double(std::numeric_limits<U>::max()));
      }
      p[n] = U(x);
    }
  });
  return out;
}

MaskGrid maskAbove(const Volume& vol, double threshold) {
  const FloatGrid g = toFloatGrid(vol);
  MaskGrid m = MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = g[n] > threshold ? 1 : 0;
  return m;
}

MaskGrid labelMapOf(const Volume& vol) {
  const FloatGrid g = toFloatGrid(vol);
  MaskGrid m = MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = std::uint8_t(std::lround(std::clamp(g[n], 0.f, 255.f)));
  return m;
}

MaskGrid labelsOnGrid(const Volume& labels, const Volume& like, std::uint8_t maxLabel) {
  MaskGrid g(like.dims(), like.spacing(), 0);
  const Mat4 labelFromLike = labels.voxelFromWorld() * like.worldFromVoxel();
  const Dims d = like.dims(), ld = labels.dims();
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i) {
        const Vec3 p = labelFromLike.transformPoint(Vec3{double(i), double(j), double(k)});
        const long a = std::lround(p.x), b = std::lround(p.y), c = std::lround(p.z);
        if (a < 0 || b < 0 || c < 0 || a >= ld.x || b >= ld.y || c >= ld.z) continue;
        const double l = labels.valueAt(a, b, c);
        g(i, j, k) = std::uint8_t(l >= 1 && l <= double(maxLabel) ? l : 0);
      }
  return g;
}

template Volume toVolume(const Grid<float>&, const Volume&, VoxelType);
template Volume toVolume(const Grid<std::uint8_t>&, const Volume&, VoxelType);
template Volume toVolume(const Grid<std::uint16_t>&, const Volume&, VoxelType);

}  // namespace ll::mri
