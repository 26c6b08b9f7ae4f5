#pragma once
// FrameParams: everything the march needs for one frame, derived on the host from the camera,
// the model pose, the volume geometry and the settings. Plain data (copyable to a GPU).
#include <cmath>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/render_params.hpp"
#include "render/kernel/scalar_lane.hpp"

namespace ll::render {

struct FrameParams {
  Camera camera;
  int renderWidth = 0, renderHeight = 0;  // this pass's resolution (camera size / downsample)
  float pixelScale = 1.f;                 // full-resolution pixels per rendered pixel
  Mat4f voxelFromWorld = Mat4f::identity();
  Vec3f boxHi{0.f, 0.f, 0.f};             // voxel box is [0, boxHi] (= n - 1 per axis)
  float stepMm = 0.5f;                    // world distance between samples
  float opacityExponent = 0.5f;           // step / opacity unit (tables are corrected with it)
  bool shading = true;
  bool jitter = true;
  bool skipping = true;
  PhongParams phong;
  float gradientRefInv = 0.f;             // 1 / gRef (value units per mm); 0 = no weighting
  float earlyTermination = 0.99f;
  Vec3f lightModel{0.f, 0.f, 1.f};        // unit direction towards the headlight, model frame
  Rgbaf background{0.f, 0.f, 0.f, 1.f};
  // Clip planes in voxel space: a point p (voxel coordinates) is kept when dot(n, p) >= d.
  Vec3f clipNormalVoxel[kMaxClipPlanes];
  float clipOffsetVoxel[kMaxClipPlanes] = {};
  int clipCount = 0;
};

// Geometry of the volume as the kernel needs it (host side).
struct VolumeGeometry {
  Mat4 worldFromVoxel = Mat4::identity();  // the volume's own (model) frame
  int nx = 1, ny = 1, nz = 1;
};

inline double minSpacing(const Mat4& worldFromVoxel) {
  double s[3];
  for (int c = 0; c < 3; ++c) {
    Vec3 col = worldFromVoxel.column(c);
    s[c] = std::sqrt(dot(col, col));
  }
  double m = s[0] < s[1] ? s[0] : s[1];
  return m < s[2] ? m : s[2];
}

// valueRange: the real-value range the TF table covers (for the gradient weighting).
// tfOpacityUnitVoxels: the TF's opacity unit when settings.opacityUnitVoxels is 0.
inline FrameParams makeFrameParams(const Camera& cam, const Mat4& worldFromModel, const VolumeGeometry& g,
                                   const RenderSettings& s, float valueRange, float tfOpacityUnitVoxels) {
  FrameParams f;
  f.camera = cam;
  int ds = s.downsample < 1 ? 1 : s.downsample;
  f.renderWidth = (cam.width + ds - 1) / ds;
  f.renderHeight = (cam.height + ds - 1) / ds;
  f.pixelScale = float(ds);
  Mat4 worldFromVoxel = worldFromModel * g.worldFromVoxel;
  Mat4 voxelFromWorld;
  if (!invert(worldFromVoxel, voxelFromWorld)) voxelFromWorld = Mat4::identity();
  f.voxelFromWorld = Mat4f(voxelFromWorld);
  f.boxHi = Vec3f(float(g.nx - 1), float(g.ny - 1), float(g.nz - 1));
  double spacing = minSpacing(g.worldFromVoxel);
  double stepVox = double(s.stepVoxels) * double(s.stepScale > 0.f ? s.stepScale : 1.f);
  if (!(stepVox > 0.0)) stepVox = 0.5;
  f.stepMm = float(stepVox * spacing);
  double unitVox = s.opacityUnitVoxels > 0.f ? s.opacityUnitVoxels : (tfOpacityUnitVoxels > 0.f ? tfOpacityUnitVoxels : 1.f);
  f.opacityExponent = float(stepVox / unitVox);
  f.shading = s.shading;
  f.jitter = s.jitter;
  f.skipping = s.emptySpaceSkipping;
  f.phong = s.phong;
  f.gradientRefInv = (s.gradientRefFraction > 0.f && valueRange > 0.f) ? 1.f / (s.gradientRefFraction * valueRange) : 0.f;
  f.earlyTermination = s.earlyTermination;
  f.background = s.background;
  // Clip planes, from the volume's world frame (n . x >= c) to voxel space: x = W p, so
  // n . (W p) = (W^T n) . p; the offset is unchanged up to the translation, n . (W p) = n . (L p + t).
  for (int i = 0; i < s.clip.count && i < kMaxClipPlanes; ++i) {
    const Vec3 n(s.clip.planes[i].normal);
    const Vec3 t = g.worldFromVoxel.transformPoint(Vec3{0, 0, 0});
    Vec3 nv;
    for (int c = 0; c < 3; ++c) nv[c] = dot(n, g.worldFromVoxel.column(c));
    f.clipNormalVoxel[f.clipCount] = Vec3f(nv);
    f.clipOffsetVoxel[f.clipCount] = float(double(s.clip.planes[i].offset) - dot(n, t));
    ++f.clipCount;
  }
  // Headlight: a directional light from the camera along its view direction (VTK's default).
  // Normals live in the model frame, so the light goes there: l_model = modelFromWorld * l.
  Mat4 modelFromWorld;
  if (!invert(worldFromModel, modelFromWorld)) modelFromWorld = Mat4::identity();
  Vec3 l = modelFromWorld.transformVector(-Vec3(cam.forward));
  f.lightModel = Vec3f(normalize(l));
  return f;
}

// The ray set-up, written once over a lane policy L (scalar_lane.hpp): makeRay, clipToBox and
// beginMarch below are its scalar lane (the scalar march, picking, CUDA), and the CPU's ray
// packets run the same templates on 8 or 16 lanes (packet_march.hpp, RayQueue), so every path
// takes the same rays, spans and sample positions.

// One ray per lane: the pixel centre in FULL-resolution pixels, the world ray (unit direction),
// its voxel-space twin (p(t) = ov + t dv, t in world mm along the world direction for both),
// and its span in the volume after clipToBoxLane.
template <class L>
struct RayLane {
  typename L::F px, py;
  typename L::F ow[3], dw[3];
  typename L::F ov[3], dv[3];
  typename L::F tEnter, tExit;
};

// The ray through the centre of rendered pixel (x, y).
template <class L>
LL_HD_INLINE void makeRayLane(const FrameParams& f, typename L::F x, typename L::F y, RayLane<L>& r) {
  using F = typename L::F;
  r.px = (x + 0.5f) * f.pixelScale;
  r.py = (y + 0.5f) * f.pixelScale;
  const Camera& c = f.camera;
  const float aspect = float(c.width) / float(c.height);
  const F sx = (2.f * r.px / float(c.width) - 1.f) * aspect;
  const F sy = 1.f - 2.f * r.py / float(c.height);
  if (c.projection == Projection::Perspective) {
    const F a = sx * c.tanHalfFovY, b = sy * c.tanHalfFovY;
    F v[3];
    for (int i = 0; i < 3; ++i) {
      r.ow[i] = L::splat(c.position[i]);
      v[i] = c.forward[i] + c.right[i] * a + c.up[i] * b;
    }
    const F len = L::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);  // knormalize
    const F inv = len > 0.f ? 1.f / (len > 0.f ? len : L::splat(1.f)) : L::splat(0.f);
    for (int i = 0; i < 3; ++i) r.dw[i] = v[i] * inv;
  } else {
    const F a = sx * c.orthoHalfHeight, b = sy * c.orthoHalfHeight;
    for (int i = 0; i < 3; ++i) {
      r.ow[i] = c.position[i] + c.right[i] * a + c.up[i] * b;
      r.dw[i] = L::splat(c.forward[i]);
    }
  }
  const auto& M = f.voxelFromWorld.m;  // transformPoint / transformVector
  for (int i = 0; i < 3; ++i) {
    r.ov[i] = M[i][0] * r.ow[0] + M[i][1] * r.ow[1] + M[i][2] * r.ow[2] + M[i][3];
    r.dv[i] = M[i][0] * r.dw[0] + M[i][1] * r.dw[1] + M[i][2] * r.dw[2];
  }
}

// Slab test against the voxel box [0, boxHi] (tEnter >= 0), then the frame's clip planes: each
// keeps one side of the ray, so the span only shrinks (the march, skipping and packets see a
// shorter ray). The mask says which lanes' rays keep a non-empty span.
template <class L>
LL_HD_INLINE typename L::M clipToBoxLane(const FrameParams& f, RayLane<L>& r) {
  using F = typename L::F;
  using M = typename L::M;
  F t0 = L::splat(0.f), t1 = L::splat(3.0e38f);
  M hit = L::splati(0) == 0;
  for (int a = 0; a < 3; ++a) {
    const F o = r.ov[a], d = r.dv[a];
    const float h = f.boxHi[a];
    const M parallel = d == 0.f;  // inside the slab or missed
    hit = hit & !(parallel & ((o < 0.f) | (o > h)));
    const F inv = 1.f / (parallel ? L::splat(1.f) : d);
    const F ta = (0.f - o) * inv, tb = (h - o) * inv;
    const M swap = ta > tb;
    const F lo = swap ? tb : ta, hi = swap ? ta : tb;
    t0 = parallel ? t0 : (t0 > lo ? t0 : lo);  // kmax
    t1 = parallel ? t1 : (t1 < hi ? t1 : hi);  // kmin
  }
  hit = hit & (t1 >= t0);
  for (int i = 0; i < f.clipCount; ++i) {
    // dot(n, o + t d) >= c  <=>  t * dn >= c - dot(n, o)
    const Vec3f n = f.clipNormalVoxel[i];
    const F dn = n.x * r.dv[0] + n.y * r.dv[1] + n.z * r.dv[2];
    const F rest = f.clipOffsetVoxel[i] - (n.x * r.ov[0] + n.y * r.ov[1] + n.z * r.ov[2]);
    const M parallel = dn == 0.f;
    hit = hit & !(parallel & (rest > 0.f));  // parallel to the plane, on the cut side
    const F t = rest / (parallel ? L::splat(1.f) : dn);
    t0 = dn > 0.f ? (t0 > t ? t0 : t) : t0;
    t1 = dn < 0.f ? (t1 < t ? t1 : t) : t1;
  }
  r.tEnter = t0;
  r.tExit = t1;
  return hit & (t1 >= t0);
}

// Deterministic per-pixel hash in [0, 1): the jittered ray start is reproducible.
template <class L>
LL_HD_INLINE typename L::F pixelJitterLane(typename L::U x, typename L::U y) {
  typename L::U h = x * 0x8da6b343u ^ y * 0xd8163841u;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return L::toF(L::fromU(h >> 8)) * (1.f / 16777216.f);
}
LL_HD_INLINE float pixelJitter(std::uint32_t x, std::uint32_t y) { return pixelJitterLane<ScalarLane>(x, y); }

// The ray's samples: the first at tEnter plus the pixel's jitter, the last kEnd steps on with
// t_k <= tExit. The mask says which lanes have one.
template <class L>
LL_HD_INLINE typename L::M beginMarchLane(const FrameParams& f, typename L::F px, typename L::F py,
                                          typename L::F tEnter, typename L::F tExit, typename L::F& tStart,
                                          typename L::I& kEnd) {
  tStart = tEnter;
  if (f.jitter) tStart = tEnter + pixelJitterLane<L>(L::toU(L::toI(px)), L::toU(L::toI(py))) * f.stepMm;
  kEnd = L::toI((tExit - tStart) / f.stepMm);
  return !(tStart > tExit);
}

// 1 / d, and 0 for d = 0 (the march's exit distances take no step along such an axis).
template <class L>
LL_HD_INLINE typename L::F inverseLane(typename L::F d) {
  return d != 0.f ? 1.f / (d != 0.f ? d : L::splat(1.f)) : L::splat(0.f);
}

// The scalar lane of the above, on RayContext.
LL_HD_INLINE RayContext makeRay(const FrameParams& f, int x, int y) {
  RayLane<ScalarLane> l;
  makeRayLane<ScalarLane>(f, float(x), float(y), l);
  RayContext r;
  r.px = l.px;
  r.py = l.py;
  r.originWorld = Vec3f{l.ow[0], l.ow[1], l.ow[2]};
  r.dirWorld = Vec3f{l.dw[0], l.dw[1], l.dw[2]};
  r.originVoxel = Vec3f{l.ov[0], l.ov[1], l.ov[2]};
  r.dirVoxel = Vec3f{l.dv[0], l.dv[1], l.dv[2]};
  return r;
}

LL_HD_INLINE bool clipToBox(RayContext& r, const FrameParams& f) {
  RayLane<ScalarLane> l;
  for (int i = 0; i < 3; ++i) {
    l.ov[i] = r.originVoxel[i];
    l.dv[i] = r.dirVoxel[i];
  }
  const bool hit = clipToBoxLane<ScalarLane>(f, l);
  r.tEnter = l.tEnter;
  r.tExit = l.tExit;
  return hit;
}

}  // namespace ll::render
