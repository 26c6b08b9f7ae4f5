#pragma once
// Hand frames for the viewer: a recording played in real time (by the GUI thread's clock), or
// nothing. poll() returns the frames whose time has come since the last call, in order.
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gesture/hand_frame.hpp"
#include "gesture/recording.hpp"

namespace ll::app {

class ReplaySource {
 public:
  // Throws ll::InputError when the file is not a recording.
  ReplaySource(const std::filesystem::path& path, double speed, bool loop);
  // nowSeconds: the caller's clock (seconds since any origin; only differences matter).
  std::vector<gesture::HandFrame> poll(double nowSeconds);
  double progress() const;  // 0..1
  bool finished() const { return !loop_ && next_ >= rec_.frames.size(); }
  const gesture::Recording& recording() const { return rec_; }

 private:
  gesture::Recording rec_;
  double speed_ = 1;
  bool loop_ = false;
  bool started_ = false;
  double startNow_ = 0;          // caller's clock at the first poll (or the last loop)
  std::int64_t startUs_ = 0;     // first frame's timestamp
  std::size_t next_ = 0;
};

}  // namespace ll::app
