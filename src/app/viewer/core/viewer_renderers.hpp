#pragma once
// The viewer's two renderers of one scene, made together within --mem-cap-gib: the render
// thread's (frames) and the GUI thread's (picking, single-threaded). Both are made before the
// old ones go, so a volume whose renderers do not fit is refused (ll::InputError naming the
// bytes, as `layerlens render` refuses it) while the viewer still shows the previous one; at
// start-up the refusal comes before the window opens (one line, exit 2).
#include <cstdint>
#include <memory>

#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/scene.hpp"
#include "render/cpu/isa.hpp"

namespace ll::app {

struct ViewerRenderers {
  std::unique_ptr<CpuFrameRenderer> frames;  // the render thread's (RenderWorker); images at 1/divisor size
  std::unique_ptr<CpuFrameRenderer> picker;  // the GUI thread's, for clicks
  // Both renderers' own data as planned (the frames' gradient grid included, the volume not):
  // what a third renderer on the same volume (a movie's) leaves of the cap (capLeft).
  std::uint64_t ownBytes = 0;
};

// memoryCap: ViewerOptions::renderMemoryCap (0: each renderer's default budget). The cap covers
// the volume and both renderers' own data: the frames' renderer gets the cap less the picker's
// share (CpuFrameRenderer::ownBytes). Throws InputError "the viewer needs T (volume + 3D view's
// renderer + picking renderer), over the memory cap" (or the picker's own "rendering needs").
ViewerRenderers makeViewerRenderers(const Scene& scene, int threads, render::SimdLevel isa,
                                    std::uint64_t memoryCap);

// The cap of another renderer beside those whose own data takes `taken` bytes: memoryCap less
// it (0, no cap, stays 0; 1 byte when nothing is left, so that its plan refuses with the figure).
std::uint64_t capLeft(std::uint64_t memoryCap, std::uint64_t taken);

}  // namespace ll::app
