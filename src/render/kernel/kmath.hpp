#pragma once
// Tiny device-safe helpers for the render kernel (std::min/max/clamp are not device functions).
#include <cmath>
#include <cstdint>

#include "core/hd.hpp"
#include "core/math.hpp"

namespace ll::render {

LL_HD_INLINE float kmin(float a, float b) { return a < b ? a : b; }
LL_HD_INLINE float kmax(float a, float b) { return a > b ? a : b; }
// Written as max then min so that it compiles to maxss/minss, not to branches (the march clamps
// every sample position); a NaN becomes lo.
LL_HD_INLINE float kclamp(float v, float lo, float hi) {
  v = v > lo ? v : lo;
  return v < hi ? v : hi;
}
LL_HD_INLINE int kmini(int a, int b) { return a < b ? a : b; }
LL_HD_INLINE int kmaxi(int a, int b) { return a > b ? a : b; }
LL_HD_INLINE int kclampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }
LL_HD_INLINE float klerp(float a, float b, float t) { return a + (b - a) * t; }

LL_HD_INLINE float klength(Vec3f v) { return sqrtf(v.x * v.x + v.y * v.y + v.z * v.z); }
LL_HD_INLINE Vec3f knormalize(Vec3f v) {
  float l = klength(v);
  return l > 0.f ? v * (1.f / l) : Vec3f{0.f, 0.f, 0.f};
}

// x^p for x in [0, 1]. Integral exponents (the usual Phong powers) use repeated squaring:
// powf costs more than the rest of the shading on the CPU.
LL_HD_INLINE float kpow(float x, float p) {
  int n = int(p);
  if (float(n) == p && n >= 0 && n <= 256) {
    float r = 1.f, b = x;
    while (n) {
      if (n & 1) r *= b;
      b *= b;
      n >>= 1;
    }
    return r;
  }
  return x > 0.f ? powf(x, p) : 0.f;
}

}  // namespace ll::render
