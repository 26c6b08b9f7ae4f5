#pragma once
// Recording a live tracking stream to a file (`layerlens gesture record`).
#include <filesystem>
#include <string>

#include "gesture/leap_client.hpp"

namespace ll::gesture {

struct LiveRecordingResult {
  long frames = 0;        // frames written
  LeapClientStats stats;  // of the WebSocket client (connects 0: nothing was reached)
};

// Connects to `url` (a Leap v6 / Ultraleap WebSocket), writes every frame for `seconds` as
// LayerLens JSON lines (writeJsonLinesHeader / writeJsonLinesFrame) into `path`, atomically
// (the file appears complete or not at all). Throws InputError for seconds <= 0, Error(Io) when
// the file cannot be written.
LiveRecordingResult recordLiveSession(const std::string& url, const std::filesystem::path& path,
                                      double seconds);

}  // namespace ll::gesture
