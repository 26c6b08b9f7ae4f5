#include "app/viewer/core/movie_recorder.hpp"

#include <atomic>

#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/session.hpp"
#include "video/movie.hpp"

namespace ll::app {

std::vector<ViewState> turntableStates(const ViewState& start, int n) {
  std::vector<ViewState> states;
  for (int i = 0; i < n; ++i) {
    ViewState v = start;
    v.camera.azimuthDeg += 360.0 * double(i) / double(n);
    states.push_back(v);
  }
  return states;
}

void recordMovie(const std::filesystem::path& path, const std::vector<ViewState>& states, const RenderSnapshot& look,
                 render::Projection projection, std::shared_ptr<const Volume> volume, bool labelSampling, int width,
                 int height, int fps, int threads, const std::function<void(int, int)>& progress,
                 std::uint64_t memoryCap) {
  const Box bounds = volume->worldBounds();
  CpuFrameRenderer renderer(volume, threads, render::SimdLevel::Auto, labelSampling, true, memoryCap);
  video::MovieWriter writer(path, width, height, video::MovieOptions{fps});
  std::atomic<bool> cancel{false};
  Image img;
  FrameStats st;
  for (std::size_t i = 0; i < states.size(); ++i) {
    RenderSnapshot snap = snapshotFor(states[i], look.tf, look.bandVisible, look.settings, look.progressive, projection,
                                      bounds, width, height);
    snap.tfGeneration = look.tfGeneration;
    renderer.render(snap, RenderWorker::sharpestDivisor(snap.progressive), 1.f, cancel, img, st);
    writer.add(img);
    if (progress) progress(int(i + 1), int(states.size()));
  }
  writer.finish();
}

}  // namespace ll::app
