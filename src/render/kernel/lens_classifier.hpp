#pragma once
// The lens classifier (paper Sect. 2.4; DESIGN.md "Lens"): a Classifier policy for marchRay
// (see classifier.hpp for the contract).
//
// Per ray, forRay() computes each lens's weight from the ray's pixel (lensWeight: the cone from
// the eye through the window is exactly the set of rays whose pixel is in the window; for an
// orthographic camera the same test gives the cylinder) and, for a lens with a depth range, the
// ray-parameter interval of its depth slab. Per sample, classify() starts from the context table
// and lays each lens's table over it with the lens's weight (later lenses on top):
//     c = context(v);  for each lens l with w_l > 0 (and t in its slab):  c = mix(c, inside_l(v), w_l)
// (mix with w_l = 1 is inside_l(v) itself, so classifyLensesLane looks up only the top table.)
// The tables are the step-corrected bakes of the context TF and of lensTransferFunction() (the TF
// with the other bands' opacities scaled): the same evaluateTrapezoids and the same correction as
// the plain path, so there is one copy of the classification math. A ray outside every lens
// (w = 0) reads the context table only: with contextFade == 1 it is the TfClassifier's table, so
// pixels outside the lens equal the no-lens render exactly.
//
// Empty-space skipping: a brick is visible for THIS ray when any table that contributes to the
// ray is non-zero over the brick's value range. A ray fully inside a lens without a depth range
// sees only the lens table, so bricks visible under the context but empty under the lens (the
// skin in front of the bone) are skipped, and bricks empty under the context but visible
// through the lens (a hidden band) are marched.
#include <cstdint>

#include "core/hd.hpp"
#include "lens/lens.hpp"
#include "render/kernel/classifier.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/tf_table.hpp"

namespace ll::render {

// One table with its "any opacity in [lo, hi]" tests.
struct ClassTable {
  TfTableView table;                    // step-corrected
  OpacityRangeView range;               // over `table`
  const std::uint8_t* bricks = nullptr; // per-brick visibility under `table` (or null: use range)
  LL_HD_INLINE bool visible(int brick, float lo, float hi) const {
    return bricks ? bricks[brick] != 0 : range.any(lo, hi);
  }
};

struct LensClassifier {
  ClassTable context;                   // outside every ROI (the context TF, faded if asked)
  ClassTable inside[kMaxLenses];        // per lens
  LensSet lenses;                       // geometry (window, soft border, depth range)
  Vec3f viewForward{0.f, 0.f, -1.f};    // camera forward (world): depth = t * dot(dir, forward)

  struct PerRay {
    const LensClassifier* c;
    int n = 0;                          // lenses that touch this ray
    int idx[kMaxLenses];
    float w[kMaxLenses];
    float t0[kMaxLenses], t1[kMaxLenses];  // ROI slab in ray t (mm); [-inf, inf] without depth
    bool contextContributes = true;        // some sample of the ray is classified (partly) by context
    bool insideContributes[kMaxLenses];

    // (classifyLensesLane, lanes.hpp: the ray packets compose the lenses with the same code.)
    LL_HD_INLINE Rgbaf classify(float v, float tMm) const {
      int tab[kMaxLenses];
      for (int i = 0; i < n; ++i) tab[i] = idx[i] + 1;
      auto lookup = [&](int table) {
        const TfTableView& tv = table == 0 ? c->context.table : c->inside[table - 1].table;
        const Rgbaf l = lookupTable(tv, tv.entries, v, tv.scale());
        return RgbaL<float>{l.r, l.g, l.b, l.a};
      };
      const RgbaL<float> s = classifyLensesLane<ScalarLane>(lookup, n, 0, tab, w, t0, t1, tMm, true);
      return Rgbaf{s.r, s.g, s.b, s.a};
    }
    LL_HD_INLINE bool regionVisible(int brick, float lo, float hi) const {
      if (contextContributes && c->context.visible(brick, lo, hi)) return true;
      for (int i = 0; i < n; ++i)
        if (insideContributes[i] && c->inside[idx[i]].visible(brick, lo, hi)) return true;
      return false;
    }
    // Lens weight of this ray at ray parameter t (for tests and tools): the weight of the last
    // lens covering the sample, composed like classify() composes the tables.
    LL_HD_INLINE float weightAt(float tMm) const {
      float r = 0.f;
      for (int i = 0; i < n; ++i)
        if (!(tMm < t0[i] || tMm > t1[i])) r = r + (1.f - r) * w[i];
      return r;
    }
  };

  LL_HD_INLINE PerRay forRay(const RayContext& ray) const {
    PerRay p;
    p.c = this;
    const float cosF = dot(ray.dirWorld, viewForward);  // depth per unit t (> 0 in front)
    for (int l = 0; l < lenses.count && l < kMaxLenses; ++l) {
      const Lens& L = lenses.lenses[l];
      float w = lensWeight(L, ray.px, ray.py);
      if (!(w > 0.f)) continue;
      int i = p.n++;
      p.idx[i] = l;
      p.w[i] = w;
      if (L.hasDepth() && cosF > 0.f) {
        p.t0[i] = L.depthNear / cosF;
        p.t1[i] = L.depthFar / cosF;
      } else {
        p.t0[i] = -3.0e38f;
        p.t1[i] = 3.0e38f;
      }
    }
    // Which tables can reach a sample of this ray: a table is hidden where a later full-weight
    // lens without a depth range covers the whole ray.
    bool covered = false;
    for (int i = p.n - 1; i >= 0; --i) {
      p.insideContributes[i] = !covered;
      const bool whole = p.t0[i] <= -3.0e38f && p.w[i] >= 1.f;
      covered = covered || whole;
    }
    p.contextContributes = !covered;
    return p;
  }
};

// Image position of a world point seen by `cam` (full-resolution pixels, the inverse of
// makeRay) and its view depth (mm along cam.forward). False behind a perspective eye.
LL_HD_INLINE bool projectToImage(const Camera& cam, Vec3f world, float& px, float& py, float& depth) {
  Vec3f d = world - cam.position;
  float z = dot(d, cam.forward), x = dot(d, cam.right), y = dot(d, cam.up);
  depth = z;
  float aspect = float(cam.width) / float(cam.height);
  float sx, sy;
  if (cam.projection == Projection::Perspective) {
    if (!(z > 0.f)) return false;
    sx = x / (z * cam.tanHalfFovY);
    sy = y / (z * cam.tanHalfFovY);
  } else {
    sx = x / cam.orthoHalfHeight;
    sy = y / cam.orthoHalfHeight;
  }
  px = (sx / aspect + 1.f) * 0.5f * float(cam.width);
  py = (1.f - sy) * 0.5f * float(cam.height);
  return true;
}

// Is a world point inside the ROI of lens l (the cone / cylinder through its window, cut to its
// depth range)? Returns the lens weight there (0 outside). The per-ray classifier gives the
// same answer for every sample of a ray, which tests/lens checks against analytic cones.
LL_HD_INLINE float lensWeightAtPoint(const Lens& l, const Camera& cam, Vec3f world) {
  float px, py, z;
  if (!projectToImage(cam, world, px, py, z)) return 0.f;
  if (l.hasDepth() && (z < l.depthNear || z > l.depthFar)) return 0.f;
  return lensWeight(l, px, py);
}

}  // namespace ll::render
