// libFuzzer target: hand-tracking recordings (leapjs-playback JSON 0.1/1/2 and LayerLens JSON
// lines), as `gesture replay` and the viewer read them. Frames that parse must be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "gesture/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto rec = ll::gesture::parseRecording(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    for (const auto& f : rec.frames)
      for (const auto& h : f.hands)
        if (!std::isfinite(h.palmPosition.x) || !std::isfinite(h.palmPosition.y) || !std::isfinite(h.palmPosition.z))
          __builtin_trap();
  } catch (const ll::Error&) {
  }
  return 0;
}
