#include "gesture/leap_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <optional>

#include "core/error.hpp"
#include "gesture/frame_json.hpp"

namespace ll::gesture {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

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

// One connection attempt and its read loop, as a chain of asynchronous operations on the
// client thread's io_context (async, so that stop() and the timeouts can interrupt it).
struct LeapClient::Impl {
  asio::io_context ioc;
  std::optional<websocket::stream<beast::tcp_stream>> ws;
  tcp::resolver resolver{ioc};
  beast::flat_buffer buffer;
  std::string focus, bg;
};

LeapClient::LeapClient(LeapClientOptions opts, FrameCallback onFrame)
    : opts_(std::move(opts)), url_(parseWsUrl(opts_.url)), onFrame_(std::move(onFrame)), impl_(std::make_unique<Impl>()) {}

LeapClient::~LeapClient() { stop(); }

void LeapClient::start() {
  if (thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

void LeapClient::stop() {
  stopping_ = true;
  cv_.notify_all();
  asio::post(impl_->ioc, [this] {
    if (impl_->ws) beast::get_lowest_layer(*impl_->ws).close();
    impl_->resolver.cancel();
  });
  if (thread_.joinable()) thread_.join();
}

LeapClientStats LeapClient::stats() const {
  std::lock_guard<std::mutex> lk(mu_);
  return stats_;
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
    bool handshaken = false;
    auto fail = [&](const std::string& what, beast::error_code ec) {
      std::lock_guard<std::mutex> lk(mu_);
      ++stats_.failures;
      stats_.lastError = what + ": " + ec.message();
    };
    // read loop (re-armed after every message)
    std::function<void()> readNext = [&] {
      im.ws->async_read(im.buffer, [&](beast::error_code ec, std::size_t) {
        if (ec) {
          if (!stopping_) fail("read", ec);
          return;
        }
        std::string text = beast::buffers_to_string(im.buffer.data());
        im.buffer.consume(im.buffer.size());
        HandFrame f;
        MessageInfo info = parseMessage(text, f);
        {
          std::lock_guard<std::mutex> lk(mu_);
          ++stats_.messages;
          switch (info.kind) {
            case MessageKind::Frame: ++stats_.frames; break;
            case MessageKind::Version:
              stats_.protocolVersion = info.version;
              stats_.serviceVersion = info.serviceVersion;
              break;
            case MessageKind::Event: ++stats_.events; break;
            case MessageKind::Malformed:
              ++stats_.malformed;
              stats_.lastError = "malformed message: " + info.error;
              break;
          }
        }
        if (info.kind == MessageKind::Frame && onFrame_) onFrame_(f);
        if (!stopping_) readNext();
      });
    };
    auto onHandshake = [&](beast::error_code ec) {
      if (ec) {
        fail("handshake", ec);
        return;
      }
      handshaken = true;
      connected_ = true;
      backoff = opts_.backoffMinSeconds;
      {
        std::lock_guard<std::mutex> lk(mu_);
        ++stats_.connects;
      }
      beast::get_lowest_layer(*im.ws).expires_never();  // the websocket timeouts take over
      websocket::stream_base::timeout to{};
      to.handshake_timeout = toDur(opts_.connectTimeoutSeconds);
      to.idle_timeout = toDur(opts_.idleTimeoutSeconds);
      to.keep_alive_pings = false;
      im.ws->set_option(to);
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
    if (stopping_) break;
    if (handshaken) backoff = opts_.backoffMinSeconds;
    std::unique_lock<std::mutex> lk(mu_);
    cv_.wait_for(lk, toDur(backoff), [this] { return stopping_.load(); });
    backoff = std::min(backoff * 2, opts_.backoffMaxSeconds);
  }
}

}  // namespace ll::gesture
