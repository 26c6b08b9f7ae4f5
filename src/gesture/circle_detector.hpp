#pragma once
// Circle detection on one fingertip's path (the 2.x service's circle gesture is gone from
// current trackers, so we detect circles ourselves).
//
// Method: for the newest sample and every older start within maxSeconds (shortest first), fit a
// circle to that stretch of the path: the plane from Newell's area vector (its direction also
// gives the sense of turning), the centre and radius by the algebraic (Kasa) least-squares fit
// in that plane. The stretch is a circle when the tip swept >= minTurns * 360 degrees about the
// fitted centre (angles unwrapped step by step, so back-and-forth wobble cancels and a straight
// swipe sweeps almost nothing), the radius is within [minRadius, maxRadius] mm, the distances to
// the centre vary little (std/mean <= maxRadiusSpread) and the path stays near the plane.
#include <deque>
#include <optional>

#include "core/math.hpp"

namespace ll::gesture {

struct CircleParams {
  double minTurns = 1.0;
  double minSeconds = 0.15, maxSeconds = 1.0;
  double minRadius = 8, maxRadius = 120;  // mm
  double maxRadiusSpread = 0.3;           // std/mean of the distances to the fitted centre
  double maxOutOfPlane = 0.2;             // rms distance from the fitted plane / radius
  int minSamples = 8;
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
    double arc;  // path length from an arbitrary origin to here (differences matter)
  };
  std::optional<Circle> fit(std::size_t first) const;
  CircleParams p_;
  std::deque<Sample> path_;
};

}  // namespace ll::gesture
