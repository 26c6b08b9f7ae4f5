// Live test over loopback: the fault server (fault_server.hpp) speaks protocol v6 and streams a
// real recording with malformed messages mixed in, restarts half-way (drops the connection and
// the listening socket, then listens again on the same port); the client must reconnect, deliver
// every good frame in order and count the bad ones. Bounded: every wait has a deadline of a few
// seconds.
#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "fault_server.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recording.hpp"
#include "support/test_data.hpp"

using namespace ll::gesture;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

std::vector<std::string> recordingMessages(const std::string& name, bool ultraleap) {
  std::ifstream in(ll::test::dataPath("leap/" + name));
  nlohmann::json doc = nlohmann::json::parse(in);
  std::vector<std::string> out;
  for (auto& f : doc["frames"]) {
    if (ultraleap) {  // what the bridge sends: no interactionBox, gestures, r/s/t
      for (const char* k : {"interactionBox", "gestures", "r", "s", "t"}) f.erase(k);
      f["devices"] = nlohmann::json::array();
    }
    out.push_back(f.dump());
  }
  return out;
}

// The bad messages a flaky service (or a bridge bug) might send.
std::vector<std::string> badMessages(const std::string& goodFrame) {
  std::string nan = goodFrame;
  auto p = nan.find("\"palmPosition\":[");
  if (p != std::string::npos) nan.insert(p + 16, "NaN,");
  nlohmann::json wrong = nlohmann::json::parse(goodFrame);
  if (!wrong["hands"].empty()) wrong["hands"][0]["palmNormal"] = "up";
  return {"{\"id\":1,\"timestamp\":", nan, wrong.dump()};
}

ll::test::FaultScript script(const std::vector<std::string>& messages) {
  ll::test::FaultScript s;
  for (const auto& m : messages) s.push_back(ll::test::FaultStep::text(m));
  return s;
}

struct Collected {
  std::mutex mu;
  std::vector<HandFrame> frames;
  std::size_t size() {
    std::lock_guard<std::mutex> lk(mu);
    return frames.size();
  }
};

template <class Pred>
bool waitFor(Pred p, std::chrono::milliseconds limit) {
  auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return p();
}

}  // namespace

TEST(LiveLoopback, StreamsSurvivesRestartAndCountsMalformed) {
  LL_REQUIRE_DATA(ll::test::dataPath("leap/gun.json"));
  auto good = recordingMessages("gun.json", false);
  auto bad = badMessages(good[10]);
  std::vector<std::string> s1(good.begin(), good.begin() + 60), s2(good.begin() + 60, good.end());
  s1.insert(s1.begin() + 5, bad.begin(), bad.end());
  s1.insert(s1.begin() + 20, R"({"event":{"type":"deviceEvent","state":{"attached":true,"id":1,"streaming":true,"type":"peripheral"}}})");
  s2.insert(s2.begin() + 30, bad.begin(), bad.end());
  auto first = script(s1);
  first.push_back(ll::test::FaultStep::restart(300));
  auto second = script(s2);  // then held open: no third connection
  ll::test::FaultServer service(R"({"serviceVersion":"2.3.1+33747","version":6})", {first, second});

  Collected got;
  LeapClientOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(service.port()) + "/v6.json";
  LeapClient client(o, [&](const HandFrame& f) {
    std::lock_guard<std::mutex> lk(got.mu);
    got.frames.push_back(f);
  });
  client.start();
  bool all = waitFor([&] { return got.size() >= good.size(); }, std::chrono::seconds(8));
  // Wait for the stats of the last messages too, then stop.
  waitFor([&] { return client.stats().malformed >= 6; }, std::chrono::seconds(2));
  client.stop();
  ASSERT_TRUE(all) << "received " << got.size() << " of " << good.size() << " frames; last error: " << client.stats().lastError;
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.frames, long(good.size()));
  EXPECT_EQ(st.malformed, 6);
  EXPECT_EQ(st.events, 1);
  EXPECT_EQ(st.connects, 2);  // the restart forced exactly one reconnection
  EXPECT_GE(st.failures, 1);
  EXPECT_EQ(st.protocolVersion, 6);
  EXPECT_EQ(st.serviceVersion, "2.3.1+33747");
  // Frames arrive complete and in order across the restart.
  for (std::size_t i = 1; i < got.frames.size(); ++i) EXPECT_GT(got.frames[i].timestampUs, got.frames[i - 1].timestampUs);
  EXPECT_EQ(got.frames.front().hands.size(), 1u);
  auto msgs = service.received();
  ASSERT_GE(msgs.size(), 2u);
  EXPECT_EQ(msgs[0], R"({"focused":true})");
  EXPECT_EQ(msgs[1], R"({"background":true})");

  // What `layerlens gesture record` writes from such a stream reads back the same.
  std::ostringstream os;
  writeJsonLinesHeader(os, o.url);
  for (const auto& f : got.frames) writeJsonLinesFrame(os, f);
  Recording back = parseRecording(os.str(), "live.jsonl");
  EXPECT_EQ(back.frames.size(), got.frames.size());
  EXPECT_EQ(back.malformed, 0);
}

TEST(LiveLoopback, UltraleapBridgeDialect) {
  LL_REQUIRE_DATA(ll::test::dataPath("leap/gun.json"));
  auto good = recordingMessages("gun.json", true);
  good.resize(40);
  ll::test::FaultServer service(R"({"version":6})", {script(good)});
  Collected got;
  LeapClientOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(service.port()) + "/v6.json";
  LeapClient client(o, [&](const HandFrame& f) {
    std::lock_guard<std::mutex> lk(got.mu);
    got.frames.push_back(f);
  });
  client.start();
  ASSERT_TRUE(waitFor([&] { return got.size() >= good.size(); }, std::chrono::seconds(5)));
  client.stop();
  EXPECT_EQ(client.stats().malformed, 0);
  EXPECT_TRUE(client.stats().serviceVersion.empty());
  EXPECT_FALSE(got.frames[0].hasInteractionBox);
}

TEST(LiveLoopback, NoServiceMeansBackoffNotACrash) {
  // Find a free port, then close it: connecting there is refused.
  asio::io_context ioc;
  tcp::acceptor a(ioc, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  unsigned short port = a.local_endpoint().port();
  a.close();
  LeapClientOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(port) + "/v6.json";
  o.backoffMinSeconds = 0.02;
  o.backoffMaxSeconds = 0.1;
  LeapClient client(o, {});
  client.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  auto t0 = std::chrono::steady_clock::now();
  client.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));  // stop is prompt
  LeapClientStats st = client.stats();
  EXPECT_EQ(st.connects, 0);
  EXPECT_GE(st.failures, 3);   // kept trying ...
  EXPECT_LE(st.failures, 25);  // ... with backoff, not in a busy loop
  EXPECT_THROW(parseWsUrl("http://x"), ll::InputError);
  EXPECT_EQ(parseWsUrl("ws://127.0.0.1:6437/v6.json").port, "6437");
}
