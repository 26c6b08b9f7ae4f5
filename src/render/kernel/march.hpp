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

// One ray's sample grid in voxel space: sample k sits at o + d * (tStart + k * step), k = 0..kEnd.
struct MarchSpan {
  Vec3f o, d, invD;
  float tStart = 0.f, step = 1.f;
  int kEnd = -1;
};

// The ray's samples (jittered start, last sample t_k <= tExit). False when it has none.
LL_HD_INLINE bool beginMarch(const FrameParams& f, const RayContext& ray, MarchSpan& s) {
  s.step = f.stepMm;
  if (!beginMarchLane<ScalarLane>(f, ray.px, ray.py, ray.tEnter, ray.tExit, s.tStart, s.kEnd)) return false;
  s.o = ray.originVoxel;
  s.d = ray.dirVoxel;
  s.invD = Vec3f{inverseLane<ScalarLane>(s.d.x), inverseLane<ScalarLane>(s.d.y), inverseLane<ScalarLane>(s.d.z)};
  return true;
}

// Does a classifier's per-ray object see visibility exactly through the grid's brick flags
// (PerRay::kBrickFlags = true)? Then the coarse level made from those flags applies.
template <class P, class = void>
struct UsesBrickFlags {
  static constexpr bool value = false;
};
template <class P>
struct UsesBrickFlags<P, decltype(void(P::kBrickFlags))> {
  static constexpr bool value = P::kBrickFlags;
};

// The last sample (at least k, at most kEnd) before the ray leaves the cube [lo, lo + size]
// that sample k is in: samples with t < the exit distance lie in it (up to rounding, which the
// bricks' border covers).
LL_HD_INLINE int lastSampleInCube(const MarchSpan& s, int k, Vec3f lo, float size) {
  const float tb = exitDistance(s.o, s.invD, lo, lo + Vec3f{size, size, size});
  const int kb = int(ceilf((tb - s.tStart) / s.step)) - 1;
  return kmini(kb < k ? k : kb, s.kEnd);
}

// Empty-space skipping for the scalar march (the CPU's ray packets do the same over three levels
// in SIMD, packet_march.hpp): from sample k, jumps over bricks (and coarse blocks) that perRay
// calls empty, counting them in `skipped`, and sets kSeg to the last sample of the brick (or
// all-visible coarse block) where the ray goes on; kEnd without skipping. False when the ray
// has no samples left (k > kEnd).
template <class PerRay>
LL_HD_INLINE bool nextSegment(const SkipGridView& grid, bool skip, const PerRay& perRay, const MarchSpan& s, int& k,
                              int& kSeg, std::uint32_t& skipped) {
  if (!skip) {
    kSeg = s.kEnd;
    return k <= s.kEnd;
  }
  const float B = float(grid.brickSize);
  const bool coarse = UsesBrickFlags<PerRay>::value && grid.coarseFlags != nullptr;
  const float C = float(grid.coarseSize);
  while (k <= s.kEnd) {
    float t = s.tStart + float(k) * s.step;
    Vec3f p = s.o + s.d * t;
    int ix, iy, iz;
    if (coarse) {
      const std::uint8_t fl = grid.coarseFlags[grid.coarseOf(p, ix, iy, iz)];
      if (fl != 1) {  // empty: jump over the block; all visible: one segment through it
        kSeg = lastSampleInCube(s, k, Vec3f{float(ix) * C, float(iy) * C, float(iz) * C}, C);
        if (fl & 2) return true;
        skipped += std::uint32_t(kSeg - k + 1);
        k = kSeg + 1;
        continue;
      }
    }
    int b = grid.brickOf(p, ix, iy, iz);
    kSeg = lastSampleInCube(s, k, Vec3f{float(ix) * B, float(iy) * B, float(iz) * B}, B);
    const BrickRange& r = grid.ranges[b];
    if (perRay.regionVisible(b, r.lo, r.hi)) return true;
    skipped += std::uint32_t(kSeg - k + 1);
    k = kSeg + 1;
  }
  return false;
}

template <class Sampler, class Classifier>
LL_HD inline RayResult marchRay(const FrameParams& f, const Sampler& sampler, const Classifier& classifier,
                                const SkipGridView& grid, const RayContext& ray) {
  RayResult res;
  Rgbaf acc{0.f, 0.f, 0.f, 0.f};
  res.color = acc;
  MarchSpan span;
  if (!beginMarch(f, ray, span)) return res;
  const float tStart = span.tStart, step = span.step;
  const Vec3f o = span.o, d = span.d;
  auto perRay = classifier.forRay(ray);
  const bool skip = f.skipping && grid.valid();
  std::uint32_t samples = 0, skipped = 0, shaded = 0;
  int k = 0, kSeg = -1;
  while (nextSegment(grid, skip, perRay, span, k, kSeg, skipped)) {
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
  if (clipToBox(ray, f)) r = marchRay(f, sampler, classifier, grid, ray);
  if (stats) *stats = r;
  return overBackground(r.color, f.background);
}

}  // namespace ll::render
