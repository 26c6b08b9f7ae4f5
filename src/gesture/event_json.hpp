#pragma once
// The JSON form of gesture events and of a recording's summary: what `layerlens gesture replay`
// prints as JSON lines and what the Python package returns as dicts (one copy of the mapping).
#include <nlohmann/json.hpp>

#include "gesture/evaluation.hpp"
#include "gesture/gesture_event.hpp"
#include "gesture/recording.hpp"

namespace ll::gesture {

// {"t", "type", "side", "hand", ...the fields of that type}; numbers rounded to 1e-6.
nlohmann::ordered_json eventToJson(const GestureEvent& e);
// {"type": "summary", "file", "format", "frames", "seconds", "malformed", ...}.
nlohmann::ordered_json summaryJson(const Recording& rec, const RecordingEval& ev);

}  // namespace ll::gesture
