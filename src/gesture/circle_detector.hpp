#pragma once
// Circle detection on one fingertip's path (the 2.x service's circle gesture is gone from
// current trackers, so we detect circles ourselves).
//
// Method: the tangent of a closed loop turns by 360 degrees, wherever its centre is. For every
// step we store the turning angle between consecutive velocity vectors times the unit turning
// axis (their cross product); the net turning of a path suffix is the length of the sum of
// these vectors. This is exact for planar curves, and it cancels for wobble (back-and-forth
// turning alternates sign) and stays near zero for straight swipes. When the newest suffix has
// turned >= minTurns * 360 degrees within [minSeconds, maxSeconds], the candidate must also look
// like a circle: fitted radius within [minRadius, maxRadius] mm, radius spread (std/mean) below
// maxRadiusSpread, little depth out of the fitted plane, and it must close (end near its start).
#include <deque>
#include <optional>

#include "core/math.hpp"

namespace ll::gesture {

struct CircleParams {
  double minTurns = 1.0;
  double minSeconds = 0.12, maxSeconds = 1.5;
  double minRadius = 8, maxRadius = 120;  // mm
  double maxRadiusSpread = 0.45;          // std/mean of the distances to the fitted centre
  double maxOutOfPlane = 0.5;             // rms distance from the fitted plane / radius
  double maxGap = 1.2;                    // |end - start| / radius
  double minSpeed = 40;                   // mm/s: slower steps carry no direction (jitter)
  double maxStepTurn = 2.1;               // rad: a sharper turn is a reversal, the path restarts
};

struct Circle {
  double t0 = 0, t1 = 0;  // seconds
  Vec3 center;            // leap frame, mm
  Vec3 normal;            // unit; the finger turned counter-clockwise about it
  double radius = 0;      // mm
  double turns = 0;
  // +1 when the finger turned clockwise as the user sees it (looking at the screen, -z), -1 when
  // counter-clockwise. Circles drawn in a horizontal plane are judged as seen from above.
  int clockwise = 0;
};

class CircleDetector {
 public:
  explicit CircleDetector(CircleParams p = {}) : p_(p) {}
  // Feeds one tip position (time in seconds). Returns a circle when one completes; the path is
  // then cleared, so each further circle needs another full turn.
  std::optional<Circle> update(double t, Vec3 tip);
  void reset() { path_.clear(); }

 private:
  struct Sample {
    double t;
    Vec3 p;
    Vec3 turn;   // turning angle * unit axis, from the previous step to this one
    Vec3 vel;    // last valid velocity direction (unit) at this sample
    bool valid;  // vel is defined
  };
  std::optional<Circle> check(std::size_t first) const;
  CircleParams p_;
  std::deque<Sample> path_;
};

}  // namespace ll::gesture
