#pragma once
// Trapezoid transfer function evaluation (DESIGN.md "The paper, made precise").
// One host-device function used by every renderer and by the table baker.
#include "core/hd.hpp"
#include "core/math.hpp"

namespace ll {

// Smoothstep ramp g(t) = t^2 (3 - 2t), t clamped to [0, 1]. (The paper's 3 - 3t is a typo.)
LL_HD_INLINE constexpr float smoothRamp(float t) {
  t = t < 0.f ? 0.f : (t > 1.f ? 1.f : t);
  return t * t * (3.f - 2.f * t);
}

// One band: [b0, b1, b2, b3] in data units, colour (linear RGB in [0,1]), peak opacity.
struct Trapezoid {
  float b0 = 0, b1 = 0, b2 = 0, b3 = 0;
  float r = 1, g = 1, b = 1;
  float opacity = 1;
};

// Weight in [0, 1]: ramp up on [b0,b1], 1 on [b1,b2], ramp down on [b2,b3], 0 elsewhere.
// A zero-width ramp is a step (the plateau's closed ends belong to the band).
LL_HD_INLINE constexpr float trapezoidWeight(const Trapezoid& t, float f) {
  if (f < t.b0 || f > t.b3) return 0.f;
  if (f < t.b1) return (t.b1 > t.b0) ? smoothRamp((f - t.b0) / (t.b1 - t.b0)) : 1.f;
  if (f <= t.b2) return 1.f;
  return (t.b3 > t.b2) ? 1.f - smoothRamp((f - t.b2) / (t.b3 - t.b2)) : 1.f;
}

struct Rgbaf {
  float r = 0, g = 0, b = 0, a = 0;
};

enum class TfMode : int { Overlapping = 0, Disjoint = 1 };

// Evaluates K bands at value f. Overlapping (CT, Eq. 2): opacities add, clamped to 1; colour is
// the opacity-weighted mix. Disjoint (segmented MRI, Eq. 4): the first band with non-zero weight.
// bandMask, when not null, scales each band's opacity (lens: 0 hides a band, 1 keeps it).
LL_HD inline Rgbaf evaluateTrapezoids(const Trapezoid* bands, int count, TfMode mode, float f,
                                      const float* bandScale = nullptr) {
  Rgbaf out;
  float wsum = 0.f;
  for (int j = 0; j < count; ++j) {
    float a = trapezoidWeight(bands[j], f) * bands[j].opacity;
    if (bandScale) a *= bandScale[j];
    if (a <= 0.f) continue;
    if (mode == TfMode::Disjoint) return Rgbaf{bands[j].r, bands[j].g, bands[j].b, a > 1.f ? 1.f : a};
    out.r += a * bands[j].r;
    out.g += a * bands[j].g;
    out.b += a * bands[j].b;
    wsum += a;
  }
  if (wsum > 0.f) {
    out.r /= wsum;
    out.g /= wsum;
    out.b /= wsum;
  }
  out.a = wsum > 1.f ? 1.f : wsum;
  return out;
}

}  // namespace ll
