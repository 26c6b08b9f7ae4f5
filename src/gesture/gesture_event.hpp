#pragma once
// What the recognizer tells the controller. One flat struct (not a variant) so events are cheap
// to copy, print and queue; `type` says which fields are meaningful.
#include "gesture/circle_detector.hpp"
#include "gesture/hand_frame.hpp"
#include "gesture/pose.hpp"
#include "gesture/quat.hpp"

namespace ll::gesture {

enum class EventType {
  Pose,    // a hand's stable pose changed (pose, side, handId); Pose::None when the hand left
  Clutch,  // the model hand engaged (open hand appeared) or released (closed / left): engaged
  Model,   // 6-DOF delta of the model hand: rotation, translation (leap frame = view frame)
  Lens,    // lens hand moved the lens: lensX, lensY, lensRadius (normalized screen)
  Layer,   // circle with the lens hand's index: layerStep +1 (clockwise) / -1, circle
};

inline const char* eventTypeName(EventType t) {
  switch (t) {
    case EventType::Pose: return "pose";
    case EventType::Clutch: return "clutch";
    case EventType::Model: return "model";
    case EventType::Lens: return "lens";
    case EventType::Layer: return "layer";
  }
  return "?";
}

struct GestureEvent {
  EventType type = EventType::Pose;
  double t = 0;  // seconds since the first frame the recognizer saw
  Side side = Side::Right;
  int handId = 0;
  Pose pose = Pose::None;
  bool engaged = false;
  // Model: the change of the palm since the last Model event. The leap frame's axes coincide with
  // the view frame's (x right, y up, z towards the viewer), so the controller applies these in
  // view space. rotation is about the palm centre; translation in mm.
  Quat rotation;
  Vec3 translation;
  // Lens: centre in normalized screen coordinates (x right, y DOWN, [0,1] across the image) and
  // radius as a fraction of the image's shorter side.
  double lensX = 0.5, lensY = 0.5, lensRadius = 0.1;
  int layerStep = 0;
  Circle circle;
};

}  // namespace ll::gesture
