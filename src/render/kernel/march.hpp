#pragma once
// The one march loop (CPU and CUDA): jittered start, empty-space skipping over the brick grid,
// trilinear sampling, classification, Phong, Eq. 3 compositing, early ray termination.
//
// Sample positions are t_k = tStart + k * step for integer k, with or without skipping:
// skipping only jumps k over bricks the classifier calls empty, so it cannot move a sample.
#include <cstdint>

#include "core/hd.hpp"
#include "render/kernel/frame.hpp"
#include "render/kernel/kmath.hpp"
#include "render/kernel/sampler.hpp"
#include "render/kernel/shading.hpp"
#include "render/kernel/skip_grid.hpp"

namespace ll::render {

struct RayResult {
  Rgbaf color;  // premultiplied accumulation (before the background)
  std::uint32_t samples = 0, skipped = 0, shaded = 0;
};

// Distance along the ray to where it leaves the axis-aligned box [lo, hi] (voxel space).
LL_HD_INLINE float exitDistance(Vec3f o, Vec3f invD, Vec3f lo, Vec3f hi) {
  float tx = invD.x > 0.f ? (hi.x - o.x) * invD.x : (invD.x < 0.f ? (lo.x - o.x) * invD.x : 3.0e38f);
  float ty = invD.y > 0.f ? (hi.y - o.y) * invD.y : (invD.y < 0.f ? (lo.y - o.y) * invD.y : 3.0e38f);
  float tz = invD.z > 0.f ? (hi.z - o.z) * invD.z : (invD.z < 0.f ? (lo.z - o.z) * invD.z : 3.0e38f);
  return kmin(tx, kmin(ty, tz));
}

// Samples fetched ahead per batch (see marchRay). One on the GPU, where a thread's arrays would
// live in local memory and other warps hide the latency instead.
#if defined(__CUDA_ARCH__)
constexpr int kMarchBatch = 1;
#else
constexpr int kMarchBatch = 8;
#endif

template <class Sampler, class Classifier>
LL_HD inline RayResult marchRay(const FrameParams& f, const Sampler& sampler, const Classifier& classifier,
                                const SkipGridView& grid, const RayContext& ray) {
  RayResult res;
  Rgbaf acc{0.f, 0.f, 0.f, 0.f};
  const float step = f.stepMm;
  const float tStart = ray.tEnter + (f.jitter ? pixelJitter(std::uint32_t(ray.px), std::uint32_t(ray.py)) * step : 0.f);
  if (tStart > ray.tExit) { res.color = acc; return res; }
  // Last sample index: t_k <= tExit.
  const int kEnd = int((ray.tExit - tStart) / step);
  auto perRay = classifier.forRay(ray);
  const Vec3f o = ray.originVoxel, d = ray.dirVoxel;
  const Vec3f invD{d.x != 0.f ? 1.f / d.x : 0.f, d.y != 0.f ? 1.f / d.y : 0.f, d.z != 0.f ? 1.f / d.z : 0.f};
  const bool skip = f.skipping && grid.valid();
  const float B = float(grid.brickSize);
  std::uint32_t samples = 0, skipped = 0, shaded = 0;
  int k = 0;
  while (k <= kEnd) {
    int kSeg = kEnd;  // last sample of this segment
    if (skip) {
      float t = tStart + float(k) * step;
      Vec3f p = o + d * t;
      int ix, iy, iz;
      int b = grid.brickOf(p, ix, iy, iz);
      Vec3f lo{float(ix) * B, float(iy) * B, float(iz) * B};
      float tb = exitDistance(o, invD, lo, lo + Vec3f{B, B, B});
      // Samples with t_k < tb lie in this brick (up to rounding, which the border covers).
      int kb = int(ceilf((tb - tStart) / step)) - 1;
      if (kb < k) kb = k;
      const BrickRange& r = grid.ranges[b];
      if (!perRay.regionVisible(b, r.lo, r.hi)) {
        int n = kmini(kb, kEnd) - k + 1;
        skipped += std::uint32_t(n);
        k += n;
        continue;
      }
      kSeg = kmini(kb, kEnd);
    }
    // Samples go in batches: first fetch and classify kMarchBatch samples (independent work, so
    // the CPU overlaps their long latency chains: cell, 8 loads, lerps, table), then shade and
    // composite them in order. One sample at a time, each sample's chain ran almost alone
    // (batches measured ~12 % less time per frame on the CT). Samples fetched past an early
    // termination are wasted and not counted.
    while (k <= kSeg) {
      const int n = kmini(kMarchBatch, kSeg - k + 1);
      Rgbaf cols[kMarchBatch];
      Vec3f grads[kMarchBatch];  // fused samplers only
      for (int j = 0; j < n; ++j) {
        float t = tStart + float(k + j) * step;
        Vec3f p = o + d * t;
        // A fused sampler (PackedSampler) returns the gradient with the value: one fetch.
        if constexpr (FusesGradient<Sampler>::value) cols[j] = perRay.classify(sampler.sampleWithGradient(p, grads[j]), t);
        else cols[j] = perRay.classify(sampler.sample(p), t);
      }
      for (int j = 0; j < n; ++j) {
        Rgbaf c = cols[j];
        // No branch on the opacity without shading: a transparent sample composites nothing
        // (w = 0), and a branch that mispredicts at every tissue border costs more than it saves.
        if (f.shading) {
          if (!(c.a > 0.f)) continue;
          Vec3f g;
          if constexpr (FusesGradient<Sampler>::value) g = grads[j];
          else g = sampler.gradient(o + d * (tStart + float(k + j) * step));
          c = shadePhong(f, c, g);
          ++shaded;
        }
        compositeFrontToBack(acc, c);
        if (acc.a >= f.earlyTermination) {
          res.color = acc;
          res.samples = samples + std::uint32_t(j + 1);
          res.skipped = skipped;
          res.shaded = shaded;
          return res;
        }
      }
      samples += std::uint32_t(n);
      k += n;
    }
  }
  res.color = acc;
  res.samples = samples;
  res.skipped = skipped;
  res.shaded = shaded;
  return res;
}

// One pixel end to end: ray, box clip, march, background. Returns the straight RGBA in [0,1].
template <class Sampler, class Classifier>
LL_HD inline Rgbaf renderPixel(const FrameParams& f, const Sampler& sampler, const Classifier& classifier,
                               const SkipGridView& grid, int x, int y, RayResult* stats = nullptr) {
  RayContext ray = makeRay(f, x, y);
  RayResult r;
  r.color = Rgbaf{0.f, 0.f, 0.f, 0.f};
  if (clipToBox(ray, f.boxHi)) r = marchRay(f, sampler, classifier, grid, ray);
  if (stats) *stats = r;
  return overBackground(r.color, f.background);
}

}  // namespace ll::render
