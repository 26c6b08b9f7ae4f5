#include "gesture/leap_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "gesture/frame_json.hpp"

namespace ll::gesture {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Bytes read per step: an oversized message is discarded piece by piece, never held whole.
constexpr std::size_t kReadChunk = 64 * 1024;
// Beyond this the message is not even skipped: Beast fails the read and the client reconnects
// (a message this long is a broken service, not a frame).
constexpr std::uint64_t kHardMessageLimit = std::uint64_t(64) << 20;

}  // namespace

const char* streamStateName(StreamState s) {
  switch (s) {
    case StreamState::Idle: return "idle";
    case StreamState::Connecting: return "connecting";
    case StreamState::Connected: return "connected";
    case StreamState::Stalled: return "stalled";
    case StreamState::Reconnecting: return "reconnecting";
  }
  return "?";
}

WsUrl parseWsUrl(const std::string& url) {
  const std::string scheme = "ws://";
  if (url.rfind(scheme, 0) != 0) throw InputError(url, "url", "expected ws://host:port/path");
  std::string rest = url.substr(scheme.size());
  std::size_t slash = rest.find('/');
  std::string hostPort = rest.substr(0, slash);
  WsUrl u;
  u.path = slash == std::string::npos ? "/" : rest.substr(slash);
  std::size_t colon = hostPort.rfind(':');
  if (colon == std::string::npos) {
    u.host = hostPort;
    u.port = "80";
  } else {
    u.host = hostPort.substr(0, colon);
    u.port = hostPort.substr(colon + 1);
  }
  if (u.host.empty() || u.port.empty() || u.port.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(url, "url", "expected ws://host:port/path");
  return u;
}

std::string implausibleFrameReason(const HandFrame& f, double maxAbsMm) {
  auto bad = [&](const Vec3& v) {
    return !(std::fabs(v.x) <= maxAbsMm && std::fabs(v.y) <= maxAbsMm && std::fabs(v.z) <= maxAbsMm);
  };
  const std::string limit = " beyond " + std::to_string(int(maxAbsMm)) + " mm";
  if (f.hasInteractionBox && (bad(f.interactionBox.center) || bad(f.interactionBox.size)))
    return "interactionBox:" + limit;
  for (std::size_t i = 0; i < f.hands.size(); ++i) {
    const Hand& h = f.hands[i];
    if (bad(h.palmPosition)) return "hands[" + std::to_string(i) + "].palmPosition:" + limit;
    for (const Finger& g : h.fingers)
      if (bad(g.tipPosition)) return "pointable " + std::to_string(g.id) + " tipPosition:" + limit;
  }
  return {};
}

// One connection attempt and its read loop, as a chain of asynchronous operations on the
// client thread's io_context (async, so that stop() and the timeouts can interrupt it).
struct LeapClient::Impl {
  asio::io_context ioc;
  std::optional<websocket::stream<beast::tcp_stream>> ws;
  tcp::resolver resolver{ioc};
  beast::flat_buffer buffer;
  std::string focus, bg;
  bool skipping = false;  // the message being read is oversized: its pieces are discarded
  // Time order, per connection (a restarted service starts a new clock).
  bool haveTimestamp = false;
  std::int64_t lastTimestampUs = 0;
  int backInARow = 0;
};

LeapClient::LeapClient(LeapClientOptions opts, FrameCallback onFrame)
    : opts_(std::move(opts)), url_(parseWsUrl(opts_.url)), onFrame_(std::move(onFrame)), impl_(std::make_unique<Impl>()) {}

LeapClient::~LeapClient() { stop(); }

void LeapClient::start() {
  if (thread_.joinable()) return;
  stopping_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void LeapClient::stop() {
  {
    // Under the lock: the backoff wait checks stopping_ under it, so the wake-up is not lost.
    std::lock_guard<std::mutex> lk(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  asio::post(impl_->ioc, [this] {
    if (!stopping_) return;  // left over from an earlier stop(), run after a new start()
    if (impl_->ws) beast::get_lowest_layer(*impl_->ws).close();
    impl_->resolver.cancel();
  });
  if (thread_.joinable()) thread_.join();
  running_ = false;
}

LeapClientStats LeapClient::stats() const {
  std::lock_guard<std::mutex> lk(mu_);
  return stats_;
}

std::vector<HandFrame> LeapClient::takeFrames() {
  std::vector<HandFrame> out;
  std::lock_guard<std::mutex> lk(mu_);
  out.reserve(queue_.size());
  for (auto& f : queue_) out.push_back(std::move(f));
  queue_.clear();
  return out;
}

StreamState LeapClient::state() const {
  if (!running_) return StreamState::Idle;
  if (connected_) {
    const double quiet = double(nowNs() - lastMessageNs_.load()) * 1e-9;
    return quiet > opts_.stallSeconds ? StreamState::Stalled : StreamState::Connected;
  }
  return everConnected_ ? StreamState::Reconnecting : StreamState::Connecting;
}

// Called with mu_ held (no callback): counts the frame and queues it.
void LeapClient::enqueue(HandFrame&& f) {
  ++stats_.frames;
  if (opts_.queueCapacity == 0) {
    ++stats_.dropped;
    return;
  }
  while (queue_.size() >= opts_.queueCapacity) {
    // The newest frames matter for a live view: the oldest go.
    queue_.pop_front();
    ++stats_.dropped;
  }
  queue_.push_back(std::move(f));
}

void LeapClient::run() {
  using namespace std::chrono;
  double backoff = opts_.backoffMinSeconds;
  auto toDur = [](double s) { return duration_cast<steady_clock::duration>(duration<double>(s)); };
  while (!stopping_) {
    Impl& im = *impl_;
    im.ioc.restart();
    im.ws.emplace(im.ioc);
    im.buffer.clear();
    im.skipping = false;
    im.haveTimestamp = false;
    im.backInARow = 0;
    bool handshaken = false;
    // Every failure ends the attempt at once: Beast's idle timer would otherwise keep run()
    // busy until it fires (up to idleTimeoutSeconds after the service went away).
    auto fail = [&](const std::string& what, beast::error_code ec) {
      {
        std::lock_guard<std::mutex> lk(mu_);
        ++stats_.failures;
        stats_.lastError = what + ": " + ec.message();
      }
      im.ioc.stop();
    };
    // One complete message: classify, count, deliver. Runs on the client thread.
    auto onMessage = [&](bool text, bool oversized, const std::string& msg) {
      HandFrame f;
      MessageInfo info;
      if (text && !oversized) info = parseMessage(msg, f);
      std::string implausible;
      if (text && !oversized && info.kind == MessageKind::Frame)
        implausible = implausibleFrameReason(f, opts_.maxCoordinateMm);
      bool deliver = false;
      {
        std::lock_guard<std::mutex> lk(mu_);
        ++stats_.messages;
        auto reject = [&](long& counter, const std::string& why) {
          ++counter;
          ++stats_.rejected;
          stats_.lastError = why;
        };
        if (!text) {
          reject(stats_.binary, "binary message (" + std::to_string(msg.size()) + " bytes)");
        } else if (oversized) {
          reject(stats_.oversized, "message longer than " + std::to_string(opts_.maxMessageBytes) + " bytes");
        } else {
          switch (info.kind) {
            case MessageKind::Frame:
              if (!implausible.empty()) {
                reject(stats_.implausible, "implausible frame: " + implausible);
              } else if (im.haveTimestamp && f.timestampUs <= im.lastTimestampUs &&
                         ++im.backInARow < opts_.resyncAfter) {
                reject(stats_.outOfOrder, "frame " + std::to_string(f.id) + ": timestamp " +
                                              std::to_string(f.timestampUs) + " not after " +
                                              std::to_string(im.lastTimestampUs));
              } else {
                // In order, or the service's clock went back for good (resyncAfter frames in a
                // row): follow the new clock rather than reject everything from now on.
                if (im.backInARow >= opts_.resyncAfter) ++stats_.resyncs;
                im.haveTimestamp = true;
                im.lastTimestampUs = f.timestampUs;
                im.backInARow = 0;
                if (onFrame_) {
                  ++stats_.frames;
                  deliver = true;  // after the lock: the callback may take its time
                } else {
                  enqueue(std::move(f));
                }
              }
              break;
            case MessageKind::Version:
              stats_.protocolVersion = info.version;
              stats_.serviceVersion = info.serviceVersion;
              break;
            case MessageKind::Event: ++stats_.events; break;
            case MessageKind::Malformed: reject(stats_.malformed, "malformed message: " + info.error); break;
          }
        }
      }
      if (deliver) onFrame_(f);
    };
    // Read loop (re-armed after every piece): pieces of at most kReadChunk bytes, so that a
    // message longer than maxMessageBytes is dropped as it arrives instead of being buffered.
    std::function<void()> readNext = [&] {
      im.ws->async_read_some(im.buffer, kReadChunk, [&](beast::error_code ec, std::size_t) {
        if (ec) {
          if (stopping_) im.ioc.stop();
          else fail("read", ec);
          return;
        }
        lastMessageNs_ = nowNs();
        if (im.buffer.size() > opts_.maxMessageBytes) {
          im.skipping = true;
          im.buffer.clear();
        }
        if (im.ws->is_message_done()) {
          const bool oversized = im.skipping;
          std::string msg = beast::buffers_to_string(im.buffer.data());
          im.buffer.clear();
          im.skipping = false;
          onMessage(im.ws->got_text(), oversized, msg);
        }
        if (!stopping_) readNext();
      });
    };
    auto onHandshake = [&](beast::error_code ec) {
      if (ec) {
        fail("handshake", ec);
        return;
      }
      handshaken = true;
      lastMessageNs_ = nowNs();
      {
        std::lock_guard<std::mutex> lk(mu_);
        ++stats_.connects;
        if (everConnected_) ++stats_.reconnects;
      }
      everConnected_ = true;
      connected_ = true;
      beast::get_lowest_layer(*im.ws).expires_never();  // the websocket timeouts take over
      websocket::stream_base::timeout to{};
      to.handshake_timeout = toDur(opts_.connectTimeoutSeconds);
      to.idle_timeout = toDur(opts_.idleTimeoutSeconds);
      to.keep_alive_pings = false;
      im.ws->set_option(to);
      im.ws->read_message_max(kHardMessageLimit);
      im.ws->text(true);
      // Both messages go out before frames are read: the service streams only to focused or
      // background-enabled clients.
      im.focus = R"({"focused":true})";
      im.bg = std::string(R"({"background":)") + (opts_.background ? "true" : "false") + "}";
      im.ws->async_write(asio::buffer(im.focus), [&](beast::error_code ec2, std::size_t) {
        if (ec2) { fail("write", ec2); return; }
        im.ws->async_write(asio::buffer(im.bg), [&](beast::error_code ec3, std::size_t) {
          if (ec3) { fail("write", ec3); return; }
          readNext();
        });
      });
    };
    im.resolver.async_resolve(url_.host, url_.port, [&](beast::error_code ec, tcp::resolver::results_type res) {
      if (ec) { fail("resolve", ec); return; }
      beast::get_lowest_layer(*im.ws).expires_after(toDur(opts_.connectTimeoutSeconds));
      beast::get_lowest_layer(*im.ws).async_connect(res, [&](beast::error_code ec2, tcp::endpoint) {
        if (ec2) { fail("connect", ec2); return; }
        im.ws->async_handshake(url_.host + ":" + url_.port, url_.path, onHandshake);
      });
    });
    im.ioc.run();
    connected_ = false;
    im.ws.reset();
    // What is left in the queue (Beast's cancelled timers) runs now, while this attempt's
    // handlers and their captures still exist.
    im.ioc.restart();
    im.ioc.poll();
    if (stopping_) break;
    // A connection that was up retries at once after the shortest delay (the service is most
    // likely restarting); failed attempts double the delay up to the cap.
    if (handshaken) backoff = opts_.backoffMinSeconds;
    std::unique_lock<std::mutex> lk(mu_);
    cv_.wait_for(lk, toDur(backoff), [this] { return stopping_.load(); });
    backoff = std::min(backoff * 2, opts_.backoffMaxSeconds);
  }
}

}  // namespace ll::gesture
