#pragma once
// Client for the Leap Motion WebSocket service (ws://127.0.0.1:6437/v6.json) and the Ultraleap
// Tracking WebSocket bridge, which speaks the same protocol v6 with other frame fields (see
// frame_json.hpp). Runs on its own thread: connects, receives {"serviceVersion":..,"version":6}
// (the bridge sends {"version":6} only), sends {"focused":true} and {"background":true} so frames
// keep coming when our window is not focused, then hands every well-formed frame to the callback.
// When the service goes away it reconnects with exponential backoff; malformed messages (bad
// JSON, missing fields, wrong types, NaN) are dropped and counted.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "gesture/hand_frame.hpp"

namespace ll::gesture {

struct LeapClientOptions {
  std::string url = "ws://127.0.0.1:6437/v6.json";
  double backoffMinSeconds = 0.1, backoffMaxSeconds = 2.0;
  double connectTimeoutSeconds = 2.0;
  double idleTimeoutSeconds = 5.0;  // no message for this long: the connection is dead, reconnect
  bool background = true;           // ask for frames while not focused
};

struct LeapClientStats {
  int connects = 0;     // successful WebSocket handshakes
  int failures = 0;     // failed connection attempts and lost connections
  long messages = 0;    // text messages received
  long frames = 0;      // well-formed frames delivered
  long malformed = 0;   // messages dropped as malformed
  long events = 0;      // device/service events (ignored)
  int protocolVersion = 0;
  std::string serviceVersion;  // empty for the Ultraleap bridge
  std::string lastError;       // last connection error or malformed-message reason
};

// "ws://host:port/path" -> parts. Throws ll::InputError for anything else (wss is not offered by
// the services).
struct WsUrl {
  std::string host, port, path;
};
WsUrl parseWsUrl(const std::string& url);

class LeapClient {
 public:
  using FrameCallback = std::function<void(const HandFrame&)>;
  // The callback runs on the client's thread.
  LeapClient(LeapClientOptions opts, FrameCallback onFrame);
  ~LeapClient();
  LeapClient(const LeapClient&) = delete;
  LeapClient& operator=(const LeapClient&) = delete;

  void start();
  void stop();  // closes the connection and joins the thread; idempotent
  LeapClientStats stats() const;
  bool connected() const { return connected_.load(); }

 private:
  struct Impl;
  void run();
  LeapClientOptions opts_;
  WsUrl url_;
  FrameCallback onFrame_;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> stopping_{false}, connected_{false};
  mutable std::mutex mu_;
  std::condition_variable cv_;
  LeapClientStats stats_;
};

}  // namespace ll::gesture
