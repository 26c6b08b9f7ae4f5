// The Leap client against a misbehaving service (fault_server.hpp, loopback): restarts, stalls,
// closes without a close frame, garbage of every kind, a 16 MB message, time going back, NaN
// and huge coordinates, a hand that vanishes and comes back with a new id, a 1,000 frames/s
// flood. Every test asserts the client's counts; every wait has a deadline of a few seconds.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "app/controller/controller.hpp"
#include "fault_server.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recognizer.hpp"

using namespace ll::gesture;
using ll::test::FaultScript;
using ll::test::FaultServer;
using ll::test::FaultStep;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

namespace {

const char* kVersion = R"({"serviceVersion":"2.3.1+33747","version":6})";

// An open left hand (five fingers extended, palm down, fingers forward) at `palm` (mm).
json openLeftHand(int id, ll::Vec3 palm, ll::Vec3 normal = {0, -1, 0}) {
  return {{"id", id},
          {"type", "left"},
          {"palmPosition", {palm.x, palm.y, palm.z}},
          {"palmNormal", {normal.x, normal.y, normal.z}},
          {"direction", {0, 0, -1}},
          {"grabStrength", 0.0},
          {"pinchStrength", 0.0},
          {"confidence", 1.0}};
}

json fingersOf(const json& hand) {
  json out = json::array();
  const int id = hand["id"].get<int>();
  for (int k = 0; k < 5; ++k) {
    json tip = hand["palmPosition"];
    tip[0] = tip[0].get<double>() + 20.0 * (k - 2);
    tip[2] = tip[2].get<double>() - 70.0;
    out.push_back({{"id", id * 10 + k},
                   {"handId", id},
                   {"type", k},
                   {"tipPosition", tip},
                   {"direction", {0, 0, -1}},
                   {"extended", true}});
  }
  return out;
}

// A v6 frame message; `hands` empty: no hand in view.
std::string frame(std::int64_t id, std::int64_t timestampUs, const std::vector<json>& hands = {}) {
  json f = {{"id", id},
            {"timestamp", timestampUs},
            {"currentFrameRate", 100.0},
            {"hands", json::array()},
            {"pointables", json::array()}};
  for (const json& h : hands) {
    f["hands"].push_back(h);
    for (const json& p : fingersOf(h)) f["pointables"].push_back(p);
  }
  return f.dump();
}

// n frames with one open hand, 10 ms apart from t0.
void appendFrames(FaultScript& s, int n, std::int64_t firstId, std::int64_t t0Us) {
  for (int i = 0; i < n; ++i)
    s.push_back(FaultStep::text(frame(firstId + i, t0Us + i * 10000, {openLeftHand(1, {0, 200, 0})})));
}

template <class Pred>
bool waitFor(Pred p, std::chrono::milliseconds limit) {
  auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return p();
}

LeapClientOptions optionsFor(const FaultServer& s) {
  LeapClientOptions o;  // the shipped defaults: they are what is being tested
  o.url = s.url();
  return o;
}

struct Arrivals {
  std::mutex mu;
  std::vector<HandFrame> frames;
  std::vector<Clock::time_point> at;
  std::size_t size() {
    std::lock_guard lk(mu);
    return frames.size();
  }
};

}  // namespace

// The issue's case: the service drops the connection without a close frame and is gone for
// 1.5 s; the client must be streaming again within 1 s of the service coming back. The restarted
// service starts a new clock (earlier timestamps): frames after a reconnect are not "out of order".
TEST(LeapFaults, RestartAfterAbruptCloseStreamsAgainWithinOneSecond) {
  FaultScript first{FaultStep::pace(100)}, second{FaultStep::pace(100)};
  appendFrames(first, 30, 1000, 50'000'000);
  first.push_back(FaultStep::restart(1500));
  appendFrames(second, 50, 1, 1'000'000);
  FaultServer server(kVersion, {first, second});
  Arrivals got;
  LeapClient client(optionsFor(server), [&](const HandFrame& f) {
    std::lock_guard lk(got.mu);
    got.frames.push_back(f);
    got.at.push_back(Clock::now());
  });
  client.start();
  std::set<StreamState> seen;
  bool all = waitFor(
      [&] {
        seen.insert(client.state());
        return got.size() >= 80;
      },
      std::chrono::seconds(8));
  client.stop();
  ASSERT_TRUE(all) << got.size() << " frames; " << client.stats().lastError;
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.connects, 2);
  EXPECT_EQ(st.reconnects, 1);
  EXPECT_GE(st.failures, 2);               // the lost connection and at least one refused attempt while down
  EXPECT_LE(st.failures, 1 + 1.5 / 0.05);  // backoff, not a busy loop
  EXPECT_EQ(st.frames, 80);
  EXPECT_EQ(st.rejected, 0);
  EXPECT_TRUE(seen.count(StreamState::Reconnecting));
  EXPECT_EQ(client.state(), StreamState::Idle);
  auto listening = server.listening();
  ASSERT_EQ(listening.size(), 2u);
  std::lock_guard lk(got.mu);
  const double resumed = std::chrono::duration<double>(got.at[30] - listening[1]).count();
  std::printf("streaming again %.3f s after the service came back\n", resumed);
  EXPECT_LT(resumed, 1.0);
  EXPECT_EQ(got.frames[30].timestampUs, 1'000'000);
}

// Closing with and without a close frame, twice in a row: a reconnect each time, nothing lost.
TEST(LeapFaults, CloseWithAndWithoutCloseFrame) {
  FaultScript a, b, c;
  appendFrames(a, 10, 1, 1'000'000);
  a.push_back(FaultStep::closeAbrupt());
  appendFrames(b, 10, 11, 2'000'000);
  b.push_back(FaultStep::closeClean());
  appendFrames(c, 10, 21, 3'000'000);
  FaultServer server(kVersion, {a, b, c});
  LeapClient client(optionsFor(server));
  client.start();
  ASSERT_TRUE(waitFor([&] { return client.stats().frames >= 30; }, std::chrono::seconds(5)))
      << client.stats().lastError;
  auto frames = client.takeFrames();
  client.stop();
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.connects, 3);
  EXPECT_EQ(st.reconnects, 2);
  EXPECT_EQ(st.frames, 30);
  EXPECT_EQ(st.dropped, 0);
  ASSERT_EQ(frames.size(), 30u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].id, std::int64_t(i + 1));
}

// Garbage of every kind on one connection: each message rejected whole and counted by kind; the
// connection stays up and the good frames around them all arrive, in order.
TEST(LeapFaults, GarbageIsRejectedByKindAndTheConnectionStays) {
  FaultScript s;
  appendFrames(s, 5, 1, 1'000'000);
  std::string good = frame(99, 2'000'000, {openLeftHand(1, {0, 200, 0})});
  std::string nan = good;
  nan.replace(nan.find("\"palmPosition\":[") + 16, 1, "NaN");
  s.push_back(FaultStep::text(good.substr(0, good.size() / 2)));                          // truncated
  s.push_back(FaultStep::text("not json at all"));                                        // not JSON
  s.push_back(FaultStep::text(nan));                                                      // NaN literal
  s.push_back(FaultStep::binary(std::string(4096, '\x7f')));                              // binary message
  s.push_back(FaultStep::text(std::string(16u << 20, ' ') + good));                       // a 16 MB message
  s.push_back(FaultStep::text(frame(100, 1'100'000, {openLeftHand(1, {1e7, 200, 0})})));  // 10 km away
  s.push_back(FaultStep::text(frame(101, 1'010'000, {openLeftHand(1, {0, 200, 0})})));    // time goes back
  s.push_back(FaultStep::text(
      frame(102, 1'040'000, {openLeftHand(1, {0, 200, 0})})));  // same time as the last good one
  appendFrames(s, 5, 6, 1'050'000);
  FaultServer server(kVersion, {s});
  LeapClient client(optionsFor(server));
  client.start();
  ASSERT_TRUE(waitFor([&] { return client.stats().messages >= 19; }, std::chrono::seconds(10)))
      << client.stats().lastError;
  auto frames = client.takeFrames();
  client.stop();
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.messages, 19);  // 18 after the version message
  EXPECT_EQ(st.malformed, 3);
  EXPECT_EQ(st.binary, 1);
  EXPECT_EQ(st.oversized, 1);
  EXPECT_EQ(st.implausible, 1);
  EXPECT_EQ(st.outOfOrder, 2);
  EXPECT_EQ(st.rejected, 8);
  EXPECT_EQ(st.frames, 10);
  EXPECT_EQ(st.connects, 1);
  EXPECT_EQ(st.reconnects, 0);
  EXPECT_EQ(st.failures, 0);
  ASSERT_EQ(frames.size(), 10u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].id, std::int64_t(i + 1));
}

// A service whose clock jumps back for good (not one stray frame) is followed after
// resyncAfter frames instead of being rejected for ever.
TEST(LeapFaults, ClockThatGoesBackForGoodIsFollowed) {
  FaultScript s;
  appendFrames(s, 5, 1, 9'000'000);
  appendFrames(s, 40, 6, 1'000'000);
  FaultServer server(kVersion, {s});
  LeapClientOptions o = optionsFor(server);
  o.resyncAfter = 10;
  LeapClient client(o);
  client.start();
  ASSERT_TRUE(waitFor([&] { return client.stats().messages >= 46; }, std::chrono::seconds(5)));
  client.stop();
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.outOfOrder, 9);
  EXPECT_EQ(st.resyncs, 1);
  EXPECT_EQ(st.frames, 5 + 31);
}

// A stall of 1.2 s (less than the idle timeout): the state says Stalled meanwhile, the stream
// resumes on the same connection, and the UI-side calls never wait for the network.
TEST(LeapFaults, StallIsReportedAndTheUiThreadNeverBlocks) {
  FaultScript s{FaultStep::pace(100)};
  appendFrames(s, 20, 1, 1'000'000);
  s.push_back(FaultStep::pause(1200));
  appendFrames(s, 20, 21, 3'000'000);
  FaultServer server(kVersion, {s});
  LeapClient client(optionsFor(server));
  client.start();
  std::set<StreamState> seen;
  std::vector<HandFrame> frames;
  double slowestCall = 0;
  bool all = waitFor(
      [&] {
        auto t0 = Clock::now();
        seen.insert(client.state());
        for (auto& f : client.takeFrames()) frames.push_back(std::move(f));
        (void)client.stats();
        slowestCall = std::max(slowestCall, std::chrono::duration<double>(Clock::now() - t0).count());
        return frames.size() >= 40;
      },
      std::chrono::seconds(6));
  client.stop();
  ASSERT_TRUE(all) << frames.size();
  LeapClientStats st = client.stats();
  EXPECT_TRUE(seen.count(StreamState::Stalled));
  EXPECT_TRUE(seen.count(StreamState::Connected));
  EXPECT_EQ(st.connects, 1);
  EXPECT_EQ(st.reconnects, 0);
  EXPECT_EQ(st.frames, 40);
  // A blocking call would have waited through the 1.2 s stall; this bound is far from both.
  EXPECT_LT(slowestCall, 0.25);
}

// A connection that goes silent for longer than the idle timeout is dropped and made again.
TEST(LeapFaults, SilentConnectionIsDroppedAfterTheIdleTimeout) {
  FaultScript a, b;
  appendFrames(a, 10, 1, 1'000'000);
  a.push_back(FaultStep::pause(4000));
  appendFrames(b, 10, 11, 2'000'000);
  FaultServer server(kVersion, {a, b});
  LeapClientOptions o = optionsFor(server);
  o.idleTimeoutSeconds = 0.6;
  LeapClient client(o);
  client.start();
  ASSERT_TRUE(waitFor([&] { return client.stats().frames >= 20; }, std::chrono::seconds(3)))
      << client.stats().lastError;
  client.stop();
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.connects, 2);
  EXPECT_EQ(st.reconnects, 1);
  EXPECT_GE(st.failures, 1);
  EXPECT_EQ(server.connections(), 2);
}

// 1,000 frames/s into a consumer that does not keep up: the queue holds queueCapacity frames
// (the newest), the rest are dropped and counted.
TEST(LeapFaults, FloodIsBoundedAndDropsAreCounted) {
  FaultScript s{FaultStep::pace(1000)};
  for (int i = 0; i < 1000; ++i) s.push_back(FaultStep::text(frame(i + 1, 1'000'000 + i * 1000)));
  FaultServer server(kVersion, {s});
  LeapClientOptions o = optionsFor(server);
  o.queueCapacity = 64;
  LeapClient client(o);
  client.start();
  auto t0 = Clock::now();
  ASSERT_TRUE(waitFor([&] { return client.stats().frames >= 1000; }, std::chrono::seconds(8)));
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  auto frames = client.takeFrames();
  client.stop();
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.frames, 1000);
  EXPECT_EQ(st.dropped, 1000 - 64);
  EXPECT_EQ(st.rejected, 0);
  ASSERT_EQ(frames.size(), 64u);
  EXPECT_EQ(frames.front().id, 1000 - 63);
  EXPECT_EQ(frames.back().id, 1000);
  EXPECT_GT(seconds, 0.8);  // it was paced as a flood, not sent in one burst
}

// The stream as the viewer uses it (client -> recognizer -> controller): a left hand turning
// and moving the head vanishes, comes back 200 mm away with a new id; in between the service
// sends NaN, a hand 10 km away, a frame from the past, a palm that jumps 150 mm for one frame and
// a palm flipped over for one frame. The view never holds a NaN, no frame changes the model pose
// by more than the controller's bounds, and the new hand takes over without a jump.
TEST(LeapFaults, ViewStateNeverJumps) {
  FaultScript s;
  std::int64_t id = 1, t = 1'000'000;
  auto add = [&](const std::vector<json>& hands) {
    s.push_back(FaultStep::text(frame(id++, t += 10000, hands)));
  };
  for (int i = 0; i < 40; ++i) add({openLeftHand(7, {i * 1.0, 200, 0})});  // moves right 100 mm/s
  add({openLeftHand(7, {190, 200, 0})});                                   // jumps 150 mm for one frame
  add({openLeftHand(7, {41, 200, 0})});
  add({openLeftHand(7, {42, 200, 0}, {0, 1, 0})});  // palm flipped over
  add({openLeftHand(7, {43, 200, 0})});
  std::string nan = frame(id++, t += 10000, {openLeftHand(7, {44, 200, 0})});
  nan.replace(nan.find("\"palmPosition\":[") + 16, 1, "NaN");
  s.push_back(FaultStep::text(nan));
  s.push_back(FaultStep::text(frame(id++, t += 10000, {openLeftHand(7, {1e9, 200, 0})})));
  s.push_back(FaultStep::text(frame(id++, t - 500000, {openLeftHand(7, {45, 200, 0})})));
  for (int i = 0; i < 10; ++i) add({});                                          // the hand leaves
  for (int i = 0; i < 40; ++i) add({openLeftHand(8, {245 + i * 1.0, 200, 0})});  // a new id, 200 mm away
  const int total = int(s.size());
  FaultServer server(kVersion, {s});
  LeapClient client(optionsFor(server));
  client.start();
  Recognizer rec;
  ll::app::Controller ctl;
  const ll::app::ControllerParams bounds;
  int events = 0, modelEvents = 0;
  double maxAngleDeg = 0, maxMoveMm = 0;
  std::vector<ll::Vec3> translationAfterFrame;
  auto consume = [&] {
    for (const HandFrame& f : client.takeFrames()) {
      std::vector<GestureEvent> ev;
      rec.update(f, ev);
      for (const auto& e : ev) {
        const ll::app::ModelPose before = ctl.state().model;
        ctl.apply(e);
        const ll::app::ModelPose& after = ctl.state().model;
        ++events;
        if (e.type == EventType::Model) ++modelEvents;
        const ll::Vec3 d = after.translation - before.translation;
        const double ang = (after.rotation * before.rotation.conjugate()).angle() * 180 / M_PI;
        ASSERT_TRUE(std::isfinite(ang) && std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z));
        maxAngleDeg = std::max(maxAngleDeg, ang);
        maxMoveMm = std::max(maxMoveMm, ll::length(d));
      }
      translationAfterFrame.push_back(ctl.state().model.translation);
    }
  };
  bool all = waitFor(
      [&] {
        consume();
        return client.stats().messages >= total + 1;
      },
      std::chrono::seconds(5));
  consume();
  client.stop();
  ASSERT_TRUE(all);
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.malformed, 1);
  EXPECT_EQ(st.implausible, 1);
  EXPECT_EQ(st.outOfOrder, 1);
  EXPECT_EQ(st.frames, total - 3);
  ASSERT_EQ(translationAfterFrame.size(), std::size_t(total - 3));
  EXPECT_GT(modelEvents, 20);
  EXPECT_LE(maxAngleDeg, bounds.maxRotationPerEventDeg + 1e-6);
  EXPECT_LE(maxMoveMm, bounds.maxTranslationPerEventMm + 1e-6);
  EXPECT_GE(ctl.counters().clamped, 1);  // the 150 mm jump or the flipped palm hit a bound
  // The new hand (frames 54..) takes over where the model was: no 200 mm jump when it appears.
  const ll::Vec3 beforeGap = translationAfterFrame[43], afterReturn = translationAfterFrame[56];
  EXPECT_LT(ll::length(afterReturn - beforeGap), 5.0);
}
