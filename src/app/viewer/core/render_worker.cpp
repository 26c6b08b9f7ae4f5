#include "app/viewer/core/render_worker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ll::app {

RenderWorker::RenderWorker(std::unique_ptr<FrameRenderer> renderer) : renderer_(std::move(renderer)) {
  thread_ = std::thread([this] { loop(); });
}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

int RenderWorker::sharpestDivisor(const ProgressiveOptions& s) {
  // quality 1 -> 1, 0.5 -> 2, 0.25 -> 4 (the pass ladder halves the divisor).
  float q = std::clamp(s.quality, 0.0625f, 1.f);
  int d = 1;
  while (d < 16 && 1.f / float(d * 2) >= q - 1e-4f) d *= 2;
  return d;
}

void RenderWorker::submit(RenderSnapshot snap) {
  {
    std::lock_guard lk(mu_);
    const auto now = std::chrono::steady_clock::now();
    submitGapMs_ = hasSubmitted_ ? std::chrono::duration<double, std::milli>(now - submittedAt_).count() : 1e30;
    submittedAt_ = now;
    submitted_ = snap.generation;
    hasSubmitted_ = true;
    pending_ = std::move(snap);
    if (renderingRefinement_) cancel_ = true;
  }
  wake_.notify_all();
}

std::optional<RenderedFrame> RenderWorker::takeFrame() {
  std::lock_guard lk(mu_);
  std::optional<RenderedFrame> f = std::move(finished_);
  finished_.reset();
  return f;
}

bool RenderWorker::idle() const {
  std::lock_guard lk(mu_);
  return !pending_ && (!hasSubmitted_ || sharpDone_ == submitted_);
}

bool RenderWorker::waitIdle(double timeoutSeconds) {
  std::unique_lock lk(mu_);
  return doneCv_.wait_for(lk, std::chrono::duration<double>(timeoutSeconds),
                          [this] { return !pending_ && (!hasSubmitted_ || sharpDone_ == submitted_); });
}

WorkerStats RenderWorker::stats() const {
  std::lock_guard lk(mu_);
  return stats_;
}

void RenderWorker::loop() {
  std::optional<RenderSnapshot> current;
  int divisor = 0;  // 0: nothing left to do for `current`
  std::optional<std::chrono::steady_clock::time_point> settleUntil;  // a moving view's refinement waits
  std::unique_lock lk(mu_);
  for (;;) {
    wake_.wait(lk, [&] { return stop_ || pending_ || divisor > 0; });
    if (stop_) return;
    if (!pending_ && settleUntil) {
      wake_.wait_until(lk, *settleUntil, [&] { return stop_ || pending_.has_value(); });
      if (stop_) return;
    }
    settleUntil.reset();
    bool refinement = true;
    if (pending_) {
      current = std::move(pending_);
      pending_.reset();
      const int sharp = sharpestDivisor(current->progressive);
      divisor = current->progressive.enabled ? std::max(sharp, current->progressive.coarseFactor) : sharp;
      refinement = false;
    }
    const int sharp = sharpestDivisor(current->progressive);
    renderingRefinement_ = refinement;
    cancel_ = false;
    lk.unlock();

    RenderedFrame frame;
    frame.generation = current->generation;
    frame.divisor = divisor;
    frame.sharpest = divisor <= sharp;
    // Only the first (coarse) pass of a moving view also takes the longer step.
    const float stepScale = (!refinement && !frame.sharpest) ? current->progressive.coarseStepScale : 1.f;
    bool ok = renderer_->render(*current, divisor, stepScale, cancel_, frame.image, frame.stats);

    lk.lock();
    renderingRefinement_ = false;
    stats_.busyMs += frame.stats.ms;
    if (!ok) {
      ++stats_.passesCancelled;
      divisor = 0;  // a newer snapshot is pending; it starts its own ladder
      continue;
    }
    ++stats_.framesDone;
    stats_.lastMs = frame.stats.ms;
    stats_.lastDivisor = divisor;
    if (frame.stats.ms > 0 && frame.stats.samples > 0)
      stats_.samplesPerSecond = double(frame.stats.samples) / (frame.stats.ms * 1e-3);
    if (frame.sharpest) {
      stats_.lastSharpMs = frame.stats.ms;
      sharpDone_ = frame.generation;
      divisor = 0;
    } else {
      divisor = std::max(sharp, divisor / 2);
      const double settle = double(current->progressive.settleMs);
      if (!refinement && settle > 0 && submitGapMs_ < settle)
        settleUntil = submittedAt_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                         std::chrono::duration<double, std::milli>(settle));
    }
    finished_ = std::move(frame);
    doneCv_.notify_all();
  }
}

}  // namespace ll::app
