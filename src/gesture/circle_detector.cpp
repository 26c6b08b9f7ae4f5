#include "gesture/circle_detector.hpp"

#include <cmath>

namespace ll::gesture {
namespace {

// Smallest-eigenvalue eigenvector of a symmetric 3x3 matrix (Jacobi rotations): the normal of
// the best-fit plane through points with that covariance.
Vec3 smallestEigenvector(double a[3][3]) {
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 20; ++sweep) {
    double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-18) break;
    for (int pi = 0; pi < 2; ++pi)
      for (int q = pi + 1; q < 3; ++q) {
        if (std::fabs(a[pi][q]) < 1e-30) continue;
        double theta = (a[q][q] - a[pi][pi]) / (2 * a[pi][q]);
        double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {
          double akp = a[k][pi], akq = a[k][q];
          a[k][pi] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          double apk = a[pi][k], aqk = a[q][k];
          a[pi][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          double vkp = v[k][pi], vkq = v[k][q];
          v[k][pi] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int m = 0;
  for (int i = 1; i < 3; ++i)
    if (a[i][i] < a[m][m]) m = i;
  return normalize(Vec3{v[0][m], v[1][m], v[2][m]});
}

}  // namespace

std::optional<Circle> CircleDetector::update(double t, Vec3 tip) {
  while (!path_.empty() && t - path_.front().t > p_.maxSeconds) path_.pop_front();
  Sample s{t, tip, {}, {}, false};
  if (!path_.empty()) {
    const Sample& prev = path_.back();
    double dt = t - prev.t;
    Vec3 d = tip - prev.p;
    double len = length(d);
    if (dt > 0 && len / dt >= p_.minSpeed) {
      s.vel = d / len;
      s.valid = true;
      // The turn is measured against the last valid direction, so slow steps are skipped.
      const Sample* last = nullptr;
      for (auto it = path_.rbegin(); it != path_.rend(); ++it)
        if (it->valid) { last = &*it; break; }
      if (last) {
        Vec3 c = cross(last->vel, s.vel);
        double ang = std::atan2(length(c), dot(last->vel, s.vel));
        if (ang > p_.maxStepTurn) {
          // A reversal: nothing before it belongs to the same loop.
          path_.clear();
        } else if (length(c) > 1e-12) {
          s.turn = normalize(c) * ang;
        }
      }
    } else if (!path_.empty()) {
      s.vel = path_.back().vel;
      s.valid = false;
    }
  }
  path_.push_back(s);
  // Walk back from the newest sample until the suffix has turned a full circle.
  Vec3 sum{};
  const double need = p_.minTurns * 2 * M_PI;
  for (std::size_t i = path_.size(); i-- > 1;) {
    sum = sum + path_[i].turn;
    if (length(sum) >= need) {
      // The turn at sample i is between i-1 and i, so the loop starts at i-1.
      auto c = check(i - 1);
      if (c) path_.erase(path_.begin(), path_.end() - 1);
      return c;
    }
  }
  return std::nullopt;
}

std::optional<Circle> CircleDetector::check(std::size_t first) const {
  const Sample& a = path_[first];
  const Sample& b = path_.back();
  double dur = b.t - a.t;
  if (dur < p_.minSeconds || dur > p_.maxSeconds) return std::nullopt;
  std::size_t n = path_.size() - first;
  Vec3 c{};
  Vec3 turn{};
  for (std::size_t i = first; i < path_.size(); ++i) c = c + path_[i].p;
  for (std::size_t i = first + 1; i < path_.size(); ++i) turn = turn + path_[i].turn;
  c = c / double(n);
  double cov[3][3] = {};
  for (std::size_t i = first; i < path_.size(); ++i) {
    Vec3 d = path_[i].p - c;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) cov[r][k] += d[r] * d[k];
  }
  Vec3 normal = smallestEigenvector(cov);
  if (dot(normal, turn) < 0) normal = -normal;  // the finger turns counter-clockwise about normal
  double sumR = 0, sumR2 = 0, sumZ2 = 0;
  for (std::size_t i = first; i < path_.size(); ++i) {
    Vec3 d = path_[i].p - c;
    double z = dot(d, normal);
    Vec3 inPlane = d - normal * z;
    double r = length(inPlane);
    sumR += r;
    sumR2 += r * r;
    sumZ2 += z * z;
  }
  double meanR = sumR / double(n);
  double varR = sumR2 / double(n) - meanR * meanR;
  double spread = meanR > 0 ? std::sqrt(std::max(0.0, varR)) / meanR : 1e9;
  double outOfPlane = meanR > 0 ? std::sqrt(sumZ2 / double(n)) / meanR : 1e9;
  double gap = meanR > 0 ? length(b.p - a.p) / meanR : 1e9;
  if (meanR < p_.minRadius || meanR > p_.maxRadius || spread > p_.maxRadiusSpread || outOfPlane > p_.maxOutOfPlane ||
      gap > p_.maxGap)
    return std::nullopt;
  Circle out;
  out.t0 = a.t;
  out.t1 = b.t;
  out.center = c;
  out.normal = normal;
  out.radius = meanR;
  out.turns = length(turn) / (2 * M_PI);
  // The user looks at the screen along -z: a loop counter-clockwise about +z looks
  // counter-clockwise to them. For a horizontal loop (normal near +-y) they look down along -y.
  Vec3 towardsViewer = std::fabs(normal.z) >= 0.35 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
  out.clockwise = dot(normal, towardsViewer) < 0 ? 1 : -1;
  return out;
}

}  // namespace ll::gesture
