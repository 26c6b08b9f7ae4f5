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

// Flank shape. Smooth is the project's (and the paper's) ramp; Linear exists so that files from
// the VTK baseline harness ("ramp linear", VTK's own piecewise-linear default) compare like for like.
enum class RampShape : int { Smooth = 0, Linear = 1 };

LL_HD_INLINE constexpr float rampValue(float t, RampShape shape) {
  if (shape == RampShape::Linear) return t < 0.f ? 0.f : (t > 1.f ? 1.f : t);
  return smoothRamp(t);
}

// One band: [b0, b1, b2, b3] in data units, colour (linear RGB in [0,1]), peak opacity.
// `ramp` is last so that aggregate initialisation {b0,b1,b2,b3,r,g,b,opacity} keeps smoothstep.
struct Trapezoid {
  float b0 = 0, b1 = 0, b2 = 0, b3 = 0;
  float r = 1, g = 1, b = 1;
  float opacity = 1;
  RampShape ramp = RampShape::Smooth;
};

// Weight in [0, 1]: ramp up on [b0,b1], 1 on [b1,b2], ramp down on [b2,b3], 0 elsewhere.
// A zero-width ramp is a step (the plateau's closed ends belong to the band).
LL_HD_INLINE constexpr float trapezoidWeight(const Trapezoid& t, float f) {
  if (f < t.b0 || f > t.b3) return 0.f;
  if (f < t.b1) return (t.b1 > t.b0) ? rampValue((f - t.b0) / (t.b1 - t.b0), t.ramp) : 1.f;
  if (f <= t.b2) return 1.f;
  return (t.b3 > t.b2) ? 1.f - rampValue((f - t.b2) / (t.b3 - t.b2), t.ramp) : 1.f;
}

struct Rgbaf {
  float r = 0, g = 0, b = 0, a = 0;
};

// How bands combine.
//   Overlapping (CT, Eq. 2): opacities add, clamped to 1; colour is the opacity-weighted mix.
//   Disjoint (segmented MRI, Eq. 4): at most one band is non-zero at any value (the loader's
//     validation guarantees it); the first non-zero band wins.
//   Max: opacity is the largest band opacity, colour the opacity-weighted mix (VTK harness
//     "combine max"; not in the paper).
enum class TfMode : int { Overlapping = 0, Disjoint = 1, Max = 2 };

// Evaluates K bands at value f. The colour is NOT premultiplied.
// bandScale, when not null, scales each band's opacity (lens: 0 hides a band, 1 keeps it).
// Where no band is active (alpha 0) the colour is that of the nearest band (by distance to its
// support), as VTK does: tables that interpolate non-premultiplied colour then do not darken
// band edges by blending towards black.
LL_HD inline Rgbaf evaluateTrapezoids(const Trapezoid* bands, int count, TfMode mode, float f,
                                      const float* bandScale = nullptr) {
  Rgbaf out;
  float wsum = 0.f, amax = 0.f;
  int nearest = -1;
  float nearestDist = 0.f;
  for (int j = 0; j < count; ++j) {
    const Trapezoid& t = bands[j];
    float a = trapezoidWeight(t, f) * t.opacity;
    if (bandScale) a *= bandScale[j];
    if (a <= 0.f) {
      float d = f < t.b0 ? t.b0 - f : (f > t.b3 ? f - t.b3 : 0.f);
      if (nearest < 0 || d < nearestDist) {
        nearest = j;
        nearestDist = d;
      }
      continue;
    }
    if (mode == TfMode::Disjoint) return Rgbaf{t.r, t.g, t.b, a > 1.f ? 1.f : a};
    out.r += a * t.r;
    out.g += a * t.g;
    out.b += a * t.b;
    wsum += a;
    amax = a > amax ? a : amax;
  }
  if (wsum > 0.f) {
    out.r /= wsum;
    out.g /= wsum;
    out.b /= wsum;
  } else if (nearest >= 0) {
    out.r = bands[nearest].r;
    out.g = bands[nearest].g;
    out.b = bands[nearest].b;
  }
  float a = mode == TfMode::Max ? amax : wsum;
  out.a = a > 1.f ? 1.f : a;
  return out;
}

}  // namespace ll
