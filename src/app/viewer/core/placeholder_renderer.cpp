#include "app/viewer/core/placeholder_renderer.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "render/kernel/frame.hpp"

namespace ll::app {

PlaceholderRenderer::PlaceholderRenderer(std::shared_ptr<const Volume> volume)
    : volume_(std::move(volume)), range_(volume_->valueRange()) {}

bool PlaceholderRenderer::render(const RenderSnapshot& snap, int divisor, float stepScale,
                                 const std::atomic<bool>& cancel, Image& out, FrameStats& stats) {
  auto t0 = std::chrono::steady_clock::now();
  const Volume& v = *volume_;
  render::RenderSettings s = snap.settings;
  s.downsample = divisor;
  s.stepScale = stepScale * 2.f;  // a MIP needs no fine step
  render::VolumeGeometry g{v.worldFromVoxel(), int(v.dims().x), int(v.dims().y), int(v.dims().z)};
  render::FrameParams f = render::makeFrameParams(snap.camera, snap.worldFromModel, g, s, 1.f, 1.f);
  const int w = f.renderWidth, h = f.renderHeight;
  out = Image(w, h, Rgba8{std::uint8_t(s.background.r * 255), std::uint8_t(s.background.g * 255),
                          std::uint8_t(s.background.b * 255), 255});
  const double lo = range_.min, span = std::max(1e-6, range_.max - range_.min);
  std::atomic<std::uint64_t> samples{0};
  tbb::parallel_for(0, h, [&](int y) {
    if (cancel.load(std::memory_order_relaxed)) return;
    std::uint64_t n = 0;
    for (int x = 0; x < w; ++x) {
      render::RayContext r = render::makeRay(f, x, y);
      if (!render::clipToBox(r, f.boxHi)) continue;
      double best = lo;
      for (float t = r.tEnter; t <= r.tExit; t += f.stepMm) {
        Vec3f q = r.originVoxel + r.dirVoxel * t;
        auto i = std::int64_t(q.x + 0.5f), j = std::int64_t(q.y + 0.5f), k = std::int64_t(q.z + 0.5f);
        best = std::max(best, v.valueAt(std::min(i, v.dims().x - 1), std::min(j, v.dims().y - 1),
                                        std::min(k, v.dims().z - 1)));
        ++n;
      }
      float gval = std::pow(float(std::clamp((best - lo) / span, 0.0, 1.0)), 0.7f);
      // Tint inside the lenses so the lens path is visible before the real lens exists.
      bool inLens = false;
      for (const auto& L : snap.lenses) {
        if (!L.enabled) continue;
        double dx = (r.px / snap.camera.width - L.cx) * snap.camera.width / snap.camera.height;
        double dy = r.py / snap.camera.height - L.cy;
        if (dx * dx + dy * dy < double(L.radius) * L.radius) inLens = true;
      }
      auto u8 = [](float c) { return std::uint8_t(std::clamp(c, 0.f, 1.f) * 255.f + 0.5f); };
      if (gval > 0.02f)
        out.at(x, y) = inLens ? Rgba8{u8(gval * 0.4f), u8(gval), u8(gval * 0.5f), 255}
                              : Rgba8{u8(gval), u8(gval), u8(gval), 255};
    }
    samples += n;
  });
  stats.samples = samples;
  stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return !cancel.load();
}

}  // namespace ll::app
