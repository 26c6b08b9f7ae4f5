#pragma once
// Hand poses with hysteresis. A raw pose is read from one frame (finger `extended` flags and
// grab strength, with thresholds that favour the current pose so a borderline hand does not
// flicker); the stable pose changes only after the raw pose has held for `holdSeconds`.
#include <cstdint>

#include "gesture/hand_frame.hpp"

namespace ll::gesture {

enum class Pose { None, Open, Point, Fist, Other };

inline const char* poseName(Pose p) {
  switch (p) {
    case Pose::None: return "none";
    case Pose::Open: return "open";
    case Pose::Point: return "point";
    case Pose::Fist: return "fist";
    case Pose::Other: return "other";
  }
  return "?";
}

struct PoseParams {
  double holdSeconds = 0.06;  // a new raw pose must last this long to become the pose
  double fistGrabEnter = 0.8, fistGrabExit = 0.6;  // grabStrength hysteresis band
  double openGrabMax = 0.35;  // an open hand is not half-closed
};

// Pose of one frame; `current` is the stable pose (for the threshold hysteresis).
Pose rawPose(const Hand& h, Pose current, const PoseParams& p = {});

class PoseTracker {
 public:
  explicit PoseTracker(PoseParams p = {}) : p_(p) {}
  // Feeds one frame of the hand (time in seconds); returns the stable pose.
  Pose update(const Hand& h, double t);
  void reset() { stable_ = candidate_ = Pose::None; }
  Pose pose() const { return stable_; }

 private:
  PoseParams p_;
  Pose stable_ = Pose::None, candidate_ = Pose::None;
  double candidateSince_ = 0;
};

}  // namespace ll::gesture
