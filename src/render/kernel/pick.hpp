#pragma once
// Picking: where a ray first shows something. The same ray (makeRay), box clip (clipToBox),
// sampler and classifier as the march, so the point found is the first sample the render
// composites with a non-zero opacity (without jitter: the sample grid starts at the box entry).
// A small scalar routine for one ray at a time (a click), not a frame.
#include "core/hd.hpp"
#include "render/kernel/frame.hpp"

namespace ll::render {

// True when a sample of `ray` has a non-zero opacity; tHit is its ray parameter (world mm along
// ray.dirWorld, as RayContext's t).
template <class Sampler, class Classifier>
LL_HD inline bool firstVisibleSample(const FrameParams& f, const Sampler& sampler, const Classifier& classifier,
                                     RayContext ray, float& tHit) {
  if (!clipToBox(ray, f)) return false;
  auto perRay = classifier.forRay(ray);  // per-ray state (classify may update it)
  const float step = f.stepMm > 0.f ? f.stepMm : 0.5f;
  const int kEnd = int((ray.tExit - ray.tEnter) / step);
  for (int k = 0; k <= kEnd; ++k) {
    const float t = ray.tEnter + float(k) * step;
    if (perRay.classify(sampler.sample(ray.originVoxel + ray.dirVoxel * t), t).a > 0.f) {
      tHit = t;
      return true;
    }
  }
  return false;
}

}  // namespace ll::render
