#pragma once
// Phong shading with a headlight, weighted by the gradient magnitude, and Eq. 3 compositing.
#include "core/hd.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/lanes.hpp"
#include "transfer/trapezoid.hpp"

namespace ll::render {

// Shades the TF colour c (non-premultiplied) with the model-frame gradient g.
// Headlight: light and viewer share the direction, so the half vector is the light vector and
// n.h = n.l. Two-sided (|n.l|), as VTK's default two-sided lighting: a CT surface is lit
// whichever way its gradient points.
// Weighting: w = min(1, |g| / gRef) blends between unlit (ambient + diffuse, no specular: how the
// TF colour looks under a light facing it) and fully lit, so flat noisy regions, whose normals
// are random, do not sparkle.
LL_HD_INLINE Rgbaf shadePhong(const FrameParams& f, Rgbaf c, Vec3f g) {
  RgbaL<float> s{c.r, c.g, c.b, c.a};
  shadePhongLane<ScalarLane>(f, s, g.x, g.y, g.z);  // lanes.hpp: the one copy (packets too)
  return Rgbaf{s.r, s.g, s.b, s.a};
}

// Front-to-back compositing, Eq. 3 (compositeLane in lanes.hpp).
LL_HD_INLINE void compositeFrontToBack(Rgbaf& acc, const Rgbaf& s) {
  RgbaL<float> a{acc.r, acc.g, acc.b, acc.a};
  compositeLane(a, RgbaL<float>{s.r, s.g, s.b, s.a});
  acc = Rgbaf{a.r, a.g, a.b, a.a};
}

// The ray's colour over the background (premultiplied accumulation over a straight background).
LL_HD_INLINE Rgbaf overBackground(const Rgbaf& acc, const Rgbaf& bg) {
  float t = 1.f - acc.a;
  return Rgbaf{acc.r + t * bg.r * bg.a, acc.g + t * bg.g * bg.a, acc.b + t * bg.b * bg.a, acc.a + t * bg.a};
}

// Opacity correction for a step of `exponent` opacity units: a' = 1 - (1 - a)^exponent.
LL_HD_INLINE float correctOpacity(float a, float exponent) {
  if (a <= 0.f) return 0.f;
  if (a >= 1.f) return 1.f;
  return 1.f - powf(1.f - a, exponent);
}

}  // namespace ll::render
