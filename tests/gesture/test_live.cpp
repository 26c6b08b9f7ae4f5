// Live test over loopback: a local WebSocket server (Boost.Beast, 127.0.0.1, ephemeral port)
// speaks protocol v6 and streams a real recording with malformed messages mixed in, restarts
// half-way (closes the connection and the listening socket, then listens again on the same
// port); the client must reconnect, deliver every good frame in order and count the bad ones.
// Bounded: every wait has a deadline of a few seconds.
#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <optional>
#include <thread>
#include <atomic>

#include "core/error.hpp"

#include "gesture/leap_client.hpp"
#include "gesture/recording.hpp"
#include "support/test_data.hpp"

using namespace ll::gesture;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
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

class FakeService {
 public:
  // Streams `sessions[i]` on the i-th connection; between sessions the listener is closed for
  // `downtime` (the service restarting).
  FakeService(std::string version, std::vector<std::vector<std::string>> sessions, std::chrono::milliseconds downtime)
      : version_(std::move(version)), sessions_(std::move(sessions)), downtime_(downtime) {
    listen(0);
    port_ = acceptor_->local_endpoint().port();
    thread_ = std::thread([this] { run(); });
  }
  ~FakeService() {
    stop_ = true;
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (acceptor_) {
        beast::error_code ec;
        acceptor_->close(ec);
      }
    }
    if (thread_.joinable()) thread_.join();
  }
  unsigned short port() const { return port_; }
  std::vector<std::string> received() {
    std::lock_guard<std::mutex> lk(mu_);
    return received_;
  }

 private:
  void listen(unsigned short port) {
    std::lock_guard<std::mutex> lk(mu_);
    acceptor_.emplace(ioc_);
    tcp::endpoint ep(asio::ip::make_address("127.0.0.1"), port);
    acceptor_->open(ep.protocol());
    acceptor_->set_option(asio::socket_base::reuse_address(true));
    acceptor_->bind(ep);
    acceptor_->listen();
  }
  void run() {
    for (std::size_t s = 0; s < sessions_.size() && !stop_; ++s) {
      try {
        tcp::socket sock(ioc_);
        acceptor_->accept(sock);
        websocket::stream<tcp::socket> ws(std::move(sock));
        ws.accept();
        ws.text(true);
        ws.write(asio::buffer(version_));
        for (int i = 0; i < 2; ++i) {  // {"focused":true} and {"background":true}
          beast::flat_buffer b;
          ws.read(b);
          std::lock_guard<std::mutex> lk(mu_);
          received_.push_back(beast::buffers_to_string(b.data()));
        }
        for (const auto& m : sessions_[s]) ws.write(asio::buffer(m));
        ws.close(websocket::close_code::going_away);
      } catch (const std::exception&) {
        if (stop_) return;
      }
      if (s + 1 < sessions_.size()) {
        {
          std::lock_guard<std::mutex> lk(mu_);
          acceptor_->close();
        }
        std::this_thread::sleep_for(downtime_);
        listen(port_);
      }
    }
  }
  asio::io_context ioc_;
  std::optional<tcp::acceptor> acceptor_;
  std::string version_;
  std::vector<std::vector<std::string>> sessions_;
  std::chrono::milliseconds downtime_;
  unsigned short port_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::vector<std::string> received_;
};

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
  FakeService service(R"({"serviceVersion":"2.3.1+33747","version":6})", {s1, s2}, std::chrono::milliseconds(300));

  Collected got;
  LeapClientOptions o;
  o.url = "ws://127.0.0.1:" + std::to_string(service.port()) + "/v6.json";
  o.backoffMinSeconds = 0.05;
  o.backoffMaxSeconds = 0.2;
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
  FakeService service(R"({"version":6})", {good}, std::chrono::milliseconds(0));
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
