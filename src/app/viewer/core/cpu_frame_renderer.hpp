#pragma once
// The render thread's adapter to a render::Renderer (the CPU backend's): re-bakes the TF only when the snapshot's
// tfGeneration changes, turns the snapshot's normalized lenses into pixel lenses, and maps the
// pass ladder onto the renderer's progressive settings (downsample, stepScale) and cancellation.
#include <memory>
#include <optional>

#include "app/viewer/core/frame_renderer.hpp"
#include "render/cpu/cpu_renderer.hpp"

namespace ll::app {

class CpuFrameRenderer : public FrameRenderer {
 public:
  // labelSampling: label-aware sampling of a layered volume (by the TF's disjoint bands).
  // isa: the instruction set, as resolveIsa() returned it (Auto: resolved again on the render thread).
  // fullSizeImages: every pass comes back at the camera's full size (the renderer upscales a
  // coarse pass on the CPU: what a PNG or a movie needs); false: a pass at divisor d comes back
  // at about 1/d of the size, for a window whose GPU magnifies the texture for nothing.
  // memoryCap: render::CpuRendererOptions::memoryCap (the volume and the renderer's own data;
  // 0: the default budget). The renderer is made here, on the calling thread, so a volume over
  // the cap throws ll::InputError (naming the bytes) from this constructor, before the render
  // thread or a window exists.
  CpuFrameRenderer(std::shared_ptr<const Volume> volume, int threads, render::SimdLevel isa, bool labelSampling,
                   bool fullSizeImages = true, std::uint64_t memoryCap = 0);
  bool render(const RenderSnapshot& snap, int divisor, float stepScale, const std::atomic<bool>& cancel, Image& out,
              FrameStats& stats) override;
  std::string name() const override;
  // The first visible point (the volume's own world frame) under full-resolution pixel (px, py)
  // of the snapshot's 3D view: render::CpuRenderer::firstVisiblePoint with this snapshot's TF,
  // hidden layers and lenses. The GUI thread keeps its own instance for clicks (a renderer
  // serves one thread).
  std::optional<Vec3> pick(const RenderSnapshot& snap, double px, double py);
  // The renderer's own data, the shared volume not counted (bytes): what it holds (skipping grids,
  // and the gradient grid once built) and the allowance its plan sets aside for tables.
  std::uint64_t ownBytes() const;
  // The gradient grid its plan chose (bytes; built at the first shaded frames, 0 for none).
  std::uint64_t plannedGradientBytes() const;

 private:
  void sync(const RenderSnapshot& snap);  // renderer, TF and lenses up to date with snap

  std::shared_ptr<const Volume> volume_;
  bool labelSampling_;
  bool fullSizeImages_;
  std::unique_ptr<render::CpuRenderer> renderer_;
  std::uint64_t tfGeneration_ = ~std::uint64_t(0);
  std::vector<std::uint8_t> bandVisible_;
};

}  // namespace ll::app
