#pragma once
// One-Euro filter (Casiez, Roussel, Vogel, CHI 2012): a low-pass whose cutoff rises with speed,
// so a still hand is smoothed hard (no jitter) and a fast one barely lags. Time in seconds.
#include <cmath>

#include "core/math.hpp"

namespace ll::gesture {

struct OneEuroParams {
  double minCutoffHz = 1.0;  // smoothing at rest: lower = steadier, more lag
  double beta = 0.01;        // speed coefficient (per unit/s): higher = less lag when moving
  double derivCutoffHz = 1.0;
};

class OneEuro {
 public:
  explicit OneEuro(OneEuroParams p = {}) : p_(p) {}
  void reset() { init_ = false; }
  double filter(double x, double t) {
    if (!init_ || !(t > t_)) {
      if (!init_) { x_ = x; dx_ = 0; }
      init_ = true;
      t_ = t;
      return x_;
    }
    double dt = t - t_;
    t_ = t;
    double dx = (x - x_) / dt;
    dx_ += alpha(p_.derivCutoffHz, dt) * (dx - dx_);
    double cutoff = p_.minCutoffHz + p_.beta * std::fabs(dx_);
    x_ += alpha(cutoff, dt) * (x - x_);
    return x_;
  }
  double value() const { return x_; }

 private:
  static double alpha(double cutoff, double dt) {
    double tau = 1.0 / (2 * M_PI * cutoff);
    return 1.0 / (1.0 + tau / dt);
  }
  OneEuroParams p_;
  bool init_ = false;
  double t_ = 0, x_ = 0, dx_ = 0;
};

// Component-wise filter for a point or direction. Speed is the vector's, so all three axes
// share one cutoff (a diagonal motion is not smoothed differently from an axis-aligned one).
class OneEuro3 {
 public:
  explicit OneEuro3(OneEuroParams p = {}) : p_(p) {}
  void reset() { init_ = false; }
  Vec3 filter(Vec3 x, double t) {
    if (!init_ || !(t > t_)) {
      if (!init_) { x_ = x; dx_ = {}; }
      init_ = true;
      t_ = t;
      return x_;
    }
    double dt = t - t_;
    t_ = t;
    Vec3 dx = (x - x_) / dt;
    dx_ = dx_ + (dx - dx_) * alpha(p_.derivCutoffHz, dt);
    double cutoff = p_.minCutoffHz + p_.beta * length(dx_);
    x_ = x_ + (x - x_) * alpha(cutoff, dt);
    return x_;
  }
  Vec3 value() const { return x_; }
  bool initialized() const { return init_; }

 private:
  static double alpha(double cutoff, double dt) {
    double tau = 1.0 / (2 * M_PI * cutoff);
    return 1.0 / (1.0 + tau / dt);
  }
  OneEuroParams p_;
  bool init_ = false;
  double t_ = 0;
  Vec3 x_, dx_;
};

}  // namespace ll::gesture
