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
// the centre vary little (std/mean <= maxRadiusSpread) and the path stays near the plane. A turn
// so found is then accepted only if the finger pointed along the circle's axis and the palm kept
// its orientation; either way the path restarts (a loop is judged once).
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
  // Criteria that need the finger's direction and the palm's orientation (update() with them).
  // Chosen on the labelled real recordings (selectCircleThresholds: best F1, least restrictive
  // on ties) and checked leave one session out (docs/gesture.md, Evaluation).
  double minAlignment = 0.89;   // mean |cos| between the finger direction and the circle's axis (~27 deg)
  double maxPalmSwingDeg = 15;  // rms angle of the palm normal from its mean over the circle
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
  // Measured when the finger direction / palm normal were given (else 1 and 0): how well the
  // finger pointed along the circle's axis, and how much the palm turned while it was drawn.
  double alignment = 1;
  double palmSwingDeg = 0;
};

class CircleDetector {
 public:
  explicit CircleDetector(CircleParams p = {}) : p_(p) {}
  // Feeds one tip position (time in seconds). Returns a circle when one completes; the path is
  // then cleared, so each further circle needs another full turn.
  // With the finger's direction and the palm normal (unit vectors) the alignment and palm-swing
  // criteria apply too; zero vectors mean unknown.
  std::optional<Circle> update(double t, Vec3 tip, Vec3 fingerDir = {}, Vec3 palmNormal = {});
  void reset() { path_.clear(); }

 private:
  struct Sample {
    double t;
    Vec3 p;
    Vec3 dir, palm;  // finger direction, palm normal (zero: unknown)
    double arc;  // path length from an arbitrary origin to here (differences matter)
  };
  std::optional<Circle> fit(std::size_t first) const;
  CircleParams p_;
  std::deque<Sample> path_;
};

}  // namespace ll::gesture
