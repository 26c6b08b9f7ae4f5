#pragma once
// The hand-tracking data LayerLens works on, independent of where it came from (a live Leap
// Motion / Ultraleap WebSocket, a leapjs-playback recording, our JSON-lines recording).
//
// Frame of reference ("leap" frame): millimetres, right-handed, origin at the top centre of the
// device, +x to the user's right, +y up, +z towards the user. Times are microseconds of the
// tracking service's clock (only differences matter).
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.hpp"

namespace ll::gesture {

enum class Side { Left, Right };
enum class FingerType { Thumb = 0, Index = 1, Middle = 2, Ring = 3, Pinky = 4 };

inline const char* sideName(Side s) { return s == Side::Left ? "left" : "right"; }

struct Finger {
  int id = 0;  // Leap pointable id (handId * 10 + type in the v6 protocol)
  FingerType type = FingerType::Index;
  Vec3 tipPosition;  // leap frame, mm
  Vec3 direction;    // unit vector, leap frame
  bool extended = false;
  bool extendedFromService = true;  // false: derived by us (packed recordings carry no flag)
};

struct Hand {
  int id = 0;
  Side side = Side::Right;
  Vec3 palmPosition;  // leap frame, mm
  Vec3 palmNormal;    // unit, points out of the palm
  Vec3 direction;     // unit, from the palm towards the fingers
  double grabStrength = 0;   // 0 open .. 1 fist
  double pinchStrength = 0;  // 0 .. 1
  double confidence = 1;
  std::vector<Finger> fingers;  // up to 5, any order

  const Finger* finger(FingerType t) const {
    for (const auto& f : fingers)
      if (f.type == t) return &f;
    return nullptr;
  }
};

// The 2.x service's interaction box: the space in which it maps hands to [0,1]^3.
struct InteractionBox {
  Vec3 center{0, 200, 0};
  Vec3 size{235, 235, 148};
};

// A gesture reported by the tracking service itself (2.x only). Only circles are used, and only
// as reference labels for evaluating our own circle detector.
struct ServiceGesture {
  int id = 0;
  std::string type;   // "circle", "swipe", "keyTap", "screenTap"
  std::string state;  // "start", "update", "stop"
  double progress = 0;  // circles: turns completed
  double radius = 0;    // circles: mm
  Vec3 normal, center;
  std::vector<int> handIds, pointableIds;
};

struct HandFrame {
  std::int64_t id = 0;
  std::int64_t timestampUs = 0;
  double frameRate = 0;
  std::vector<Hand> hands;
  bool hasInteractionBox = false;
  InteractionBox interactionBox;
  std::vector<ServiceGesture> gestures;

  const Hand* hand(Side s) const {
    for (const auto& h : hands)
      if (h.side == s) return &h;
    return nullptr;
  }
};

}  // namespace ll::gesture
