#include "app/viewer/core/hand_source.hpp"

#include "core/error.hpp"

namespace ll::app {

ReplaySource::ReplaySource(const std::filesystem::path& path, double speed, bool loop)
    : rec_(gesture::readRecording(path)), speed_(speed > 0 ? speed : 1), loop_(loop) {
  if (rec_.frames.empty()) throw InputError(path.string(), "frames", "expected at least one well-formed frame");
  startUs_ = rec_.frames.front().timestampUs;
}

std::vector<gesture::HandFrame> ReplaySource::poll(double now) {
  std::vector<gesture::HandFrame> out;
  if (!started_) {
    started_ = true;
    startNow_ = now;
  }
  for (;;) {
    if (next_ >= rec_.frames.size()) {
      if (!loop_) break;
      next_ = 0;
      startNow_ = now;
    }
    const auto& f = rec_.frames[next_];
    double due = double(f.timestampUs - startUs_) * 1e-6 / speed_;
    if (due > now - startNow_) break;
    out.push_back(f);
    ++next_;
  }
  return out;
}

double ReplaySource::progress() const {
  return rec_.frames.empty() ? 0.0 : double(next_) / double(rec_.frames.size());
}

}  // namespace ll::app
