#pragma once
// What the render thread drives: one image of a snapshot at a given resolution divisor.
#include <atomic>
#include <cstdint>
#include <string>

#include "app/viewer/core/render_snapshot.hpp"
#include "core/image.hpp"

namespace ll::app {

struct FrameStats {
  double ms = 0;               // wall time of this pass
  std::uint64_t samples = 0;   // volume samples taken (0 when the renderer does not count)
};

class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Renders `snap` at (width/divisor) x (height/divisor) with the step scaled by stepScale.
  // Returns false when `cancel` became true before the image was complete (it is discarded).
  virtual bool render(const RenderSnapshot& snap, int divisor, float stepScale, const std::atomic<bool>& cancel, Image& out,
                      FrameStats& stats) = 0;
  virtual std::string name() const = 0;
};

}  // namespace ll::app
