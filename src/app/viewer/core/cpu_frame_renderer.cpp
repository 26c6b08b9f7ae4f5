#include "app/viewer/core/cpu_frame_renderer.hpp"

#include <algorithm>

#include "lens/lens_tf.hpp"

namespace ll::app {

CpuFrameRenderer::CpuFrameRenderer(std::shared_ptr<const Volume> volume, int threads, render::SimdLevel isa,
                                   bool labelSampling, bool fullSizeImages, std::uint64_t memoryCap)
    : volume_(std::move(volume)), labelSampling_(labelSampling), fullSizeImages_(fullSizeImages) {
  render::CpuRendererOptions o;
  o.threads = threads;
  o.simd = isa;
  o.memoryCap = memoryCap;
  renderer_ = std::make_unique<render::CpuRenderer>(volume_, o);
}

std::string CpuFrameRenderer::name() const { return renderer_->description(); }

std::uint64_t CpuFrameRenderer::ownBytes() const {
  return renderer_->ownMemoryBytes() + render::kRendererTableAllowance;
}

std::uint64_t CpuFrameRenderer::plannedGradientBytes() const {
  return render::gradientGridBytes(renderer_->gradientStorage(), volume_->voxelCount());
}

void CpuFrameRenderer::sync(const RenderSnapshot& snap) {
  if (snap.tfGeneration != tfGeneration_ || snap.bandVisible != bandVisible_) {
    // Hidden layers: zero opacity in the renderer's copy; the labels still know every band.
    TransferFunction tf = snap.tf;
    for (std::size_t j = 0; j < tf.bands.size() && j < snap.bandVisible.size(); ++j)
      if (!snap.bandVisible[j]) tf.bands[j].shape.opacity = 0.f;
    renderer_->setTransferFunction(tf);
    bandVisible_ = snap.bandVisible;
    if (labelSampling_) {
      render::LabelBandsView v;
      LabelIntervals li = labelIntervalsFrom(snap.tf);
      for (int j = 0; j < li.count && j < render::LabelBandsView::kMax; ++j) {
        v.lo[j] = li.lo[j];
        v.hi[j] = li.hi[j];
        v.count = j + 1;
      }
      renderer_->setLabelBands(v);
    }
    tfGeneration_ = snap.tfGeneration;
  }
  renderer_->setLenses(snap.lenses);
}

std::optional<Vec3> CpuFrameRenderer::pick(const RenderSnapshot& snap, double px, double py) {
  sync(snap);
  // Picking is the CPU backend's scalar march (render/kernel/pick.hpp).
  return renderer_->firstVisiblePoint(snap.camera, snap.worldFromModel, snap.settings, px, py);
}

bool CpuFrameRenderer::render(const RenderSnapshot& snap, int divisor, float stepScale,
                              const std::atomic<bool>& cancel, Image& out, FrameStats& stats) {
  sync(snap);
  render::RenderSettings s = snap.settings;
  s.downsample = std::max(1, divisor);
  s.stepScale = stepScale;
  render::RenderControl control;
  control.cancel = &cancel;
  render::Camera camera = snap.camera;
  if (!fullSizeImages_ && divisor > 1) {
    // A small camera instead of the renderer's downsample, so no CPU upscale and a texture
    // 1/d^2 the size; the lenses' pixels shrink with it. The rounded size changes the aspect by
    // at most half a coarse pixel over the image, which a moving view does not show.
    const float d = float(divisor);
    camera.width = std::max(1, int(std::lround(float(snap.camera.width) / d)));
    camera.height = std::max(1, int(std::lround(float(snap.camera.height) / d)));
    LensSet lenses = snap.lenses;
    for (int i = 0; i < lenses.count; ++i) {
      Lens& l = lenses.lenses[i];
      l.cx /= d;
      l.cy /= d;
      l.radius /= d;
      l.corner /= d;
      l.soft /= d;
    }
    renderer_->setLenses(lenses);
    s.downsample = 1;
  }
  render::FrameStats st = renderer_->render(camera, snap.worldFromModel, s, out, control);
  stats.ms = st.ms;
  stats.samples = st.samples;
  return !st.cancelled && !cancel.load();
}

}  // namespace ll::app
