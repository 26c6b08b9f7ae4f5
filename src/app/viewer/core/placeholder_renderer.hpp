#pragma once
// A throwaway maximum-intensity projection, used only until the CPU ray caster is available,
// so the window/texture/thread path can be exercised. Not the project's renderer.
#include <memory>

#include "app/viewer/core/frame_renderer.hpp"
#include "core/volume.hpp"

namespace ll::app {

class PlaceholderRenderer : public FrameRenderer {
 public:
  explicit PlaceholderRenderer(std::shared_ptr<const Volume> volume);
  bool render(const RenderSnapshot& snap, int divisor, float stepScale, const std::atomic<bool>& cancel, Image& out,
              FrameStats& stats) override;
  std::string name() const override { return "placeholder MIP"; }

 private:
  std::shared_ptr<const Volume> volume_;
  ValueRange range_;
};

}  // namespace ll::app
