#include "fault_server.hpp"  // first: its <utility> is what Boost 1.74's awaitable.hpp forgets (std::exchange)

#include <boost/asio/co_spawn.hpp>
#include <boost/asio/detached.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/redirect_error.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/use_awaitable.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <mutex>
#include <thread>

namespace ll::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using asio::awaitable;
using asio::use_awaitable;

// C++20 coroutines on one io_context: every wait is a timer or an asynchronous operation, so
// stopping the io_context ends every step at once, and all state lives on the server thread
// (only the counters below are shared, under the mutex).
struct FaultServer::Impl {
  asio::io_context ioc;
  // The listener; a restart closes it and opens a new one (the closed ones stay until the end:
  // the old accept loop may still be finishing on its acceptor).
  std::vector<std::unique_ptr<tcp::acceptor>> acceptors;
  std::string version;
  std::vector<FaultScript> scripts;
  std::size_t nextScript = 0;
  unsigned short port = 0;
  std::thread thread;

  mutable std::mutex mu;
  int connections = 0, done = 0;
  std::vector<Clock::time_point> listening;
  std::vector<std::string> received;

  void listen() {
    acceptors.push_back(std::make_unique<tcp::acceptor>(ioc));
    tcp::acceptor* acceptor = acceptors.back().get();
    tcp::endpoint ep(asio::ip::make_address("127.0.0.1"), port);
    acceptor->open(ep.protocol());
    acceptor->set_option(asio::socket_base::reuse_address(true));
    acceptor->bind(ep);
    acceptor->listen();
    if (port == 0) port = acceptor->local_endpoint().port();  // written once, before the thread starts
    std::lock_guard lk(mu);
    listening.push_back(Clock::now());
  }

  awaitable<void> sleep(Clock::duration d) {
    asio::steady_timer t(ioc, d);
    co_await t.async_wait(use_awaitable);
  }

  awaitable<void> acceptLoop() {
    tcp::acceptor& a = *acceptors.back();  // a restart opens a new acceptor and starts a new loop
    for (;;) {
      beast::error_code ec;
      tcp::socket s = co_await a.async_accept(asio::redirect_error(use_awaitable, ec));
      if (ec) co_return;  // closed by a restart
      const FaultScript* script = nextScript < scripts.size() ? &scripts[nextScript++] : nullptr;
      asio::co_spawn(ioc, session(std::move(s), script), asio::detached);
    }
  }

  awaitable<void> session(tcp::socket sock, const FaultScript* script) {
    websocket::stream<tcp::socket> ws(std::move(sock));
    try {
      co_await ws.async_accept(use_awaitable);
      ws.text(true);
      co_await ws.async_write(asio::buffer(version), use_awaitable);
      for (int i = 0; i < 2; ++i) {  // {"focused":true} and {"background":true}
        beast::flat_buffer b;
        co_await ws.async_read(b, use_awaitable);
        std::lock_guard lk(mu);
        received.push_back(beast::buffers_to_string(b.data()));
      }
      {
        std::lock_guard lk(mu);
        ++connections;
      }
      if (script) {
        Clock::duration interval{};
        Clock::time_point next = Clock::now();
        for (const FaultStep& st : *script) {
          switch (st.kind) {
            case FaultStep::Kind::Text:
            case FaultStep::Kind::Binary:
              if (interval.count() > 0) {
                // Paced on an absolute schedule, so the rate holds whatever a write costs.
                next += interval;
                asio::steady_timer t(ioc, next);
                co_await t.async_wait(use_awaitable);
              }
              ws.text(st.kind == FaultStep::Kind::Text);
              co_await ws.async_write(asio::buffer(st.data), use_awaitable);
              break;
            case FaultStep::Kind::Pause:
              co_await sleep(std::chrono::milliseconds(st.n));
              next = Clock::now();
              break;
            case FaultStep::Kind::Pace:
              interval = st.n > 0 ? std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(1.0 / double(st.n)))
                                  : Clock::duration{};
              next = Clock::now();
              break;
            case FaultStep::Kind::CloseAbrupt: {
              beast::error_code ec;
              ws.next_layer().close(ec);  // TCP close, no WebSocket close frame
              markDone();
              co_return;
            }
            case FaultStep::Kind::CloseClean:
              co_await ws.async_close(websocket::close_code::going_away, use_awaitable);
              markDone();
              co_return;
            case FaultStep::Kind::Restart: {
              beast::error_code ec;
              ws.next_layer().close(ec);
              acceptors.back()->close(ec);  // ends this acceptor's loop
              co_await sleep(std::chrono::milliseconds(st.n));
              listen();
              asio::co_spawn(ioc, acceptLoop(), asio::detached);
              markDone();
              co_return;
            }
          }
        }
        markDone();
      }
      // Held open: read until the client goes (or the server stops).
      for (;;) {
        beast::flat_buffer b;
        co_await ws.async_read(b, use_awaitable);
      }
    } catch (const std::exception&) {
      // The client went away mid-script: the session ends.
    }
  }

  void markDone() {
    std::lock_guard lk(mu);
    ++done;
  }
};

FaultServer::FaultServer(std::string versionMessage, std::vector<FaultScript> scripts,
                         std::chrono::milliseconds limit)
    : impl_(std::make_unique<Impl>()) {
  impl_->version = std::move(versionMessage);
  impl_->scripts = std::move(scripts);
  impl_->listen();
  asio::co_spawn(impl_->ioc, impl_->acceptLoop(), asio::detached);
  impl_->thread = std::thread([this, limit] { impl_->ioc.run_for(limit); });
}

FaultServer::~FaultServer() {
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

unsigned short FaultServer::port() const { return impl_->port; }
std::string FaultServer::url() const { return "ws://127.0.0.1:" + std::to_string(impl_->port) + "/v6.json"; }
int FaultServer::connections() const {
  std::lock_guard lk(impl_->mu);
  return impl_->connections;
}
int FaultServer::scriptsDone() const {
  std::lock_guard lk(impl_->mu);
  return impl_->done;
}
std::vector<FaultServer::Clock::time_point> FaultServer::listening() const {
  std::lock_guard lk(impl_->mu);
  return impl_->listening;
}
std::vector<std::string> FaultServer::received() const {
  std::lock_guard lk(impl_->mu);
  return impl_->received;
}

}  // namespace ll::test
