// The render thread: progressive ladder, snapshots replacing each other, cancellation, idle.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "app/viewer/core/render_worker.hpp"

namespace ll::app {
namespace {

struct Call {
  std::uint64_t generation;
  int divisor;
  float stepScale;
  bool completed;
};

// Fills the image with the generation number; records each call; optionally slow.
class FakeRenderer : public FrameRenderer {
 public:
  explicit FakeRenderer(int msPerPass, std::vector<Call>* log, std::mutex* mu) : ms_(msPerPass), log_(log), mu_(mu) {}
  bool render(const RenderSnapshot& snap, int divisor, float stepScale, const std::atomic<bool>& cancel, Image& out,
              FrameStats& stats) override {
    out = Image(snap.camera.width / divisor, snap.camera.height / divisor,
                Rgba8{std::uint8_t(snap.generation), std::uint8_t(divisor), 0, 255});
    bool ok = true;
    for (int i = 0; i < ms_; ++i) {
      if (cancel) {
        ok = false;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    stats.ms = ms_;
    stats.samples = std::uint64_t(out.pixelCount()) * 10;
    std::lock_guard lk(*mu_);
    log_->push_back({snap.generation, divisor, stepScale, ok});
    return ok;
  }
  std::string name() const override { return "fake"; }

 private:
  int ms_;
  std::vector<Call>* log_;
  std::mutex* mu_;
};

RenderSnapshot snapshot(std::uint64_t gen, int coarse = 4, bool progressive = true) {
  RenderSnapshot s;
  s.generation = gen;
  s.camera.width = 64;
  s.camera.height = 32;
  s.progressive.enabled = progressive;
  s.progressive.coarseFactor = coarse;
  s.progressive.coarseStepScale = 2.f;
  return s;
}

// A view that keeps moving (each snapshot closer to the one before than settleMs) gets coarse
// passes only: no refinement is started for the cursor's next frame to cancel. Once it rests,
// the last snapshot refines to the sharp pass.
TEST(RenderWorker, AMovingViewStaysCoarseUntilItRests) {
  std::vector<Call> log;
  std::mutex mu;
  RenderWorker w(std::make_unique<FakeRenderer>(0, &log, &mu));
  for (std::uint64_t gen = 1; gen <= 5; ++gen) {
    RenderSnapshot s = snapshot(gen, 4);
    s.progressive.settleMs = 400;
    w.submit(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(w.waitIdle(10));
  std::lock_guard lk(mu);
  ASSERT_FALSE(log.empty());
  for (const Call& c : log) {
    EXPECT_TRUE(c.completed);
    if (c.generation >= 2 && c.generation < 5) {
      EXPECT_EQ(c.divisor, 4) << "generation " << c.generation;
    }
  }
  EXPECT_EQ(log.back().generation, 5u);
  EXPECT_EQ(log.back().divisor, 1);
  EXPECT_EQ(w.stats().passesCancelled, 0u);
}

TEST(RenderWorker, ProgressiveLadderEndsSharp) {
  std::vector<Call> log;
  std::mutex mu;
  RenderWorker w(std::make_unique<FakeRenderer>(0, &log, &mu));
  EXPECT_TRUE(w.idle());
  w.submit(snapshot(1, 4));
  ASSERT_TRUE(w.waitIdle(10));
  std::lock_guard lk(mu);
  ASSERT_EQ(log.size(), 3u);  // 1/4 (coarse step), 1/2, 1/1
  EXPECT_EQ(log[0].divisor, 4);
  EXPECT_FLOAT_EQ(log[0].stepScale, 2.f);
  EXPECT_EQ(log[1].divisor, 2);
  EXPECT_FLOAT_EQ(log[1].stepScale, 1.f);
  EXPECT_EQ(log[2].divisor, 1);
  auto f = w.takeFrame();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->sharpest);
  EXPECT_EQ(f->image.width(), 64);
  EXPECT_EQ(f->image.height(), 32);
  EXPECT_EQ(f->image.at(0, 0).r, 1);
  EXPECT_FALSE(w.takeFrame());  // taken once
  EXPECT_EQ(w.stats().framesDone, 3u);
}

TEST(RenderWorker, NotProgressiveIsOnePass) {
  std::vector<Call> log;
  std::mutex mu;
  RenderWorker w(std::make_unique<FakeRenderer>(0, &log, &mu));
  auto s = snapshot(7, 4, false);
  s.progressive.quality = 0.5f;  // sharpest pass at half resolution
  w.submit(s);
  ASSERT_TRUE(w.waitIdle(10));
  std::lock_guard lk(mu);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].divisor, 2);
  EXPECT_FLOAT_EQ(log[0].stepScale, 1.f);
}

TEST(RenderWorker, NewSnapshotCancelsRefinementNotCoarse) {
  std::vector<Call> log;
  std::mutex mu;
  RenderWorker w(std::make_unique<FakeRenderer>(200, &log, &mu));
  w.submit(snapshot(1, 2));
  // Let the coarse pass (200 ms) start, then replace the snapshot while it runs: the coarse
  // pass must complete; then generation 2 runs its own ladder and generation 1 never refines.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  w.submit(snapshot(2, 2));
  ASSERT_TRUE(w.waitIdle(20));
  std::lock_guard lk(mu);
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log[0].generation, 1u);
  EXPECT_EQ(log[0].divisor, 2);
  EXPECT_TRUE(log[0].completed);
  for (std::size_t i = 1; i < log.size(); ++i) EXPECT_EQ(log[i].generation, 2u) << i;
  EXPECT_EQ(log.back().divisor, 1);
  EXPECT_TRUE(log.back().completed);
  auto f = w.takeFrame();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->generation, 2u);
}

TEST(RenderWorker, RefinementIsCancelledBySubmit) {
  std::vector<Call> log;
  std::mutex mu;
  RenderWorker w(std::make_unique<FakeRenderer>(300, &log, &mu));
  w.submit(snapshot(1, 2));
  // Wait until the coarse pass is logged: the refinement (300 ms) starts right after it.
  for (int i = 0; i < 5000; ++i) {
    {
      std::lock_guard lk(mu);
      if (!log.empty()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  w.submit(snapshot(2, 2));
  ASSERT_TRUE(w.waitIdle(20));
  std::lock_guard lk(mu);
  ASSERT_GE(log.size(), 4u);
  EXPECT_EQ(log[1].generation, 1u);
  EXPECT_EQ(log[1].divisor, 1);
  EXPECT_FALSE(log[1].completed);  // cancelled
  EXPECT_EQ(w.stats().passesCancelled, 1u);
}

TEST(RenderWorker, GuiNeverBlocksOnARender) {
  std::vector<Call> log;
  std::mutex mu;
  RenderWorker w(std::make_unique<FakeRenderer>(300, &log, &mu));
  w.submit(snapshot(1, 1, false));
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 100; ++i) {
    (void)w.takeFrame();
    (void)w.idle();
    (void)w.stats();
  }
  w.submit(snapshot(2, 1, false));
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 50.0);  // a pass takes 300 ms
}

}  // namespace
}  // namespace ll::app
