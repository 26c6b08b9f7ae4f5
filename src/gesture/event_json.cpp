#include "gesture/event_json.hpp"

#include <cmath>

namespace ll::gesture {

using json = nlohmann::ordered_json;

double round6(double v) { return std::round(v * 1e6) / 1e6; }

namespace {
json v3(const Vec3& v) { return json::array({round6(v.x), round6(v.y), round6(v.z)}); }
}  // namespace

json eventToJson(const GestureEvent& e) {
  json j = {
      {"t", round6(e.t)}, {"type", eventTypeName(e.type)}, {"side", sideName(e.side)}, {"hand", e.handId}};
  switch (e.type) {
    case EventType::Pose:
      j["pose"] = poseName(e.pose);
      break;
    case EventType::Clutch:
      j["engaged"] = e.engaged;
      break;
    case EventType::Model:
      j["rotation"] = {round6(e.rotation.w), round6(e.rotation.x), round6(e.rotation.y),
                       round6(e.rotation.z)};
      j["angle_deg"] = round6(e.rotation.angle() * 180 / M_PI);
      j["translation_mm"] = v3(e.translation);
      break;
    case EventType::Lens:
      j["x"] = round6(e.lensX);
      j["y"] = round6(e.lensY);
      j["radius"] = round6(e.lensRadius);
      break;
    case EventType::Layer:
      j["step"] = e.layerStep;
      j["direction"] = e.layerStep > 0 ? "clockwise" : "counterclockwise";
      j["radius_mm"] = round6(e.circle.radius);
      j["turns"] = round6(e.circle.turns);
      j["duration_s"] = round6(e.circle.t1 - e.circle.t0);
      break;
  }
  return j;
}

json summaryToJson(const Recording& rec, const RecordingEval& ev) {
  json s = {{"type", "summary"},
            {"file", rec.source},
            {"format", rec.format},
            {"frames", ev.frames},
            {"seconds", round6(ev.seconds)},
            {"malformed", ev.malformed},
            {"hands_seen", ev.handIds},
            {"two_hand_frames", ev.twoHandFrames},
            {"poses_found", ev.posesFound},
            {"events_by_type", ev.eventsByType}};
  if (!rec.firstMalformed.empty()) s["first_malformed"] = rec.firstMalformed;
  return s;
}

}  // namespace ll::gesture
