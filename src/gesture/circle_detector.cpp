#include "gesture/circle_detector.hpp"

#include <algorithm>
#include <cmath>

namespace ll::gesture {
namespace {

// Solves the 3x3 system a x = b (Gaussian elimination, partial pivoting). False if singular.
bool solve3(double a[3][3], double b[3], double x[3]) {
  double m[3][4];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[r][c] = a[r][c];
    m[r][3] = b[r];
  }
  for (int c = 0; c < 3; ++c) {
    int piv = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::fabs(m[r][c]) > std::fabs(m[piv][c])) piv = r;
    if (std::fabs(m[piv][c]) < 1e-12) return false;
    if (piv != c)
      for (int k = 0; k < 4; ++k) std::swap(m[c][k], m[piv][k]);
    for (int r = 0; r < 3; ++r) {
      if (r == c) continue;
      double f = m[r][c] / m[c][c];
      for (int k = c; k < 4; ++k) m[r][k] -= f * m[c][k];
    }
  }
  for (int r = 0; r < 3; ++r) x[r] = m[r][3] / m[r][r];
  return true;
}

}  // namespace

std::optional<Circle> CircleDetector::update(double t, Vec3 tip, Vec3 fingerDir, Vec3 palmNormal) {
  while (!path_.empty() && t - path_.front().t > p_.maxSeconds) path_.pop_front();
  if (!path_.empty() && !(t > path_.back().t)) return std::nullopt;  // repeated or out-of-order frame
  double arc = path_.empty() ? 0.0 : path_.back().arc + length(tip - path_.back().p);
  path_.push_back({t, tip, fingerDir, palmNormal, arc});
  if (int(path_.size()) < p_.minSamples) return std::nullopt;
  // A full turn of radius >= minRadius is at least this long; noise only lengthens a path, so
  // shorter stretches are skipped without fitting (most of the time the finger is not circling).
  const double minArc = 0.8 * 2 * M_PI * p_.minRadius * p_.minTurns;
  // Shortest stretch first: the circle is reported as soon as it is complete.
  for (std::size_t first = path_.size() - std::size_t(p_.minSamples) + 1; first-- > 0;) {
    if (t - path_[first].t < p_.minSeconds || arc - path_[first].arc < minArc) continue;
    if (auto c = fit(first)) {
      path_.erase(path_.begin(), path_.end() - 1);
      // The turn is judged once, as found: a loop that fails the pointing or palm criteria is
      // consumed, not searched again for a slightly different stretch that would just pass.
      if (c->alignment < p_.minAlignment || c->palmSwingDeg > p_.maxPalmSwingDeg) return std::nullopt;
      return c;
    }
  }
  return std::nullopt;
}

std::optional<Circle> CircleDetector::fit(std::size_t first) const {
  std::size_t n = path_.size() - first;
  Vec3 c{};
  for (std::size_t i = first; i < path_.size(); ++i) c = c + path_[i].p;
  c = c / double(n);
  // Newell: twice the area vector of the (closed) polygon; normal to the best plane, and the
  // path turns counter-clockwise about it.
  Vec3 area{};
  for (std::size_t i = first; i + 1 < path_.size(); ++i) area = area + cross(path_[i].p - c, path_[i + 1].p - c);
  double al = length(area);
  if (!(al > 1e-9)) return std::nullopt;
  Vec3 normal = area / al;
  Vec3 u = normalize(std::fabs(normal.x) < 0.9 ? cross(normal, Vec3{1, 0, 0}) : cross(normal, Vec3{0, 1, 0}));
  Vec3 v = cross(normal, u);
  // Kasa fit: x^2 + y^2 + D x + E y + F = 0 in the plane, least squares.
  double a[3][3] = {}, b[3] = {}, sumZ2 = 0;
  for (std::size_t i = first; i < path_.size(); ++i) {
    Vec3 d = path_[i].p - c;
    double x = dot(d, u), y = dot(d, v), z = dot(d, normal);
    sumZ2 += z * z;
    double row[3] = {x, y, 1}, rhs = -(x * x + y * y);
    for (int r = 0; r < 3; ++r) {
      b[r] += row[r] * rhs;
      for (int k = 0; k < 3; ++k) a[r][k] += row[r] * row[k];
    }
  }
  double s[3];
  if (!solve3(a, b, s)) return std::nullopt;
  double cx = -s[0] / 2, cy = -s[1] / 2, r2 = cx * cx + cy * cy - s[2];
  if (!(r2 > 0)) return std::nullopt;
  double sumR = 0, sumR2 = 0, sweep = 0, prevAng = 0;
  for (std::size_t i = first; i < path_.size(); ++i) {
    Vec3 d = path_[i].p - c;
    double x = dot(d, u) - cx, y = dot(d, v) - cy;
    double r = std::hypot(x, y), ang = std::atan2(y, x);
    sumR += r;
    sumR2 += r * r;
    if (i > first) {
      double da = ang - prevAng;
      while (da > M_PI) da -= 2 * M_PI;
      while (da < -M_PI) da += 2 * M_PI;
      sweep += da;
    }
    prevAng = ang;
  }
  double meanR = sumR / double(n);
  if (meanR < p_.minRadius || meanR > p_.maxRadius) return std::nullopt;
  double spread = std::sqrt(std::max(0.0, sumR2 / double(n) - meanR * meanR)) / meanR;
  if (spread > p_.maxRadiusSpread) return std::nullopt;
  if (std::sqrt(sumZ2 / double(n)) > p_.maxOutOfPlane * meanR) return std::nullopt;
  if (std::fabs(sweep) < p_.minTurns * 2 * M_PI) return std::nullopt;
  if (sweep < 0) normal = -normal;  // keep "counter-clockwise about normal"
  // Measured here, judged in update(): does the finger point along the circle's axis (as the 2.x
  // service documents its circle gesture: the normal follows the pointable; paddling and
  // clapping loops have the finger in the plane), and does the palm keep its orientation (loops
  // drawn because the whole hand turns, e.g. flapping, are no circles)?
  double align = 0;
  int nDir = 0, palmN = 0;
  Vec3 palmSum{};
  for (std::size_t i = first; i < path_.size(); ++i) {
    if (length(path_[i].dir) > 0.5) { align += std::fabs(dot(path_[i].dir, normal)); ++nDir; }
    if (length(path_[i].palm) > 0.5) { palmSum = palmSum + path_[i].palm; ++palmN; }
  }
  align = nDir > 0 ? align / nDir : 1.0;
  double swing = 0;
  if (palmN > 0 && length(palmSum) > 1e-9) {
    Vec3 mean = normalize(palmSum);
    double s2 = 0;
    for (std::size_t i = first; i < path_.size(); ++i)
      if (length(path_[i].palm) > 0.5) {
        double a = std::acos(std::clamp(dot(normalize(path_[i].palm), mean), -1.0, 1.0));
        s2 += a * a;
      }
    swing = std::sqrt(s2 / palmN) * 180 / M_PI;
  }
  Circle out;
  out.alignment = align;
  out.palmSwingDeg = swing;
  out.t0 = path_[first].t;
  out.t1 = path_.back().t;
  out.center = c + u * cx + v * cy;
  out.normal = normal;
  out.radius = meanR;
  out.turns = std::fabs(sweep) / (2 * M_PI);
  // The user looks at the screen along -z: a loop counter-clockwise about +z looks
  // counter-clockwise to them. For a horizontal loop (normal near +-y) they look down along -y.
  Vec3 towardsViewer = std::fabs(normal.z) >= 0.35 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  out.clockwise = dot(normal, towardsViewer) < 0 ? 1 : -1;
  return out;
}

}  // namespace ll::gesture
