#pragma once
// Trilinear sampling of a typed voxel grid and gradients by central differences.
//
// A Sampler is the policy the march loop reads values through:
//   using Value = ...;                   what the classifier receives (float: the real value)
//   Value sample(Vec3f pVoxel) const;    trilinear, rescaled (slope * stored + intercept)
//   Vec3f gradient(Vec3f pVoxel) const;  value units per mm in the MODEL frame
// (A label-aware sampler for layered MRI returns a struct with the value and the label.)
#include <cstdint>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "core/volume_view.hpp"
#include "render/kernel/kmath.hpp"

namespace ll::render {

// Cell lookup shared by every trilinear fetch: base index and fractions, clamped to the grid.
struct Cell {
  std::int64_t base;
  int dx, dy, dz;  // offsets to the +1 neighbour per axis (0 on a one-voxel axis)
  float fx, fy, fz;
};

struct GridShape {
  int nx = 1, ny = 1, nz = 1;
  LL_HD_INLINE Cell cell(Vec3f p) const {
    // Clamp first: a ray clipped to the box may stray by a rounding error, and NaNs must not
    // turn into indices.
    float x = kclamp(p.x, 0.f, float(nx - 1)), y = kclamp(p.y, 0.f, float(ny - 1)),
          z = kclamp(p.z, 0.f, float(nz - 1));
    int i = kmini(int(x), kmaxi(nx - 2, 0));
    int j = kmini(int(y), kmaxi(ny - 2, 0));
    int k = kmini(int(z), kmaxi(nz - 2, 0));
    Cell c;
    c.base = (std::int64_t(k) * ny + j) * std::int64_t(nx) + i;
    c.dx = nx > 1 ? 1 : 0;
    c.dy = ny > 1 ? nx : 0;
    c.dz = nz > 1 ? nx * ny : 0;
    c.fx = x - float(i);
    c.fy = y - float(j);
    c.fz = z - float(k);
    return c;
  }
};

template <class T>
LL_HD_INLINE float trilinearStored(const T* d, const Cell& c) {
  const T* p = d + c.base;
  float v000 = float(p[0]), v100 = float(p[c.dx]);
  float v010 = float(p[c.dy]), v110 = float(p[c.dy + c.dx]);
  float v001 = float(p[c.dz]), v101 = float(p[c.dz + c.dx]);
  float v011 = float(p[c.dz + c.dy]), v111 = float(p[c.dz + c.dy + c.dx]);
  float a = klerp(v000, v100, c.fx), b = klerp(v010, v110, c.fx);
  float e = klerp(v001, v101, c.fx), g = klerp(v011, v111, c.fx);
  return klerp(klerp(a, b, c.fy), klerp(e, g, c.fy), c.fz);
}

// 3x3 linear map (row-major) taking voxel-space gradients to model-space ones: the inverse
// transpose of worldFromVoxel's linear part (gradients are covectors).
struct Mat3f {
  float m[3][3]{};
  LL_HD_INLINE Vec3f apply(Vec3f v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
};

// Plain trilinear sampler, gradients computed on the fly (central differences, h = 1 voxel,
// of the trilinear field: 6 more trilinear fetches per shaded sample).
template <class T>
struct TrilinearSampler {
  using Value = float;
  const T* data = nullptr;
  GridShape shape;
  float slope = 1.f, intercept = 0.f;
  Mat3f modelGradFromVoxelGrad;

  LL_HD_INLINE float stored(Vec3f p) const { return trilinearStored(data, shape.cell(p)); }
  LL_HD_INLINE float sample(Vec3f p) const { return stored(p) * slope + intercept; }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const {
    Vec3f g{stored(Vec3f{p.x + 1.f, p.y, p.z}) - stored(Vec3f{p.x - 1.f, p.y, p.z}),
            stored(Vec3f{p.x, p.y + 1.f, p.z}) - stored(Vec3f{p.x, p.y - 1.f, p.z}),
            stored(Vec3f{p.x, p.y, p.z + 1.f}) - stored(Vec3f{p.x, p.y, p.z - 1.f})};
    return modelGradFromVoxelGrad.apply(g * (0.5f * slope));
  }
};

// Precomputed gradients: one int16 x 4 (x, y, z, unused) per voxel, model frame, value units per
// mm = q * scale. Built once per volume by the backend (central differences at voxel centres).
struct GradientGridView {
  const std::int16_t* data = nullptr;  // 4 per voxel
  float scale = 1.f;
};

template <class T>
struct PrecomputedGradientSampler {
  using Value = float;
  const T* data = nullptr;
  GridShape shape;
  float slope = 1.f, intercept = 0.f;
  GradientGridView grad;

  LL_HD_INLINE float sample(Vec3f p) const { return trilinearStored(data, shape.cell(p)) * slope + intercept; }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const {
    Cell c = shape.cell(p);
    const std::int16_t* g = grad.data;
    float out[3];
    for (int a = 0; a < 3; ++a) {
      const std::int16_t* q = g + a;
      auto at = [&](std::int64_t o) { return float(q[(c.base + o) * 4]); };
      float v000 = at(0), v100 = at(c.dx), v010 = at(c.dy), v110 = at(c.dy + c.dx);
      float v001 = at(c.dz), v101 = at(c.dz + c.dx), v011 = at(c.dz + c.dy), v111 = at(c.dz + c.dy + c.dx);
      float x0 = klerp(klerp(v000, v100, c.fx), klerp(v010, v110, c.fx), c.fy);
      float x1 = klerp(klerp(v001, v101, c.fx), klerp(v011, v111, c.fx), c.fy);
      out[a] = klerp(x0, x1, c.fz);
    }
    return Vec3f{out[0], out[1], out[2]} * grad.scale;
  }
};

}  // namespace ll::render
