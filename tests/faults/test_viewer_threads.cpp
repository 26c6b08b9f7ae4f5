// The viewer core's threads together, as layerlens-viewer runs them but without a window (issue
// 19, item 4; scripts/tsan.sh runs this under ThreadSanitizer):
//   - the live hand stream: gesture::LeapClient's thread, fed by the fault-injecting service of
//     tests/gesture (a real recording with malformed messages and a service restart mixed in);
//   - this thread as the GUI loop: takeFrames -> recognizer -> controller, mouse drags that turn
//     the model, a TF edit now and then, a snapshot submitted every iteration, finished frames
//     taken, and picks on the GUI's own renderer (under the lens when it moves, as the viewer's
//     pointing finger does, and clicks at the middle of the view);
//   - the render worker's thread with the real CPU renderer (app::CpuFrameRenderer, TBB's worker
//     threads and the SIMD tiles) on a 64^3 CT phantom at 64 x 64.
// The numbers asserted are the stream's counts, the frames the worker finished and the last
// frame's picture; under TSan any race between these threads fails the run.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <tuple>

#include "../gesture/fault_server.hpp"
#include "app/controller/controller.hpp"
#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/session.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recognizer.hpp"
#include "render/cpu/isa.hpp"
#include "shell_phantom.hpp"
#include "support/test_data.hpp"
#include "transfer/transfer_function.hpp"

using namespace ll;
using Clock = std::chrono::steady_clock;

namespace {

// A CT-like head phantom in HU: air, a skin shell, a bone shell, brain inside (1 mm voxels).
std::shared_ptr<const Volume> headPhantom(int n) {
  return std::make_shared<const Volume>(test::shellVolume(n, {0.95, 0.85, 0.75}, {-1000, 40, 1200, 35}));
}

// Skin, muscle (the brain of the phantom) and bone, in HU, as ct-head has them (made here: the
// TSan build stages no presets).
TransferFunction headTf() {
  TransferFunction tf;
  tf.name = "phantom";
  tf.bands = {{"skin", {-300, -100, 20, 38, 0.9f, 0.7f, 0.6f, 0.15f}},
              {"muscle", {30, 34, 60, 100, 0.8f, 0.3f, 0.3f, 0.3f}},
              {"bone", {300, 700, 2000, 3000, 1.f, 1.f, 0.9f, 0.9f}}};
  validateTransferFunction(tf);
  return tf;
}

std::vector<std::string> recordingMessages(const std::string& name) {
  std::ifstream in(test::dataPath("leap/" + name));
  nlohmann::json doc = nlohmann::json::parse(in);
  std::vector<std::string> out;
  for (auto& f : doc["frames"]) out.push_back(f.dump());
  return out;
}

bool finite(const app::ViewState& s) {
  const auto& m = s.model;
  bool ok = std::isfinite(m.rotation.w) && std::isfinite(m.rotation.x) && std::isfinite(m.rotation.y) &&
            std::isfinite(m.rotation.z) && std::isfinite(m.translation.x) && std::isfinite(m.translation.y) &&
            std::isfinite(m.translation.z);
  for (const auto& l : s.lenses) ok = ok && std::isfinite(l.x) && std::isfinite(l.y) && std::isfinite(l.radius);
  return ok;
}

}  // namespace

TEST(ViewerThreads, HandStreamControllerAndRenderWorkerWithTheCpuRenderer) {
  LL_REQUIRE_DATA(test::dataPath("leap/gun.json"));
  // gun.json: 134 frames of a pointing right hand (131 lens events when replayed).
  const std::vector<std::string> good = recordingMessages("gun.json");
  ASSERT_EQ(good.size(), 134u);
  test::FaultScript first, second;
  first.push_back(test::FaultStep::pace(400));
  for (std::size_t i = 0; i < 60; ++i) {
    first.push_back(test::FaultStep::text(good[i]));
    if (i == 10) first.push_back(test::FaultStep::text(R"({"id":1,"timestamp":)"));  // truncated
    if (i == 20) first.push_back(test::FaultStep::text("not json"));
  }
  first.push_back(test::FaultStep::restart(200));
  second.push_back(test::FaultStep::pace(400));
  for (std::size_t i = 60; i < good.size(); ++i) second.push_back(test::FaultStep::text(good[i]));
  test::FaultServer service(R"({"serviceVersion":"2.3.1+33747","version":6})", {first, second});

  gesture::LeapClientOptions lo;
  lo.url = service.url();
  gesture::LeapClient client(lo);  // queued frames, taken by the GUI loop as the viewer does

  const auto volume = headPhantom(64);
  const Box bounds = volume->worldBounds();
  TransferFunction tf = headTf();
  const render::SimdLevel isa = render::resolveIsa(render::SimdLevel::Auto);
  app::RenderWorker worker(std::make_unique<app::CpuFrameRenderer>(volume, 2, isa, false));
  app::CpuFrameRenderer picker(volume, 1, isa, false);  // the GUI thread's own, for clicks

  app::ViewState initial;
  initial.layerCount = int(tf.bands.size());
  app::Controller controller({}, initial);
  controller.setViewport(64, 64);
  gesture::Recognizer recognizer;
  std::vector<std::uint8_t> bandVisible(tf.bands.size(), 1);
  render::RenderSettings settings;
  app::ProgressiveOptions progressive;
  progressive.coarseFactor = 2;

  std::uint64_t generation = 0, tfGeneration = 1;
  long framesTaken = 0, events = 0, lensPicks = 0, picks = 0, hits = 0, rendered = 0;
  std::optional<app::RenderedFrame> newest;  // the GUI loop's newest frame
  client.start();
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  bool mouseDown = false, streamDone = false;
  for (int it = 0; Clock::now() < deadline; ++it) {
    std::vector<gesture::GestureEvent> ev;
    for (const auto& f : client.takeFrames()) {
      ++framesTaken;
      recognizer.update(f, ev);
    }
    bool lensMoved = false;
    for (const auto& e : ev) {
      controller.apply(e);
      lensMoved = lensMoved || e.type == gesture::EventType::Lens;
    }
    events += long(ev.size());
    // The mouse turns the model while the hand moves the lens.
    if (!mouseDown) {
      controller.mouseDown(app::MouseButton::Left, 0.5, 0.5);
      mouseDown = true;
    }
    controller.mouseMove(0.5 + 0.2 * std::sin(it * 0.05), 0.5 + 0.1 * std::cos(it * 0.05));
    if (it % 40 == 39) {  // a TF edit: the render thread re-bakes
      tf.bands[0].shape.opacity = tf.bands[0].shape.opacity > 0.5f ? 0.3f : 0.6f;
      ++tfGeneration;
    }
    app::RenderSnapshot snap = app::snapshotFor(controller.state(), tf, bandVisible, settings, progressive,
                                                render::Projection::Perspective, bounds, 64, 64);
    snap.generation = ++generation;
    snap.tfGeneration = tfGeneration;
    if (lensMoved) {  // the pointing finger moves the cursor to what is under the lens
      const app::LensState& l = controller.state().lenses.at(0);
      ++lensPicks;
      (void)picker.pick(snap, l.x * 64, l.y * 64);
    }
    if (it % 25 == 0) {  // a click at the middle of the view: the model turns about its centre
      ++picks;
      hits += picker.pick(snap, 32, 32).has_value();
    }
    worker.submit(std::move(snap));
    if (auto f = worker.takeFrame()) {
      ++rendered;
      newest = std::move(f);
    }
    // The stream is over: stopped at once (the service then holds the connection open silently,
    // and the client's idle timeout would reconnect). The loop goes on until the worker has
    // rendered passes of several snapshots while new ones kept coming (passes are slow under
    // TSan: ~0.5 s each at 64 x 64).
    if (!streamDone && service.scriptsDone() == 2 && client.stats().frames == long(good.size()) &&
        framesTaken == client.stats().frames) {
      client.stop();
      streamDone = true;
    }
    if (streamDone && worker.stats().framesDone >= 8) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(4));  // a GUI frame
  }
  controller.mouseUp(app::MouseButton::Left);
  client.stop();  // (idempotent)
  ASSERT_TRUE(worker.waitIdle(60)) << "the render worker did not finish the last snapshot";
  // On a fast machine the loop itself may already have taken the last snapshot's sharpest pass.
  if (auto f = worker.takeFrame()) newest = std::move(f);
  const auto& last = newest;

  const gesture::LeapClientStats st = client.stats();
  EXPECT_EQ(st.frames, long(good.size())) << st.lastError;
  EXPECT_EQ(st.malformed, 2);
  EXPECT_EQ(st.dropped, 0);
  EXPECT_EQ(st.connects, 2);  // the restart: one reconnection
  EXPECT_EQ(framesTaken, st.frames);
  EXPECT_GE(events, 100) << "the pointing hand's lens events";
  EXPECT_GT(lensPicks, 0);
  EXPECT_GT(picks, 0);
  EXPECT_EQ(hits, picks) << "a click at the middle of the view finds the phantom's surface";
  EXPECT_TRUE(finite(controller.state()));
  EXPECT_NE(controller.state().model.rotation.w, 1.0) << "the mouse turned the model";

  const app::WorkerStats ws = worker.stats();
  EXPECT_GE(ws.framesDone, 8u);
  ASSERT_TRUE(last) << "the sharpest pass of the last snapshot";
  EXPECT_EQ(last->generation, generation);
  EXPECT_TRUE(last->sharpest);
  ASSERT_EQ(last->image.width(), 64);
  ASSERT_EQ(last->image.height(), 64);
  // The phantom fills the middle of the picture, the corners are background.
  const Rgba8 bg = last->image.at(0, 0), mid = last->image.at(32, 32);
  EXPECT_NE(std::tie(bg.r, bg.g, bg.b), std::tie(mid.r, mid.g, mid.b));
  int covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const Rgba8 p = last->image.at(x, y);
      covered += p.r != bg.r || p.g != bg.g || p.b != bg.b;
    }
  // The head's bounding sphere fills the view height (zoom 1): the head itself about a fifth.
  EXPECT_GT(covered, 64 * 64 / 8) << "the head covers a good part of the picture";
  std::printf("viewer threads: %ld hand frames, %ld events, %ld + %ld picks, %llu snapshots, %ld frames taken, %llu "
              "passes done, %llu cancelled\n",
              framesTaken, events, lensPicks, picks, (unsigned long long)generation, rendered,
              (unsigned long long)ws.framesDone, (unsigned long long)ws.passesCancelled);
}
