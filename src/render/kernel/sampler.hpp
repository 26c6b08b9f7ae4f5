#pragma once
// Trilinear sampling of a typed voxel grid and gradients by central differences.
//
// A Sampler is the policy the march loop reads values through:
//   using Value = ...;                   what the classifier receives (float: the real value)
//   Value sample(Vec3f pVoxel) const;    trilinear, rescaled (slope * stored + intercept)
//   Vec3f gradient(Vec3f pVoxel) const;  value units per mm in the MODEL frame
// and optionally (kFusedGradient = true) Value sampleWithGradient(Vec3f, Vec3f& g) const, which
// the march then calls instead of both (PackedSampler: one fetch for the two).
// (A label-aware sampler for layered MRI returns a struct with the value and the label.)
#include <cstdint>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "core/volume_view.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/lanes.hpp"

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
    // Clamp first (cellLane): a ray clipped to the box may stray by a rounding error, and NaNs
    // must not turn into indices.
    Cell c;
    int i, j, k;
    cellLane<ScalarLane>(p.x, p.y, p.z, nx, ny, nz, i, j, k, c.fx, c.fy, c.fz);
    c.base = (std::int64_t(k) * ny + j) * std::int64_t(nx) + i;
    c.dx = nx > 1 ? 1 : 0;
    c.dy = ny > 1 ? nx : 0;
    c.dz = nz > 1 ? nx * ny : 0;
    return c;
  }
};

template <class T>
LL_HD_INLINE float trilinearStored(const T* d, const Cell& c) {
  const T* p = d + c.base;
  const float v[8] = {float(p[0]), float(p[c.dx]), float(p[c.dy]), float(p[c.dy + c.dx]),
                      float(p[c.dz]), float(p[c.dz + c.dx]), float(p[c.dz + c.dy]), float(p[c.dz + c.dy + c.dx])};
  return trilinearLane(v, c.fx, c.fy, c.fz);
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
  // Central differences of the trilinear field: stored(p + e) - stored(p - e) per axis, halved
  // (fieldGradientLane, the one copy the ray packets use too).
  LL_HD_INLINE Vec3f gradient(Vec3f p) const {
    const int nx = shape.nx, ny = shape.ny, nz = shape.nz;
    int i, j, k;
    float fx, fy, fz;
    cellLane<ScalarLane>(p.x, p.y, p.z, nx, ny, nz, i, j, k, fx, fy, fz);
    struct Fetch {
      const T* d;
      int nx, ny;
      LL_HD_INLINE float one(int x, int y, int z) const { return float(d[(std::int64_t(z) * ny + y) * std::int64_t(nx) + x]); }
      LL_HD_INLINE void pair(int x, int y, int z, float& a, float& b) const {
        a = one(x, y, z);
        b = one(kmini(x + 1, nx - 1), y, z);
      }
    } f{data, nx, ny};
    const int i1 = kmini(i + 1, nx - 1), j1 = kmini(j + 1, ny - 1), k1 = kmini(k + 1, nz - 1);
    const float v[8] = {f.one(i, j, k),  f.one(i1, j, k),  f.one(i, j1, k),  f.one(i1, j1, k),
                        f.one(i, j, k1), f.one(i1, j, k1), f.one(i, j1, k1), f.one(i1, j1, k1)};
    Vec3f g;
    fieldGradientLane<ScalarLane>(f, i, j, k, fx, fy, fz, nx, ny, nz, v, g.x, g.y, g.z);
    return modelGradFromVoxelGrad.apply(g * (0.5f * slope));
  }
};

// Precomputed gradients: one int16 x 4 (x, y, z, w) per voxel, model frame, value units per
// mm = q * scale. Built once per volume by the backend (central differences at voxel centres).
// w is the stored value minus valueOffset when hasValue (integer volumes of at most 16 bits:
// exact), so one 8-byte record serves a sample and its gradient (PackedSampler); else unused.
// Label-aware frames (labeled_sampler.hpp) may carry each voxel's label in the low
// kRecordLabelBits bits of x (labelBits): the ray packets then read a corner's label with its
// record instead of testing its value against every band. The x gradient loses those bits (an
// error below 16 / 32767 of the largest component), on every path alike.
struct GradientGridView {
  static constexpr int kRecordLabelBits = 4;
  static constexpr int kRecordLabelMask = (1 << kRecordLabelBits) - 1;
  const std::int16_t* data = nullptr;  // 4 per voxel
  float scale = 1.f;
  bool hasValue = false;
  float valueOffset = 0.f;  // stored value = w + valueOffset
  bool labelBits = false;   // x's low bits hold the label under the frame's label bands
};

// Trilinear interpolation of 4-component int16 records (the gradient grid) at cell c, all four
// lanes at once: the x neighbours are adjacent records, so each (y, z) corner pair is one
// 16-byte load (4 loads per sample instead of 24 scalar ones). The lerps go y, z, then x on
// every path, so the vector and the scalar code agree up to FMA contraction.
LL_HD_INLINE void trilinearRecords4(const std::int16_t* records, const Cell& c, float out[4]) {
  const std::int16_t* q = records + c.base * 4;
  const std::int64_t oy = std::int64_t(c.dy) * 4, oz = std::int64_t(c.dz) * 4;
#if !defined(__CUDACC__) && (defined(__GNUC__) || defined(__clang__))
  if (c.dx == 1) {
    typedef short S8 __attribute__((vector_size(16)));
    typedef float F8 __attribute__((vector_size(32)));
    typedef float F4 __attribute__((vector_size(16)));
    S8 s00, s10, s01, s11;  // (no helper returning F8: a vector return is an ABI question without AVX)
    __builtin_memcpy(&s00, q, sizeof s00);
    __builtin_memcpy(&s10, q + oy, sizeof s10);
    __builtin_memcpy(&s01, q + oz, sizeof s01);
    __builtin_memcpy(&s11, q + oz + oy, sizeof s11);
    F8 r00 = __builtin_convertvector(s00, F8), r10 = __builtin_convertvector(s10, F8);
    F8 r01 = __builtin_convertvector(s01, F8), r11 = __builtin_convertvector(s11, F8);
    F8 a = r00 + (r10 - r00) * c.fy, b = r01 + (r11 - r01) * c.fy;
    F8 m = a + (b - a) * c.fz;
    F4 x0 = __builtin_shufflevector(m, m, 0, 1, 2, 3), x1 = __builtin_shufflevector(m, m, 4, 5, 6, 7);
    F4 x = x0 + (x1 - x0) * c.fx;
    for (int i = 0; i < 4; ++i) out[i] = x[i];
    return;
  }
#endif
  const std::int64_t ox = std::int64_t(c.dx) * 4;
  for (int i = 0; i < 4; ++i) {
    float a0 = klerp(float(q[i]), float(q[oy + i]), c.fy), b0 = klerp(float(q[oz + i]), float(q[oz + oy + i]), c.fy);
    float a1 = klerp(float(q[ox + i]), float(q[ox + oy + i]), c.fy),
          b1 = klerp(float(q[ox + oz + i]), float(q[ox + oz + oy + i]), c.fy);
    out[i] = klerp(klerp(a0, b0, c.fz), klerp(a1, b1, c.fz), c.fx);
  }
}

template <class T>
struct PrecomputedGradientSampler {
  using Value = float;
  const T* data = nullptr;
  GridShape shape;
  float slope = 1.f, intercept = 0.f;
  GradientGridView grad;

  LL_HD_INLINE float sample(Vec3f p) const { return trilinearStored(data, shape.cell(p)) * slope + intercept; }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const {
    float g[4];
    trilinearRecords4(grad.data, shape.cell(p), g);
    return Vec3f{g[0], g[1], g[2]} * grad.scale;
  }
};

// Value and gradient from the packed records (GradientGridView with hasValue), interpolated
// together in one trilinearRecords4: a shaded sample then costs about what an unshaded one
// does. Measured on the CT with Phong: ~8 % faster than the value from the plain volume and
// the gradient from the grid for the shaded samples only (PrecomputedGradientSampler), although
// every sample reads 8 bytes per voxel instead of 2.
template <class T>
struct PackedSampler {
  using Value = float;
  static constexpr bool kFusedGradient = true;  // march.hpp: use sampleWithGradient
  const T* data = nullptr;  // the plain volume (LabeledSampler reads its corners from it)
  GridShape shape;
  float slope = 1.f, intercept = 0.f;
  GradientGridView grad;

  // Returns the real value; g = the model-frame gradient (value units per mm).
  LL_HD_INLINE float sampleWithGradient(Vec3f p, Vec3f& g) const {
    float r[4];
    trilinearRecords4(grad.data, shape.cell(p), r);
    g = Vec3f{r[0], r[1], r[2]} * grad.scale;
    return (r[3] + grad.valueOffset) * slope + intercept;
  }
  LL_HD_INLINE float sample(Vec3f p) const {
    Vec3f g;
    return sampleWithGradient(p, g);
  }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const {
    Vec3f g;
    sampleWithGradient(p, g);
    return g;
  }
};

// Compact gradients for big volumes (CpuRenderer's GradientStorage::Compact): 4 bytes a voxel
// instead of the records' 8, the model-frame gradient (value units per mm) as three int8
// mantissas and a shared exponent byte e: g = q * 2^(e - 128) (e = 0: the zero vector). The
// shared exponent keeps 7 bits of every gradient relative to its own length (about half a
// degree of direction), weak and strong alike, with no scale to choose per volume; corners are
// decoded before they are interpolated, so a sample interpolates the true gradients, as the
// records do.
struct CompactGradientView {
  const std::int8_t* data = nullptr;  // 4 per voxel: x, y, z, exponent (as uint8)
};

// A 32-bit pattern as a float, per lane (I: int or a GCC vector of int32; F the same width).
template <class F, class I>
LL_HD_INLINE F bitsAsFloat(I bits) {
#if defined(__CUDA_ARCH__)
  return __int_as_float(bits);
#else
  F f;
  __builtin_memcpy(&f, &bits, sizeof f);
  return f;
#endif
}

// One compact record read as a little-endian 32-bit word w (bytes: x, y, z mantissas, exponent),
// decoded per lane: the one copy of the decode for the scalar march and the ray packets.
template <class L>
LL_HD_INLINE void compactGradientLane(typename L::I w, typename L::F& gx, typename L::F& gy, typename L::F& gz) {
  using I = typename L::I;
  using F = typename L::F;
  const I e = (w >> 24) & 0xff;
  // The float 2^(e - 128) built from its bits (biased exponent e - 1): no ldexp per corner.
  const F k = bitsAsFloat<F>(e == 0 ? L::splati(0) : (e - 1) << 23);
  auto mantissa = [](I b) { return L::toF(((b & 0xff) ^ 0x80) - 0x80); };  // the byte, sign-extended
  gx = mantissa(w) * k;
  gy = mantissa(w >> 8) * k;
  gz = mantissa(w >> 16) * k;
}

// Trilinear interpolation of the 8 decoded compact records w[i] (i = x + 2y + 4z) of a cell:
// lerps y, z, then x, as trilinearRecords4.
template <class L>
LL_HD_INLINE void trilinearCompactLane(const typename L::I (&w)[8], typename L::F fx, typename L::F fy,
                                       typename L::F fz, typename L::F& gx, typename L::F& gy, typename L::F& gz) {
  using F = typename L::F;
  F c[8][3];
  for (int i = 0; i < 8; ++i) compactGradientLane<L>(w[i], c[i][0], c[i][1], c[i][2]);
  F g[3];
  for (int a = 0; a < 3; ++a) {
    const F x0 = lerpLane(lerpLane(c[0][a], c[2][a], fy), lerpLane(c[4][a], c[6][a], fy), fz);
    const F x1 = lerpLane(lerpLane(c[1][a], c[3][a], fy), lerpLane(c[5][a], c[7][a], fy), fz);
    g[a] = lerpLane(x0, x1, fx);
  }
  gx = g[0];
  gy = g[1];
  gz = g[2];
}

// The compact records' gradient at cell c (the scalar lane of trilinearCompactLane).
LL_HD_INLINE Vec3f trilinearCompact(const std::int8_t* records, const Cell& c) {
  const std::int8_t* q = records + c.base * 4;
  const std::int64_t ox = std::int64_t(c.dx) * 4, oy = std::int64_t(c.dy) * 4, oz = std::int64_t(c.dz) * 4;
  int w[8];
  for (int i = 0; i < 8; ++i) __builtin_memcpy(&w[i], q + ((i & 1) ? ox : 0) + ((i & 2) ? oy : 0) + ((i & 4) ? oz : 0), 4);
  Vec3f g;
  trilinearCompactLane<ScalarLane>(w, c.fx, c.fy, c.fz, g.x, g.y, g.z);
  return g;
}

// The value from the plain volume, the gradient from the compact grid.
template <class T>
struct CompactGradientSampler {
  using Value = float;
  const T* data = nullptr;
  GridShape shape;
  float slope = 1.f, intercept = 0.f;
  CompactGradientView grad;

  LL_HD_INLINE float sample(Vec3f p) const { return trilinearStored(data, shape.cell(p)) * slope + intercept; }
  LL_HD_INLINE Vec3f gradient(Vec3f p) const { return trilinearCompact(grad.data, shape.cell(p)); }
};

// Does the sampler give the gradient with the value (one fetch)?
template <class S, class = void>
struct FusesGradient {
  static constexpr bool value = false;
};
template <class S>
struct FusesGradient<S, decltype(void(S::kFusedGradient))> {
  static constexpr bool value = S::kFusedGradient;
};

}  // namespace ll::render
