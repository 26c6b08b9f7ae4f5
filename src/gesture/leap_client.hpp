#pragma once
// Client for the Leap Motion WebSocket service (ws://127.0.0.1:6437/v6.json) and the Ultraleap
// Tracking WebSocket bridge, which speaks the same protocol v6 with other frame fields (see
// frame_json.hpp). Runs on its own thread: connects, receives {"serviceVersion":..,"version":6}
// (the bridge sends {"version":6} only), sends {"focused":true} and {"background":true} so frames
// keep coming when our window is not focused, then delivers every accepted frame.
//
// Faults it survives (docs/gesture.md, "A misbehaving service"): the service going away or
// restarting (reconnect with backoff capped at backoffMaxSeconds, so streaming resumes within
// about half a second of the service coming back), stalls (state Stalled after stallSeconds
// without a message, reconnect after idleTimeoutSeconds), messages that are not frames (bad or
// truncated JSON, NaN, binary messages, messages beyond maxMessageBytes, frames whose time goes
// back, coordinates beyond maxCoordinateMm): each is rejected whole and counted, the connection
// stays up. Memory is bounded: oversized messages are read in pieces and discarded, and frames
// wait for takeFrames() in a queue of queueCapacity (oldest dropped and counted when full).
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "gesture/hand_frame.hpp"

namespace ll::gesture {

struct LeapClientOptions {
  std::string url = "ws://127.0.0.1:6437/v6.json";
  // Retry delays after a failed or lost connection: doubling from min to max. The cap is what
  // bounds the time from "service back" to "frames again" (max + one handshake); an attempt on
  // loopback costs a refused connect, so retrying twice a second while the service is down is
  // cheap.
  double backoffMinSeconds = 0.05, backoffMaxSeconds = 0.5;
  double connectTimeoutSeconds = 1.0;  // TCP connect + WebSocket handshake
  double idleTimeoutSeconds = 5.0;     // no message for this long: the connection is dead, reconnect
  double stallSeconds = 0.5;           // no message for this long: state() says Stalled
  bool background = true;              // ask for frames while not focused
  std::size_t queueCapacity = 256;     // frames waiting for takeFrames() (no callback); ~2 s at 110 fps
  std::size_t maxMessageBytes = std::size_t(1) << 20;  // larger messages are skipped (frames are ~10 KB)
  double maxCoordinateMm = 5000;  // |position| beyond this (the devices see < 1 m): frame rejected
  int resyncAfter = 30;  // this many frames in a row with time going back: accept the new clock
};

enum class StreamState {
  Idle,          // not started, or stopped
  Connecting,    // started, never connected yet
  Connected,     // streaming
  Stalled,       // connected, but no message for stallSeconds
  Reconnecting,  // the connection was lost; retrying with backoff
};
const char* streamStateName(StreamState s);

struct LeapClientStats {
  int connects = 0;     // successful WebSocket handshakes
  int reconnects = 0;   // handshakes after a lost connection (connects - 1 once connected)
  int failures = 0;     // failed connection attempts and lost connections
  long messages = 0;    // messages received (text and binary)
  long frames = 0;      // frames accepted (delivered to the callback or queued)
  long dropped = 0;     // accepted frames dropped from the full queue (the consumer lagged)
  long events = 0;      // device/service events (ignored)
  // Rejected messages, whole: rejected = malformed + binary + oversized + outOfOrder + implausible.
  long rejected = 0;
  long malformed = 0;    // not JSON, truncated, NaN, a field missing or of the wrong type
  long binary = 0;       // binary messages (the protocol is text only)
  long oversized = 0;    // longer than maxMessageBytes
  long outOfOrder = 0;   // timestamp not after the last accepted frame's (this connection)
  long implausible = 0;  // a coordinate beyond maxCoordinateMm
  long resyncs = 0;      // times the client accepted a service clock that went back for good
  int protocolVersion = 0;
  std::string serviceVersion;  // empty for the Ultraleap bridge
  std::string lastError;       // last connection error or rejection reason
};

// "ws://host:port/path" -> parts. Throws ll::InputError for anything else (wss is not offered by
// the services).
struct WsUrl {
  std::string host, port, path;
};
WsUrl parseWsUrl(const std::string& url);

// Why a well-formed frame is not plausible tracking data (empty: it is): a palm, fingertip or
// interaction-box coordinate beyond maxAbsMm.
std::string implausibleFrameReason(const HandFrame& f, double maxAbsMm);

class LeapClient {
 public:
  using FrameCallback = std::function<void(const HandFrame&)>;
  // With a callback, every accepted frame goes to it on the client's thread (it must not block
  // for long: the client reads no messages meanwhile). Without one, frames are queued for
  // takeFrames() (bounded, see queueCapacity).
  explicit LeapClient(LeapClientOptions opts, FrameCallback onFrame = {});
  ~LeapClient();
  LeapClient(const LeapClient&) = delete;
  LeapClient& operator=(const LeapClient&) = delete;

  void start();
  void stop();  // closes the connection and joins the thread; idempotent

  // Thread-safe and non-blocking (a short lock, never held across I/O): for the UI thread.
  std::vector<HandFrame> takeFrames();  // the queued frames, oldest first; empties the queue
  LeapClientStats stats() const;
  StreamState state() const;
  bool connected() const { return connected_.load(); }

 private:
  struct Impl;
  void run();
  void enqueue(HandFrame&& f);  // with mu_ held
  LeapClientOptions opts_;
  WsUrl url_;
  FrameCallback onFrame_;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> stopping_{false}, connected_{false}, running_{false}, everConnected_{false};
  std::atomic<std::int64_t> lastMessageNs_{0};  // steady clock, of the last bytes received
  mutable std::mutex mu_;  // stats_ and queue_
  std::condition_variable cv_;
  LeapClientStats stats_;
  std::deque<HandFrame> queue_;
};

}  // namespace ll::gesture
