#pragma once
// FrameParams: everything the march needs for one frame, derived on the host from the camera,
// the model pose, the volume geometry and the settings. Plain data (copyable to a GPU).
#include <cmath>

#include "core/hd.hpp"
#include "core/math.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/render_params.hpp"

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

// The world ray through the centre of rendered pixel (x, y) and its voxel-space twin.
// t is measured in world mm along the unit world direction for both.
LL_HD_INLINE RayContext makeRay(const FrameParams& f, int x, int y) {
  RayContext r;
  r.px = (float(x) + 0.5f) * f.pixelScale;
  r.py = (float(y) + 0.5f) * f.pixelScale;
  const Camera& c = f.camera;
  float aspect = float(c.width) / float(c.height);
  float sx = (2.f * r.px / float(c.width) - 1.f) * aspect;
  float sy = 1.f - 2.f * r.py / float(c.height);
  if (c.projection == Projection::Perspective) {
    r.originWorld = c.position;
    r.dirWorld = knormalize(c.forward + c.right * (sx * c.tanHalfFovY) + c.up * (sy * c.tanHalfFovY));
  } else {
    r.originWorld = c.position + c.right * (sx * c.orthoHalfHeight) + c.up * (sy * c.orthoHalfHeight);
    r.dirWorld = c.forward;
  }
  r.originVoxel = f.voxelFromWorld.transformPoint(r.originWorld);
  r.dirVoxel = f.voxelFromWorld.transformVector(r.dirWorld);
  return r;
}

// Slab test against the voxel box [0, hi]; sets tEnter/tExit (tEnter >= 0). False: missed.
LL_HD_INLINE bool clipToBox(RayContext& r, Vec3f hi) {
  float t0 = 0.f, t1 = 3.0e38f;
  for (int a = 0; a < 3; ++a) {
    float o = r.originVoxel[a], d = r.dirVoxel[a], h = hi[a];
    if (d == 0.f) {
      if (o < 0.f || o > h) return false;
      continue;
    }
    float inv = 1.f / d;
    float ta = (0.f - o) * inv, tb = (h - o) * inv;
    if (ta > tb) { float s = ta; ta = tb; tb = s; }
    t0 = kmax(t0, ta);
    t1 = kmin(t1, tb);
  }
  r.tEnter = t0;
  r.tExit = t1;
  return t1 >= t0;
}

// The box clip and then the frame's clip planes: each plane keeps one side of the ray, so the
// span [tEnter, tExit] only shrinks (the march, skipping and packets see a shorter ray).
LL_HD_INLINE bool clipToBox(RayContext& r, const FrameParams& f) {
  if (!clipToBox(r, f.boxHi)) return false;
  for (int i = 0; i < f.clipCount; ++i) {
    // dot(n, o + t d) >= c  <=>  t * dn >= c - dot(n, o)
    const float dn = dot(f.clipNormalVoxel[i], r.dirVoxel);
    const float rest = f.clipOffsetVoxel[i] - dot(f.clipNormalVoxel[i], r.originVoxel);
    if (dn == 0.f) {
      if (rest > 0.f) return false;  // parallel to the plane, on the cut side
      continue;
    }
    const float t = rest / dn;
    if (dn > 0.f) r.tEnter = kmax(r.tEnter, t);
    else r.tExit = kmin(r.tExit, t);
  }
  return r.tExit >= r.tEnter;
}

}  // namespace ll::render
