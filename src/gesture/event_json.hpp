#pragma once
// Gesture events and a recording's summary as JSON objects (`layerlens gesture replay` prints
// one a line; docs/gesture.md). Numbers are rounded to 6 decimals so the lines diff cleanly.
#include <nlohmann/json.hpp>

#include "gesture/evaluation.hpp"
#include "gesture/gesture_event.hpp"
#include "gesture/recording.hpp"

namespace ll::gesture {

// {"t", "type", "side", "hand"} plus the event's own fields: pose; engaged; rotation (w, x, y,
// z), angle_deg, translation_mm; x, y, radius; step, direction, radius_mm, turns, duration_s.
nlohmann::ordered_json eventToJson(const GestureEvent& event);

// {"type": "summary", "file", "format", "frames", "seconds", "malformed", "hands_seen",
// "two_hand_frames", "poses_found", "events_by_type"} (+ "first_malformed").
nlohmann::ordered_json summaryToJson(const Recording& recording, const RecordingEval& eval);

// 6 decimals (what the JSON lines carry).
double round6(double v);

}  // namespace ll::gesture
