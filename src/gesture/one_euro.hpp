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

// One filter for scalars and vectors. For a vector the speed is its length, so all three axes
// share one cutoff (a diagonal motion is not smoothed differently from an axis-aligned one).
template <class T>
class BasicOneEuro {
 public:
  explicit BasicOneEuro(OneEuroParams p = {}) : p_(p) {}
  void reset() { init_ = false; }
  T filter(T x, double t) {
    if (!init_ || !(t > t_)) {
      if (!init_) { x_ = x; dx_ = T{}; }
      init_ = true;
      t_ = t;
      return x_;
    }
    double dt = t - t_;
    t_ = t;
    T dx = (x - x_) / dt;
    dx_ = dx_ + (dx - dx_) * alpha(p_.derivCutoffHz, dt);
    double cutoff = p_.minCutoffHz + p_.beta * magnitude(dx_);
    x_ = x_ + (x - x_) * alpha(cutoff, dt);
    return x_;
  }
  T value() const { return x_; }
  bool initialized() const { return init_; }

 private:
  static double magnitude(double v) { return std::fabs(v); }
  static double magnitude(const Vec3& v) { return length(v); }
  static double alpha(double cutoff, double dt) {
    double tau = 1.0 / (2 * M_PI * cutoff);
    return 1.0 / (1.0 + tau / dt);
  }
  OneEuroParams p_;
  bool init_ = false;
  double t_ = 0;
  T x_{}, dx_{};
};

using OneEuro = BasicOneEuro<double>;
using OneEuro3 = BasicOneEuro<Vec3>;  // a point or a direction

}  // namespace ll::gesture
