#pragma once
// Parsing of tracking-service messages and recorded frames into HandFrame.
//
// Accepted dialects (both speak "protocol v6" on ws://127.0.0.1:6437/v6.json):
//  - the Leap Motion 2.x service: frames with interactionBox, gestures, r/s/t, pointables with
//    `extended`; the first message is {"serviceVersion":"2.x","version":6};
//  - the Ultraleap Tracking WebSocket bridge (Gemini v5+): frames without interactionBox and
//    gestures, hands with armBasis/elbow/wrist/palmWidth, timeVisible in seconds; the first
//    message is {"version":6} without serviceVersion; device events {"event":{...}}.
// A frame is malformed (and rejected, never half-used) when a required field is missing, has
// the wrong type, or holds a non-finite number. Optional fields fall back to documented values.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "gesture/hand_frame.hpp"

namespace ll::gesture {

enum class MessageKind { Frame, Version, Event, Malformed };

struct MessageInfo {
  MessageKind kind = MessageKind::Malformed;
  int version = 0;             // Version messages
  std::string serviceVersion;  // Version messages; empty for the Ultraleap bridge
  std::string error;           // Malformed: which field and why
};

// One WebSocket text message. Fills `out` only for MessageKind::Frame.
MessageInfo parseMessage(std::string_view text, HandFrame& out);

// One v6 frame object. Returns false and sets `error` ("hands[0].palmPosition: expected 3
// finite numbers") when the frame is malformed; `out` is then unspecified.
bool parseV6Frame(const nlohmann::json& j, HandFrame& out, std::string& error);

// leapjs-playback formatVersion 2: frames[0] is a template of field names (nested arrays for
// hands/pointables, objects for sub-records); frames[i] an array in that order. Returns the
// unpacked v6 object, or throws std::runtime_error naming the mismatch.
nlohmann::json unpackV2Frame(const nlohmann::json& tmpl, const nlohmann::json& packed);

// Our JSON-lines record of one frame (see docs/gesture.md) and its reader.
nlohmann::json frameToJson(const HandFrame& f);
bool parseOwnFrame(const nlohmann::json& j, HandFrame& out, std::string& error);

// Derives a finger's `extended` flag from geometry, for sources that do not send it: a finger
// is extended when it points along the hand (thumb: away from the palm's side).
bool estimateExtended(const Hand& h, const Finger& f);

}  // namespace ll::gesture
