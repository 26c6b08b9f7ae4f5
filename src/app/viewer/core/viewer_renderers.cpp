#include "app/viewer/core/viewer_renderers.hpp"

#include "core/memory_budget.hpp"

namespace ll::app {

ViewerRenderers makeViewerRenderers(const Scene& scene, int threads, render::SimdLevel isa,
                                    std::uint64_t memoryCap) {
  ViewerRenderers r;
  // The picker first, within the whole cap: it needs the least (the volume, its skipping grids and
  // tables; a click never shades, so its gradient grid is planned but never built).
  r.picker = std::make_unique<CpuFrameRenderer>(scene.volume, 1, isa, scene.labelSampling, true, memoryCap);
  // The frames' renderer has the same grids and tables as the picker (same options) and maybe a
  // gradient grid: at least the picker's share again. Checked here so that the refusal names the
  // user's cap and both renderers; then it gets what the picker leaves, and its gradient grid
  // steps down to fit that.
  const std::uint64_t share = r.picker->ownBytes();
  if (memoryCap > 0)
    checkMemoryCap(
        MemoryEstimate{{{"volume", scene.volume->byteSize()},
                        {"3D view's renderer", share},
                        {"picking renderer", share}}},
        memoryCap, "the viewer",
        scene.volume->meta().count("path") ? scene.volume->meta().at("path") : scene.source.string());
  r.frames = std::make_unique<CpuFrameRenderer>(scene.volume, threads, isa, scene.labelSampling, false,
                                                capLeft(memoryCap, share));
  r.ownBytes = r.picker->ownBytes() + r.frames->ownBytes() + r.frames->plannedGradientBytes();
  return r;
}

std::uint64_t capLeft(std::uint64_t memoryCap, std::uint64_t taken) {
  if (memoryCap == 0) return 0;
  return memoryCap > taken ? memoryCap - taken : 1;
}

}  // namespace ll::app
