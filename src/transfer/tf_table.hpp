#pragma once
// Kernel-facing view of a baked transfer-function table (host-device, non-owning).
//
// entries[i] holds RGBA for real value lo + i * (hi - lo) / (size - 1); colour is NOT
// premultiplied; alpha is the opacity per opacityUnit (world mm) of ray length, to be corrected
// for the actual step with 1 - (1 - a)^(step / unit).
// Optional per-band tables (bandEntries: size * bandCount, band-major) let the lens select or
// hide single bands without re-baking.
//
// Pre-integrated table (Engel, Kraus, Ertl 2001), optional: preint[front * preintSize + back]
// is the colour (NOT premultiplied: the segment's emitted colour divided by its opacity) and
// opacity of a ray segment of length opacityUnit whose value runs linearly from the front
// value to the back value; table axes cover [lo, hi] with preintSize samples each.
// What the kernel does with it, per segment between two consecutive samples sf (front) and
// sb (back) a step `step` apart (same length units as opacityUnit):
//     Rgbaf e = table.lookupPreint(sf, sb);
//     float a = stepOpacity(e.a, step / opacityUnit);   // 1 - (1 - a)^(step / unit)
//     composite e.rgb with a (front to back, exactly as for the 1-D table).
// The opacity correction is exact for pre-integrated segments: the optical depth of a segment
// over the same value range scales linearly with its length. The colour is then approximate
// (self-attenuation inside the segment changes with its length), which is the usual trade-off.
// Per-band pre-integrated tables (bandPreint: bandCount * preintSize^2, band-major) serve the lens.
#include <cmath>
#include <cstddef>

#include "core/hd.hpp"
#include "transfer/trapezoid.hpp"

namespace ll {

struct TfTableView {
  const Rgbaf* entries = nullptr;
  int size = 0;
  float lo = 0.f, hi = 1.f;
  float opacityUnit = 1.f;  // opacity unit distance; BakedTf stores voxels, the renderer rescales
  // Per band: entries of that band alone (same layout), bandCount tables.
  const Rgbaf* bandEntries = nullptr;
  int bandCount = 0;
  // Pre-integrated 2-D table (Engel 2001): preint[front * size + back], or null.
  const Rgbaf* preint = nullptr;
  int preintSize = 0;
  const Rgbaf* bandPreint = nullptr;  // per band, or null

  // Entries per value unit; a caller that looks up many values (the march) computes it once
  // and uses the *Scaled lookups: no division per sample.
  LL_HD_INLINE float scale() const { return float(size - 1) / (hi - lo); }
  LL_HD_INLINE float preintScale() const { return float(preintSize - 1) / (hi - lo); }
  // (Clamps as max then min: maxss/minss, no branches; a NaN maps to entry 0.)
  LL_HD_INLINE static float clampIndex(float t, float last) {
    t = t > 0.f ? t : 0.f;
    return t < last ? t : last;
  }
  // Linear interpolation between entries.
  LL_HD_INLINE Rgbaf lookup(float v) const { return lookupScaled(entries, v, scale()); }
  LL_HD_INLINE Rgbaf lookupBand(int band, float v) const {
    return lookupScaled(bandEntries + std::ptrdiff_t(band) * size, v, scale());
  }
  LL_HD_INLINE Rgbaf lookupScaled(const Rgbaf* e, float v, float scale) const {
    if (size < 2) return e[0];
    float t = clampIndex((v - lo) * scale, float(size - 1));
    int i = int(t);
    i = i < size - 2 ? i : size - 2;  // t = size - 1 interpolates to the last entry (f = 1)
    float f = t - float(i);
    const Rgbaf& a = e[i];
    const Rgbaf& b = e[i + 1];
    return Rgbaf{a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, a.a + (b.a - a.a) * f};
  }

  // --- pre-integrated lookups (only when preint != null) ---
  LL_HD_INLINE bool hasPreintegrated() const { return preint != nullptr && preintSize >= 2; }
  // Segment from value `front` to value `back`, of length opacityUnit. Bilinear in the table.
  LL_HD_INLINE Rgbaf lookupPreint(float front, float back) const { return lookupPreintIn(preint, front, back); }
  LL_HD_INLINE Rgbaf lookupPreintBand(int band, float front, float back) const {
    return lookupPreintIn(bandPreint + std::ptrdiff_t(band) * preintSize * preintSize, front, back);
  }
  LL_HD_INLINE Rgbaf lookupPreintIn(const Rgbaf* t, float front, float back) const {
    return lookupPreintScaled(t, front, back, preintScale());
  }
  LL_HD_INLINE Rgbaf lookupPreintScaled(const Rgbaf* t, float front, float back, float scale) const {
    const int n = preintSize;
    const float last = float(n - 1);
    float x = clampIndex((front - lo) * scale, last), y = clampIndex((back - lo) * scale, last);
    int i = int(x), j = int(y);
    if (i > n - 2) i = n - 2;
    if (j > n - 2) j = n - 2;
    float fx = x - float(i), fy = y - float(j);
    const Rgbaf& e00 = t[std::ptrdiff_t(i) * n + j];
    const Rgbaf& e01 = t[std::ptrdiff_t(i) * n + j + 1];
    const Rgbaf& e10 = t[std::ptrdiff_t(i + 1) * n + j];
    const Rgbaf& e11 = t[std::ptrdiff_t(i + 1) * n + j + 1];
    float w00 = (1.f - fx) * (1.f - fy), w01 = (1.f - fx) * fy, w10 = fx * (1.f - fy), w11 = fx * fy;
    return Rgbaf{w00 * e00.r + w01 * e01.r + w10 * e10.r + w11 * e11.r,
                 w00 * e00.g + w01 * e01.g + w10 * e10.g + w11 * e11.g,
                 w00 * e00.b + w01 * e01.b + w10 * e10.b + w11 * e11.b,
                 w00 * e00.a + w01 * e01.a + w10 * e10.a + w11 * e11.a};
  }
};

// Opacity of a step of `stepOverUnit` opacity units for a table opacity `a` given per unit:
// 1 - (1 - a)^(step / unit) (DESIGN.md Eq. 3 note). Used for 1-D and pre-integrated entries alike.
LL_HD_INLINE float stepOpacity(float a, float stepOverUnit) {
  if (a >= 1.f) return 1.f;
  if (a <= 0.f) return 0.f;
  return 1.f - powf(1.f - a, stepOverUnit);
}

}  // namespace ll
