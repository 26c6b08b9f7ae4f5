#pragma once
// Kernel-facing view of a baked transfer-function table (host-device, non-owning).
//
// entries[i] holds RGBA for real value lo + i * (hi - lo) / (size - 1); colour is NOT
// premultiplied; alpha is the opacity per opacityUnit (world mm) of ray length, to be corrected
// for the actual step with 1 - (1 - a)^(step / unit).
// Optional per-band tables (bandEntries: size * bandCount, band-major) let the lens select or
// hide single bands without re-baking.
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

  LL_HD_INLINE float indexOf(float v) const {
    float t = (v - lo) / (hi - lo) * float(size - 1);
    return t < 0.f ? 0.f : (t > float(size - 1) ? float(size - 1) : t);
  }
  // Linear interpolation between entries.
  LL_HD_INLINE Rgbaf lookup(float v) const { return lookupIn(entries, v); }
  LL_HD_INLINE Rgbaf lookupBand(int band, float v) const {
    return lookupIn(bandEntries + std::ptrdiff_t(band) * size, v);
  }
  LL_HD_INLINE Rgbaf lookupIn(const Rgbaf* e, float v) const {
    float t = indexOf(v);
    int i = int(t);
    if (i >= size - 1) return e[size - 1];
    float f = t - float(i);
    const Rgbaf& a = e[i];
    const Rgbaf& b = e[i + 1];
    return Rgbaf{a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, a.a + (b.a - a.a) * f};
  }
};

}  // namespace ll
