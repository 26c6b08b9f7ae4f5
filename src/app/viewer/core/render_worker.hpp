#pragma once
// The render thread. The GUI thread submit()s snapshots (at most one waits; a newer one replaces
// it) and takes finished frames with takeFrame(); neither call blocks on a render. Progressive
// refinement: every new snapshot is first rendered at 1/coarseFactor resolution, then, while no
// newer snapshot arrives, at half that divisor, down to the sharpest pass. A refinement pass is
// cancelled when a newer snapshot arrives; the coarse pass never is, so a view that keeps moving
// still shows coarse frames, and with ProgressiveOptions::settleMs a view that keeps moving gets
// no refinement passes until it rests.
#include <chrono>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "app/viewer/core/frame_renderer.hpp"

namespace ll::app {

struct RenderedFrame {
  Image image;
  std::uint64_t generation = 0;
  int divisor = 1;
  bool sharpest = false;  // last pass of this generation
  FrameStats stats;
};

struct WorkerStats {
  std::uint64_t framesDone = 0;      // passes completed
  std::uint64_t passesCancelled = 0;
  double lastMs = 0;                 // last completed pass
  double lastSharpMs = 0;            // last completed sharpest pass
  double samplesPerSecond = 0;       // of the last completed pass
  int lastDivisor = 0;
  double busyMs = 0;                 // wall time of every pass, cancelled ones included
};

class RenderWorker {
 public:
  explicit RenderWorker(std::unique_ptr<FrameRenderer> renderer);
  ~RenderWorker();  // stops and joins
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  void submit(RenderSnapshot snap);
  // The newest finished pass not taken yet.
  std::optional<RenderedFrame> takeFrame();
  // True when the sharpest pass of the newest submitted snapshot is finished (and nothing waits).
  bool idle() const;
  // Blocks until idle() or the timeout; returns idle().
  bool waitIdle(double timeoutSeconds);
  WorkerStats stats() const;
  std::string rendererName() const { return renderer_->name(); }
  // The resolution divisor of the last pass of a snapshot (1 at full quality): what
  // `render --session` renders to match the viewer.
  static int sharpestDivisor(const ProgressiveOptions& s);

 private:
  void loop();

  std::unique_ptr<FrameRenderer> renderer_;
  mutable std::mutex mu_;
  std::condition_variable wake_, doneCv_;
  std::optional<RenderSnapshot> pending_;
  std::optional<RenderedFrame> finished_;
  std::uint64_t submitted_ = 0;   // generation of the newest submit
  std::uint64_t sharpDone_ = 0;   // generation whose sharpest pass is done
  bool hasSubmitted_ = false;
  bool stop_ = false;
  std::atomic<bool> cancel_{false};
  bool renderingRefinement_ = false;
  std::chrono::steady_clock::time_point submittedAt_{};  // the newest submit
  double submitGapMs_ = 1e30;     // between the newest submit and the one before it
  WorkerStats stats_;
  std::thread thread_;
};

}  // namespace ll::app
