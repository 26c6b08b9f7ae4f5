#include "app/controller/replay_session.hpp"

#include "core/error.hpp"

namespace ll::app {

std::vector<ViewState> replaySession(const gesture::Recording& rec, int frames, const ReplayOptions& opts) {
  if (frames < 1) throw InputError(rec.source, "--frames", "expected at least 1 frame");
  std::vector<ViewState> out;
  out.reserve(std::size_t(frames));
  Controller ctl(opts.controller, opts.initial);
  if (rec.frames.empty()) {
    out.assign(std::size_t(frames), ctl.state());
    return out;
  }
  gesture::Recognizer recog(opts.recognizer);
  std::int64_t t0 = rec.frames.front().timestampUs, t1 = rec.frames.back().timestampUs;
  std::vector<gesture::GestureEvent> events;
  std::size_t next = 0;
  for (int k = 0; k < frames; ++k) {
    double a = frames == 1 ? 1.0 : double(k) / double(frames - 1);
    auto until = t0 + std::int64_t(double(t1 - t0) * a + 0.5);
    while (next < rec.frames.size() && rec.frames[next].timestampUs <= until) {
      events.clear();
      recog.update(rec.frames[next++], events);
      for (const auto& e : events) ctl.apply(e);
    }
    out.push_back(ctl.state());
  }
  return out;
}

}  // namespace ll::app
