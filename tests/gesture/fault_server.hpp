#pragma once
// A fault-injecting Leap/Ultraleap WebSocket service for tests (protocol v6, loopback only).
//
// Each accepted connection plays one script: after the handshake it sends the version message,
// reads the client's {"focused":..} and {"background":..}, then runs the script's steps: text or
// binary messages (any content: frames, garbage, a 16 MB blob), pauses (stalls), a pace (messages
// per second: a flood), a close with or without a close frame, or a restart (the connection
// dropped without a close frame and the listener gone for a while, as when the service is
// killed and started again). Connections beyond the scripts are held open silently.
//
// Bounded: everything runs on one thread's io_context for at most `limit`, and the destructor
// stops it at once (no step can block it: all waits are timers or asynchronous I/O).
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ll::test {

struct FaultStep {
  enum class Kind { Text, Binary, Pause, Pace, CloseAbrupt, CloseClean, Restart };
  Kind kind = Kind::Text;
  std::string data;  // Text, Binary: the message
  long n = 0;        // Pause: ms; Pace: messages per second (0: as fast as possible); Restart: ms down

  static FaultStep text(std::string m) { return {Kind::Text, std::move(m), 0}; }
  static FaultStep binary(std::string m) { return {Kind::Binary, std::move(m), 0}; }
  static FaultStep pause(long ms) { return {Kind::Pause, {}, ms}; }
  static FaultStep pace(long perSecond) { return {Kind::Pace, {}, perSecond}; }
  static FaultStep closeAbrupt() { return {Kind::CloseAbrupt, {}, 0}; }
  static FaultStep closeClean() { return {Kind::CloseClean, {}, 0}; }
  static FaultStep restart(long downMs) { return {Kind::Restart, {}, downMs}; }
};
using FaultScript = std::vector<FaultStep>;

class FaultServer {
 public:
  using Clock = std::chrono::steady_clock;
  FaultServer(std::string versionMessage, std::vector<FaultScript> scripts,
              std::chrono::milliseconds limit = std::chrono::seconds(20));
  ~FaultServer();
  FaultServer(const FaultServer&) = delete;
  FaultServer& operator=(const FaultServer&) = delete;

  unsigned short port() const;
  std::string url() const;                           // ws://127.0.0.1:PORT/v6.json
  int connections() const;                           // handshakes completed
  int scriptsDone() const;                           // scripts played to their end
  std::vector<Clock::time_point> listening() const;  // when the listener opened (first + after each restart)
  std::vector<std::string> received() const;         // the client's messages, in order

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ll::test
